"""Verdicts that hold against clever students (issue 21): precision judged from what was
typed, follow-through only from values that are evidence, the attempts' penalty carried into
the steps, hints that end at the answer, null strategies (constants) held at 0, multiple
choice at chance. Values are computed by hand in the comments."""

from __future__ import annotations

import math
from fractions import Fraction
from pathlib import Path
from typing import Any

import pytest
from generated import generate as generated
from hypothesis import given, settings
from hypothesis import strategies as hs

from cgtutor.answers import parse_answer
from cgtutor.kinds import get_kind, kind_names
from cgtutor.kinds.base import CONSTANT, GUESSED_CONSTANTS, Verdict, degenerate
from cgtutor.sheets.sheet import generate, load_sheet
from cgtutor.tutor import Session, Settings

# -- precision from what was written ----------------------------------------------------------


def test_places_are_read_as_typed_trailing_zeros_included():
    vals = parse_answer("0.500 -0.50 7 6.66e-1 2/3 0,250", decimal_comma=True).values
    assert [v.places for v in vals] == [3, 2, 0, 3, None, 3]
    assert vals[0].exact == Fraction(1, 2) and vals[1].exact == Fraction(-1, 2)
    assert vals[3].exact == Fraction(666, 1000)


def _slides_diffus():
    sheet = load_sheet("exercises/slides.toml")
    ex = next(e for e in sheet.exercises if e.id == "diffus")
    return get_kind(ex.kind), ex.params


def test_slides_diffus_precision_is_judged_on_the_typed_places():
    """slides#diffus: x = (2, 1, 0), n = (0, 0, 1), light at (6, 1, 6): L = (4, 0, 6)/√52,
    N·L = 6/√52 = 3/√13, so the colour is (0.8, 0.6, 0.2)·3/√13 = (0.66564, 0.49923,
    0.16641): to 3 places 0.666 0.499 0.166. 0.500 written with 3 places is 0.00077 from
    0.49923: wrong, not "too coarse"; 0.5 written with 1 place is."""
    k, p = _slides_diffus()
    g = Fraction(6, 10) * 3 / Fraction(math.sqrt(13))
    assert abs(float(g) - 0.49923) < 1e-5
    assert k.check(p, "0.666 0.499 0.166", "en").verdict is Verdict.CORRECT
    res = k.check(p, "0.666 0.500 0.166", "en")
    assert res.verdict is Verdict.PARTIAL and res.code is None
    assert res.basis == ("correct", "wrong", "correct")
    assert res.score == pytest.approx(2 / 3)
    assert k.check(p, "0.67 0.50 0.17", "en").verdict is Verdict.IMPRECISE
    # 0.200 for 0.166 is a wrong value, not an imprecise one (it was written to 3 places)
    assert k.check(p, "0.666 0.499 0.200", "en").code != "imprecise"
    assert k.check(p, "0.666 0.499 0.2", "en").verdict is Verdict.IMPRECISE


def test_grading_reads_places_as_the_checker_does(tmp_path):
    """The batch grader's fast reader keeps the typed places too (same verdict as check)."""
    from cgtutor.grading.grader import Grader

    k, p = _slides_diffus()
    assert Grader is not None  # the fast path builds Scalars with the places read
    from cgtutor.grading.fast import fast_values

    assert [v[1] for v in fast_values("0.666 0.500 0.166", 3)] == [3, 3, 3]


# -- follow-through needs evidence ----------------------------------------------------------


def test_degenerate_values():
    tol = get_kind("diffuse").expected(generate("diffuse", 7).params).tolerance
    assert degenerate([Fraction(0)] * 3, [Fraction(1, 3)] * 3, tol)
    assert not degenerate([Fraction(0)] * 3, [Fraction(0)] * 3, tol)
    assert degenerate([Fraction(1)], [Fraction(1, 2)], tol)
    assert not degenerate([Fraction(1)], [Fraction(1, 2)], tol, integer=True)
    eye = [Fraction(int(i in (0, 4, 8))) for i in range(9)]
    assert degenerate(eye, [Fraction(2)] * 9, tol)


