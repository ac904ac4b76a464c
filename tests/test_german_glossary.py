"""The German texts of every kind against the slides' terms and German orthography (issue 24,
docs/german-review-answers.md): over generated variants of all kinds, every text a student
reads (statement, answer format, worked solution, hints, tutor steps, messages, feedback; see
tests/german_texts.py) has none of the forms the review found. Each rule is first shown to
catch the review's own example ("as shown"), so that a rule that can never fail fails here."""

from __future__ import annotations

import functools
import re

import pytest
from german_texts import german_texts, shared_messages

from cgtutor.kinds import kind_names

SEEDS = range(6)

#: (name, pattern, an example from the review that it must catch)
RULES: list[tuple[str, re.Pattern[str], str]] = [
    ("Reflexionsgrad/-faktor, not Reflexionskoeffizient", re.compile(r"Reflexionskoeffizient"),
     "Der diffuse Reflexionskoeffizient ist r_d = (0,5; 0,5; 0,5)."),
    ("Shading, not Schattierung", re.compile(r"Schattierung"),
     "Übungen zur zweiten Hälfte: Schattierung, Filterung"),
    ("Halbrichtung, not Halbvektor", re.compile(r"Halbvektor"), "Halbvektor H"),
    ("perturbierte Normale, not gestörte", re.compile(r"\b[Gg]estörte|ungestörte"),
     "gestörte Normale N'"),
    ("Footprint, not Fußabdruck", re.compile(r"Fußabdruck"), "Der größere Fußabdruck zählt"),
    ("Lichtquelle j, not Licht j", re.compile(r"\bLicht \d|\bzum Licht\b"),
     "Richtung zum Licht 1"),
    ("Rasterzeile, not Scanline alone", re.compile(r"(?<!\()\bScanline\b(?!\))"),
     "entlang der Scanline"),
    ("Eckpunktnormalen", re.compile(r"Eck-Normalen"), "mit den Eck-Normalen der Tabelle"),
    ("Kosinus des Glanzwinkels", re.compile(r"[Ss]pekulare[rn]? Kosinus"),
     "Spekularer Kosinus R·E"),
    ("ideal reflektierte Lichtrichtung", re.compile(r"Reflektierter Vektor"),
     "Reflektierter Vektor R"),
    ("hyphenated English compounds",
     re.compile(r"\b(Gouraud|Phong|Bump|Light|Environment) (Shading|Mapping|Maps?)\b"),
     "Wie oft bei Gouraud Shading? Eine Light Map"),
    ("das Pixel", re.compile(r"\b(den|einen|jeden|keinen|welchen) (bedeckten )?Pixel\b(?!n)|"
                             r"\bder Pixel (liegt|ist|hat|wird|gehört|näher)"),
     "für jeden bedeckten Pixel"),
    ("the slides' e, not eye", re.compile(r"\beye\b"), "E = (eye − x)/|eye − x|"),
    ("…/|…|, not normalize(…)", re.compile(r"normalize\((?!\))"), "H = normalize(L + E)"),
    ("the index on R: R_1·E", re.compile(r"R·E_\d"), "max(R·E_1, 0)^m"),
    ("L_d/L_s for the light colour", re.compile(r"r_[ds] ⊙ L\b(?![_(])"),
     "r_d ⊙ L · max(N·L, 0)"),
    ("calques", re.compile(r"gewickelt|bluten ein|Das ist, was|Übersprechen|Null-Antwort|"
                           r"Folgerichtig|Nicht richtig|\bGLSLs\b|Der Weg:|gleich herum"),
     "Bei GL_MIRRORED_REPEAT wurde wie bei GL_REPEAT gewickelt"),
    ("English words in German", re.compile(r"\b(colour|flat|channel|the|and|of|is|not)\b"),
     "colour R, colour G"),
    ("intervals with a semicolon", re.compile(r"\[[−-]?[\d½]+, [\d½]+\]"),
     "werden nur für die Anzeige auf [0, 1] abgeschnitten"),
    ("a decimal comma, not a point",
     re.compile(r"(?<![§\d.])(?<!OpenGL )(?<!Vulkan )(?<!Tabelle )\d+\.\d+(?!\.)"),
     "GL_REPEAT s=1.1"),
    ("„…“, not ASCII quotes around a literal",
     re.compile(r"'[^'\s(),·]{1,20}'|\"[^\"]{1,30}\""),
     "für die Randfarbe 'Rand' (oder b)"),
    ("a capital after a colon that opens a sentence",
     re.compile(r": (es|er|sie|man|jede|jeder|jedes|wer|dann|das Licht|der Treiber|die Normalen) "),
     "N·L > 0: das Licht beleuchtet die Vorderseite."),
    ("Sie-form, not an infinitive imperative",
     re.compile(r"erst normieren\.|erst am Ende runden\."),
     "n hat nicht Länge 1: erst normieren."),
]  # fmt: skip


def _plain(text: str) -> str:
    """The text without quotations („…“: a specification quoted in English may stay)."""
    return re.sub(r"„[^“]*“", "„…“", text)


def violations(text: str) -> list[str]:
    """The rules ``text`` breaks (the answer parser's messages included: they quote the
    student's input as „…“ too)."""
    t = _plain(text)
    return [name for name, pat, _ in RULES if pat.search(t)]


@pytest.mark.parametrize("rule", RULES, ids=[r[0] for r in RULES])
def test_each_rule_catches_the_reviews_example(rule):
    name, pat, example = rule
    assert pat.search(_plain(example)), name


@functools.cache
def _texts(name: str) -> tuple[tuple[int, str, str], ...]:
    return tuple(
        (seed, where, text) for seed in SEEDS for where, text in german_texts(name, seed) if text
    )


@pytest.mark.parametrize("name", kind_names())
def test_german_texts_follow_the_glossary(name):
    bad = [
        (seed, where, rules, text)
        for seed, where, text in _texts(name)
        if (rules := violations(text))
    ]
    assert not bad, "\n".join(f"{s} {w} {r}: {t}" for s, w, r, t in bad[:12])


def test_shared_messages_follow_the_glossary():
    bad = [(t, violations(t)) for _, t in shared_messages() if violations(t)]
    assert not bad, bad