def test_no_follow_through_from_a_zero_or_unit_cosine():
    """diffuse@7 (see test_practice): N·L = 2/√7 ≈ 0.756. Given N·L = 0 (or 1) the diffuse
    term "follows" as 0 0 0 (or r_d = 0.4 0.6 0.7): no evidence, 0 on the step."""
    k = get_kind("diffuse")
    p = generate("diffuse", 7).params
    assert k.check_step(p, "diff", "0 0 0", "en", given={"NL": [Fraction(0)]}).score == 0
    res = k.check_step(p, "diff", "0.4 0.6 0.7", "en", given={"NL": [Fraction(1)]})
    assert res.score == 0 and res.verdict is not Verdict.CORRECT
    # a wrong cosine that is a slip still carries (issue 21: follow-through needs evidence):
    # N·L = 0.7 is 7.4 % off 2/√7 ≈ 0.756, within 10 %; by hand r_d·0.7 = (0.28, 0.42, 0.49)
    res = k.check_step(p, "diff", "0.280 0.420 0.490", "en", given={"NL": [Fraction(7, 10)]})
    assert res.correct and "follow-through" in res.basis
    # N·L = 1/2 is 34 % off and no named mistake: no evidence, so r_d/2 = (0.2, 0.3, 0.35)
    # is measured against the key r_d·2/√7 ≈ (0.302, 0.454, 0.529): 0 (credited before)
    res = k.check_step(p, "diff", "0.200 0.300 0.350", "en", given={"NL": [Fraction(1, 2)]})
    assert res.score == 0 and "follow-through" not in res.basis


def test_the_cli_example_of_the_issue(run):
    res = run("check", "diffuse@7", "0 0 0", "--step", "diff", "--given", "NL=0", "--lang", "en")
    assert "score 0.00" in res.output, res.output


class Scripted:
    def __init__(self, lines):
        self.lines = list(lines)
        self.hints: list[int] = []
        self.said: list[str] = []

    def ask(self, prompt):
        return self.lines.pop(0) if self.lines else None

    def keys(self, lines):
        self.said.extend(lines)

    def exercise(self, *a):
        pass

    def result(self, res, note=""):
        pass

    def solution(self, sol):
        self.said.append("<solution>")

    def hint(self, level, levels, lines):
        self.hints.append(level)

    def say(self, line):
        self.said.append(line)

    def summary(self, log):
        pass


def test_zeros_and_go_on_earn_nothing_in_steps():
    """Answering zeros at every step and going on used to earn follow-through on
    the later steps (0.64 on diffuse); now every step scores 0 and nothing is solved."""
    kind = get_kind("diffuse")
    chain = kind.steps(generate("diffuse", 7).params)
    lines = []
    for st in chain:
        lines.append(" ".join("0" for _ in st.key))  # one attempt: the value carries on
    log = Session(Scripted(lines + ["q"]), [("diffuse", 7)], lang="en",
                  settings=Settings(steps=True, attempts=1)).run()  # fmt: skip
    ex = log.exercises[0]
    assert [s.score for s in ex.steps] == [0.0] * len(chain)
    assert ex.score == 0 and not ex.solved


def test_steps_after_failed_attempts_carry_the_penalty():
    """Two wrong answers, then 'x' and every step right: the steps' first attempts earn at
    most what the third attempt would, 1 − 2·0.25 = 0.5."""
    kind = get_kind("diffuse")
    p = generate("diffuse", 7).params
    chain = kind.steps(p)
    lines = ["0.5 0.5 0.5", "0.4 0.4 0.4", "x"]
    lines += [st.expected.text_for(st.key, "en") for st in chain]
    log = Session(Scripted(lines + ["q"]), [("diffuse", 7)], lang="en").run()
    ex = log.exercises[0]
    assert [s.score for s in ex.steps] == [0.5] * len(chain)
    assert ex.score == pytest.approx(0.5) and ex.solved


def test_solved_means_the_key_was_reached():
    """lod@3: a wrong ρ, then every later step computed from it: credited as follow-through,
    but the key is not reached, so the exercise is not solved. The wrong ρ is evidence of
    the method (issue 21): the smaller footprint 1·1024/100 = 10.24 (min-footprint) instead
    of max(4·1024/40, 10.24) = 102.4, by hand."""
    kind = get_kind("lod")
    p = generate("lod", 3).params
    first = kind.steps(p)[0]
    assert first.key == (Fraction(512, 5),)
    wrong = [Fraction(256, 25)]
    given = {first.name: wrong}
    lines = [first.expected.text_for(wrong, "en")]  # one attempt: the value carries on
    for st in kind.steps(p, given)[1:]:
        lines.append(st.expected.text_for(st.expected.values, "en"))
    log = Session(Scripted(lines + ["q"]), [("lod", 3)], lang="en",
                  settings=Settings(steps=True, attempts=1)).run()  # fmt: skip
    ex = log.exercises[0]
    assert ex.steps[-1].attempts[-1].verdict == "correct"
    assert "follow-through" in ex.steps[-1].attempts[-1].basis
    assert not ex.solved and 0 < ex.score < 1


# -- hints that teach -----------------------------------------------------------------------


@pytest.mark.parametrize("name", kind_names())
def test_hint_ladder_ends_at_the_answer_and_starts_with_substance(name):
    k = get_kind(name)
    for seed in (0, 5):
        p = generate(name, seed).params
        for lang in ("de", "en"):
            ladder = k.hint_ladder(p, lang)
            key = k.expected(p).canonical(lang)
            first = ladder[0][0]
            assert first not in ("Lösungsweg: Ergebnis.", "The way: Result."), (name, first)
            assert len(first) > 25, (name, first)
            if k.expected(p).choices is not None:
                continue  # the key is a letter: the worked steps name no letter before the end
            for level in ladder[:-1]:
                assert all(key not in line for line in level), (name, seed, level)


def test_the_last_hint_counts_as_the_solution():
    k = get_kind("diffuse")
    levels = len(k.hint_ladder(generate("diffuse", 7).params, "en"))
    term = Scripted(["h"] * levels + ["0.302 0.454 0.529", "q"])
    log = Session(term, [("diffuse", 7)], lang="en").run()
    ex = log.exercises[0]
    assert ex.solution_shown and not ex.attempts and ex.score == 0
    assert any("last hint shows the answer" in s for s in term.said)


# -- null strategies held at 0 --------------------------------------------------------------


def _null_strategies(k, p):
    """The catalogue every kind answers: all zeros, one constant everywhere (1, 2, −1, ½),
    every null answer of the kind (copied inputs, the ambient term alone, …)."""
    exp = k.expected(p)
    n = len(exp.values)
    out = [("all-zero", [Fraction(0)] * n)]
    out += [(f"constant {c}", [c] * n) for c in GUESSED_CONSTANTS]
    out += [(z.code, list(z.values)) for z in k.null_answers(p)]
    # the kinds' own (bump's map ignored, a draw question's texture copied, constants)
    out += [(z.code, list(z.values)) for z in k.null_evidence(p, exp)[0]]
    return exp, out


def _sweep(names, seeds):
    bad = []
    for name in names:
        k = get_kind(name)
        for seed in seeds:
            p = generated(name, seed).params  # shared with the round trip and GIFT sweeps
            exp, cat = _null_strategies(k, p)
            if exp.choices is not None:
                scores = [k.check(p, c, "en").score for c in exp.choices]
                if sum(scores) / len(scores) > 1 / len(scores) + 1e-12:
                    bad.append((name, seed, "letter sweep", scores))
                continue
            for what, vals in cat:
                if len(exp.values) > 1 or what == "all-zero" or what in k.messages:
                    text = exp.text_for(vals, "en")
                    res = k.check(p, text, "en")
                    if res.correct:
                        continue  # the key itself is a constant here: not a null answer
                    if res.score > 0:
                        bad.append((name, seed, what, text, res.score))
    return bad


@pytest.mark.parametrize("name", kind_names())
def test_null_strategies_score_nothing_quick(name):
    assert _sweep([name], range(0, 1000, 40)) == []


@pytest.mark.full
@pytest.mark.parametrize("name", kind_names())
def test_null_strategies_score_nothing_over_1000_seeds(name):
    assert _sweep([name], range(1000)) == []


def test_the_issues_constant_examples():
    """lod `1, 1, 1, 1, 1, 1`, trilinear `1 1 1; 1 1; 1`, a mip-map of one constant: 0."""
    for name, text in (("lod", "1, 1, 1, 1, 1, 1"), ("trilinear", "1 1 1; 1 1; 1")):
        for seed in range(20):
            res = get_kind(name).check(generate(name, seed).params, text, "en")
            assert res.score == 0, (name, seed, res)
            assert res.correct or res.code == CONSTANT or res.verdict is Verdict.INCORRECT
    k = get_kind("mipmap")
    for seed in range(20):
        p = generate("mipmap", seed).params
        exp = k.expected(p)
        res = k.check(p, exp.text_for([Fraction(100)] * len(exp.values), "en"), "en")
        assert res.score == 0, (seed, res)


def test_a_letter_sweep_in_practice_earns_chance_at_most():
    """Only the first answer of a multiple-choice exercise earns credit: a sweep A, B, C, …
    earns 1/k on average over the k positions of the key."""
    for name in ("lightmap", "bump", "texture-mapping"):
        k = get_kind(name)
        for seed in range(200):
            p = generate(name, seed).params
            exp = k.expected(p)
            if exp.choices is None:
                continue
            term = Scripted([*exp.choices, "q"])
            log = Session(term, [(name, seed)], lang="en",
                          settings=Settings(attempts=len(exp.choices))).run()  # fmt: skip
            right = int(exp.values[0])
            assert log.exercises[0].score == (1.0 if right == 0 else 0.0), (name, seed)
            break


# -- repeated rows in grade -----------------------------------------------------------------


def _students(path):
    import csv

    with open(path, encoding="utf-8", newline="") as f:
        return {r["student"]: r for r in csv.DictReader(f)}


@pytest.mark.parametrize(
    ("policy", "anna", "ben"), [(None, "1", "0"), ("first", "0", "1"), ("best", "1", "1")]
)
def test_repeated_rows_follow_the_stated_policy(tmp_path, policy, anna, ben):
    """anna: wrong, then right (and an unreadable row, no submission); ben: right, then
    wrong. The last row counts by default, the first or the best as the sheet says."""
    from cgtutor.grading.engine import grade_file

    text = Path("exercises/slides.toml").read_text(encoding="utf-8")
    if policy is not None:
        text = f'repeated_answers = "{policy}"\n' + text
    sp = tmp_path / "s.toml"
    sp.write_text(text, encoding="utf-8")
    src = tmp_path / "a.csv"
    src.write_text(
        "student,exercise,answer\n"
        "anna,diffus,0.1 0.1 0.1\n"
        "anna,diffus,0.666 0.499 0.166\n"
        "anna,diffus,sqrt(\n"
        "ben,diffus,0.666 0.499 0.166\n"
        "ben,diffus,0.1 0.1 0.1\n"
        "ben,mipmap,0\n",
        encoding="utf-8",
    )
    s = grade_file(src, load_sheet(sp), tmp_path / "r.csv")
    rows = _students(f"{tmp_path / 'r.csv'}.students.csv")
    assert rows["anna"]["score"] == anna and rows["ben"]["score"] == ben
    assert rows["anna"]["repeated"] == "diffus=3" and rows["ben"]["repeated"] == "diffus=2"
    (note,) = [n for n in s.notices if "several rows" in n]
    assert note.startswith("2 times") and f'"{policy or "last"}"' in note


def test_a_bad_repeated_policy_names_the_field(tmp_path):
    from cgtutor.errors import SheetError
    from cgtutor.sheets.sheet import policy_of

    sp = tmp_path / "s.toml"
    text = Path("exercises/slides.toml").read_text(encoding="utf-8")
    sp.write_text('repeated_answers = "max"\n' + text, encoding="utf-8")
    with pytest.raises(SheetError, match="repeated_answers"):
        policy_of(load_sheet(sp))


# -- statements and texts -------------------------------------------------------------------


def _texts(k, p, lang):
    sol = k.explain(p, lang)
    st = k.statement(p, lang)
    out = [st.text, st.answer_format, *sol.conventions]
    for s in sol.steps:
        out += [s.title, s.formula, s.substitution, s.exact, s.decimal, s.note]
    for level in k.hint_ladder(p, lang):
        out += level
    return [t for t in out if t]


@pytest.mark.parametrize("name", kind_names())
def test_students_never_read_docs_conventions(name):
    k = get_kind(name)
    for seed in range(0, 200, 25):
        p = generate(name, seed).params
        for lang in ("de", "en"):
            assert not [t for t in _texts(k, p, lang) if "conventions.md" in t], (name, seed)


def test_envmap_states_the_tie_rule_and_the_clamp_the_key_follows():
    """R = (−2/3, −2/3, 1/3): |x| = |y| > |z|, so Mesa (and the key) read −Y; the statement
    says so, and the texel formula is clamped to n − 1."""
    from cgtutor.math.envmap import major_axis

    r = (Fraction(-2, 3), Fraction(-2, 3), Fraction(1, 3))
    assert major_axis(r) == -2  # −Y
    k = get_kind("envmap")
    for seed in range(60):
        p = generate("envmap", seed).params
        exp = k.expected(p)
        if "face" not in exp.labels:
            continue
        de, en = k.statement(p, "de").text, k.statement(p, "en").text
        assert "z vor x vor y" not in de and "z before x before y" not in en
        assert "|x| = |y| ergibt also ±Y" in de and "|x| = |y| gives ±Y" in en
        if "i" in exp.labels:
            assert "min(⌊s·" in de and "min(⌊s·" in en
            assert "whole numbers" in k.statement(p, "en").answer_format


def test_bilinear_mirrored_repeat_says_the_index_form_is_asked():
    k = get_kind("bilinear")
    p = k.validate({"texture": [[180, 250], [172, 52]], "s": "0.35", "t": "-1.05",
                    "wrap": "GL_MIRRORED_REPEAT"})  # fmt: skip
    assert "texel indices" in k.statement(p, "en").text
    assert "Texelindizes" in k.statement(p, "de").text


def test_trilinear_states_magnification_filter_and_float_texture():
    k = get_kind("trilinear")
    p = generate("trilinear", 0).params
    en, de = k.statement(p, "en").text, k.statement(p, "de").text
    assert "magnification filter GL_LINEAR reads level 0 only" in en and "float texture" in en
    assert "Vergrößerungsfilter GL_LINEAR nur Stufe 0" in de and "Float-Textur" in de


def test_lod_asks_the_levels_as_whole_numbers():
    k = get_kind("lod")
    p = generate("lod", 3).params
    fmt = k.statement(p, "en").answer_format
    assert "the levels d, d₁, d₂ as whole numbers" in fmt and "2.50, 1.32, 1, 1, 2, 0.32" in fmt
    assert "als ganze Zahlen" in k.statement(p, "de").answer_format
    # the key written with whole levels is correct
    exp = k.expected(p)
    vals = [exp.text_for(exp.values, "en").split(", ")[i] for i in range(6)]
    vals[2:5] = [str(int(v)) for v in exp.values[2:5]]
    assert k.check(p, ", ".join(vals), "en").correct


def test_worked_steps_never_chain_unrelated_equalities():
    """bump: N' = n/|n|, then |n|² = … is an equation of its own, and the value follows with
    '⇒'; lod: the derivatives are listed, not chained as ∂v/∂x = ∂u/∂y = 0 = ∂u/∂x."""
    from cgtutor.kinds.base import Step, step_parts

    st = Step(title="Normalise", formula="N' = n/|n|", substitution="|n|² = 1.1", exact="x")
    assert step_parts(st) == ["N' = n/|n|", "|n|² = 1.1", "⇒ x"]
    st = Step(title="ρ", formula="ρ = max(a, b)", substitution="max(2, 3)", exact="3")
    assert step_parts(st) == ["ρ = max(a, b)", "= max(2, 3)", "= 3"]
    k = get_kind("lod")
    for lang in ("de", "en"):
        for level in k.hint_ladder(generate("lod", 3).params, lang):
            assert all("= 0 = ∂u/∂x" not in line for line in level)
    k = get_kind("bump")
    for seed in range(10):
        for level in k.hint_ladder(generate("bump", seed).params, "en"):
            assert all("= |n|²" not in line for line in level), level


def test_one_step_is_one_step():
    term = Scripted(["q"])
    Session(term, [("mipmap", 0)], lang="en", settings=Settings(steps=True)).run()
    term2 = Scripted(["q"])
    Session(term2, [("mipmap", 0)], lang="de", settings=Settings(steps=True)).run()
    said = " ".join(term.said + term2.said)
    assert "(1 steps)" not in said and "(1 Schritte)" not in said


def test_envmap_zero_vector_and_a_guessed_face_score_nothing():
    """R = 0 0 0 selects no face: a face that happens to be right is no evidence (issue 21:
    zeros and +X used to score on 48 % of the variants)."""
    k = get_kind("envmap")
    for seed in range(80):
        p = generate("envmap", seed).params
        exp = k.expected(p)
        if "face" not in exp.labels:
            continue
        for face in ("+X", "-X", "+Y", "-Y", "+Z", "-Z"):
            groups = exp.text_for([0] * len(exp.values), "en").split("; ")
            groups[1] = face
            assert k.check(p, "; ".join(groups), "en").score == 0, (seed, face)


def test_choice_options_are_of_like_length_and_the_key_is_not_the_longest():
    """lightmap and bump: the key was the longest option in every question (issue 21)."""
    from cgtutor.kinds.maps import bump, lightmap

    for mod in (lightmap, bump):
        for lang in (0, 1):
            lengths = {k: len(v[lang]) for k, v in mod.OPTIONS.items()}
            assert max(lengths.values()) <= 1.25 * min(lengths.values()), (mod, lengths)
            assert max(lengths, key=lengths.__getitem__) != "correct", (mod, lang)


def test_the_keys_position_is_spread_over_the_letters():
    """Over 300 seeds each letter holds the key of a lightmap/bump question at least once
    for every five (chance 1/5: 20 %, here at least 8 %)."""
    for name in ("lightmap", "bump"):
        k = get_kind(name)
        pos: dict[int, int] = {}
        for seed in range(300):
            exp = k.expected(generate(name, seed).params)
            if exp.choices is not None:
                pos[int(exp.values[0])] = pos.get(int(exp.values[0]), 0) + 1
        n = sum(pos.values())
        assert len(pos) == 5 and min(pos.values()) >= 0.08 * n, (name, pos)


def test_a_neighbouring_variants_key_earns_no_follow_through():
    """lod: the key of seed + 1 copied used to earn 0.75 on average (its later parts follow
    from its own ρ). Another variant's ρ is no slip of this one's (not within 10 %, no named
    mistake), so nothing follows from it; only a value right by coincidence can count."""
    k = get_kind("lod")
    total = 0.0
    for seed in range(100):
        p = generate("lod", seed).params
        exp = k.expected(p)
        other = k.expected(generate("lod", seed + 1).params)
        res = k.check(p, exp.text_for(other.values, "en"), "en")
        if res.correct:
            continue
        assert "follow-through" not in res.basis, (seed, res)
        total += res.score
    assert total / 100 < 0.02


def test_bump_map_ignored_and_a_copied_texture_score_nothing():
    """bump: h = 0, N' = N, both cosines the flat one (the map ignored); texture-mapping
    draw: the texture copied into the grid. Both 0 on every variant (issue 21: 97 % / 0.69
    and 67 % / 0.56 before)."""
    k = get_kind("bump")
    for seed in range(150):
        p = generate("bump", seed).params
        exp = k.expected(p)
        if exp.choices is not None:
            continue
        flat = exp.values[6]
        vals = [0, 0, 0, 0, 1, flat, flat]
        assert k.check(p, exp.text_for([Fraction(v) for v in vals], "en"), "en").score == 0
    k = get_kind("texture-mapping")
    for seed in range(300):
        p = generate("texture-mapping", seed).params
        if p.get("question") != "draw":
            continue
        exp = k.expected(p)
        tex, n, m = p["texture"], len(exp.rows), exp.rows[0]
        grid = [[tex[i * len(tex) // n][j * len(tex[0]) // m] for j in range(m)] for i in range(n)]
        res = k.check(p, " / ".join(" ".join(r) for r in grid), "en")
        assert res.correct or res.score == 0, (seed, res)


@pytest.mark.parametrize("name", kind_names())
def test_gift_options_give_no_per_component_majority(name):
    """GIFT carries an answer of several values as one multiple-choice question; taking the
    most common value of each component used to find the key (wrap 30/30, atlas 29/30).
    Every option now holds as many most common values as every other."""
    from cgtutor.outputs.feedback import choice_distractors, majority_scores

    k = get_kind(name)
    for seed, p, exp in _several_values(name, range(0, 200, 10)):
        others = [v for _, v in choice_distractors(k, exp, k.misconceptions(p), "en")]
        scores = majority_scores(exp, [tuple(exp.values), *others])
        assert len(set(scores)) == 1, (name, seed, scores)


@pytest.mark.parametrize("name", kind_names())
def test_choice_distractors_pick_what_the_plain_search_picks(name):
    """choice_distractors scores every pick of a size at once (numpy); the pick is the one the plain
    search finds: the first combination, largest first, for which the key does not stand out
    (stands_out, recomputed from scratch for every combination)."""
    import itertools

    from cgtutor.outputs.feedback import MAX_DISTRACTORS, choice_distractors, stands_out

    k = get_kind(name)
    for seed, p, exp in _several_values(name, range(0, 60, 6)):
        got = choice_distractors(k, exp, k.misconceptions(p), "en")
        plain = _plain_distractors(k, exp, k.misconceptions(p))
        if len(plain) < 2 or _has_disjoint_pair(exp, plain):
            continue  # the symmetric pair, or nothing to choose: not this search
        want = next(
            (list(pick)
             for size in range(min(len(plain), MAX_DISTRACTORS), 1, -1)
             for pick in itertools.combinations(plain, size)
             if not stands_out(exp, list(pick))),
            plain[:1],
        )  # fmt: skip
        assert [v for _, v in got] == want, (name, seed)


def _several_values(name, seeds):
    """(seed, params, key) of the variants whose answer is several values (no choice)."""
    k = get_kind(name)
    for seed in seeds:
        p = generate(name, seed).params
        exp = k.expected(p)
        if exp.choices is None and len(exp.values) >= 2:
            yield seed, p, exp


def _plain_distractors(k, exp, wrong):
    right, seen, out = exp.canonical("en"), set(), []
    for m in wrong:
        text = exp.text_for(m.values, "en")
        if len(m.values) == len(exp.values) and text != right and text not in seen:
            seen.add(text)
            out.append(tuple(m.values))
    return out


def _has_disjoint_pair(exp, plain):
    tol, n = exp.tolerance, len(exp.values)
    support = [frozenset(i for i in range(n) if not tol.accepts_number(v[i], exp.values[i]))
               for v in plain]  # fmt: skip
    return any(not (support[a] & support[b])
               for a in range(len(plain)) for b in range(a + 1, len(plain)))  # fmt: skip


def test_majority_scores_by_hand():
    """Key (1, 2), mistakes (5, 2) and (1, 7): the key holds both majorities (score 2, the
    others 1); with (5, 7), both mistakes at once, every option holds both (2, 2, 2, 2)."""
    from cgtutor.outputs.feedback import majority_scores

    exp = get_kind("texcoord").expected(generate("texcoord", 0).params)
    exp = type(exp)(values=(Fraction(1), Fraction(2)), labels=("a", "b"))
    assert majority_scores(exp, [(1, 2), (5, 2), (1, 7)]) == [2, 1, 1]
    assert majority_scores(exp, [(1, 2), (5, 2), (1, 7), (5, 7)]) == [2, 2, 2, 2]


@settings(deadline=None, max_examples=400)
@given(
    hs.fractions(max_denominator=10**5).filter(lambda q: abs(q) < 10**7),
    hs.integers(1, 6),
    hs.integers(0, 8),
    hs.sampled_from(["round", "cut", "off"]),
    hs.integers(-3, 3),
)
def test_imprecise_decides_as_the_exact_rule(
    key: Fraction, asked: int, places: int, how: str, k: int
) -> None:
    """A value written to ``places`` places against a key asked to ``asked`` places is "short"
    (the key to fewer places: within half a unit of them), "truncated" (cut off: within one
    unit, not above the key in size) or neither, as exact arithmetic decides; the quick float
    screen in :func:`_imprecise` never changes that."""
    from cgtutor.answers import Scalar, Tolerance
    from cgtutor.kinds.base import Expected, _imprecise

    unit = Fraction(1, 10**places)
    if how == "round":
        g = Fraction(round(key / unit)) * unit
    elif how == "cut":
        g = Fraction(int(key / unit)) * unit
    else:
        g = Fraction(round(key / unit)) * unit + k * unit / 2
    exp = Expected(values=(key,), labels=("x",), tolerance=Tolerance.places(asked))
    comp = exp.tolerance.accepts(Scalar(float(g), g, places), key)
    got = _imprecise(exp, (Scalar(float(g), g, places),), (comp,))
    if comp:
        want = None
    elif places < asked and abs(g - key) <= unit / 2:
        want = ("short", places)
    elif places >= asked and 0 < abs(g - key) < unit and abs(g) <= abs(key):
        want = ("truncated", asked)
    else:
        want = None
    assert got == want


@settings(deadline=None, max_examples=300)
@given(
    hs.sampled_from(
        [
            ("places", 2),
            ("places", 0),
            ("absolute", Fraction(1, 20)),
            ("absolute", Fraction(0)),
            ("relative", Fraction(1, 100)),
        ]
    ),  # fmt: skip
    hs.lists(
        hs.fractions(max_denominator=1000).filter(lambda q: abs(q) < 10**6), min_size=1, max_size=3
    ),  # fmt: skip
    hs.lists(hs.tuples(hs.integers(-3, 3), hs.booleans()), min_size=1, max_size=6),
)
def test_a_mistake_decides_as_testing_every_one(
    tol_spec: tuple[str, Any], own: list[Fraction], offsets: list[tuple[int, bool]]
) -> None:
    """Whether a part is one of the named mistakes' values: the float screen of
    ``_a_mistake`` decides as testing every mistake with :func:`same_values` does (values at
    the band's edges, just past them, float mistakes)."""
    from cgtutor.answers import Tolerance
    from cgtutor.kinds.base import _a_mistake, same_values

    tol = getattr(Tolerance, tol_spec[0])(tol_spec[1])
    mistakes: list[tuple[Any, ...]] = []
    for k, as_float in offsets:
        band = tol.band(own[0])
        first: Any = own[0] + band * k / 2
        mistakes.append((float(first) if as_float else first, *own[1:]))
    want = any(same_values(own, m, tol) for m in mistakes)
    assert _a_mistake(own, mistakes, tol) == want
