"""The text cleaning every export shares (cgtutor.outputs.common)."""

from __future__ import annotations

from cgtutor.outputs.common import _NOT_XML, _xml_char_ok, clean_text


def test_the_pattern_refuses_exactly_what_the_rule_refuses_for_every_code_point() -> None:
    differ = [
        hex(c)
        for c in range(0x110000)
        if (_NOT_XML.fullmatch(chr(c)) is not None) == _xml_char_ok(chr(c))
    ]
    assert differ == []


def test_clean_text_replaces_each_refused_character_and_keeps_the_rest() -> None:
    # NUL, a lone surrogate, U+0085 (a C1 control), U+FDD0 and U+10FFFF are refused by XML 1.0
    # or are non-characters; tab, line break, é and U+10FFFD are kept.
    text = "a\x00b\ud800c\x85d\ufdd0e\U0010ffff\tf\né\U0010fffd"
    assert clean_text(text) == "a\ufffdb\ufffdc\ufffdd\ufffde\ufffd\tf\né\U0010fffd"
    plain = "Blatt 1 · Aufgabe 3"
    assert clean_text(plain) is plain


def test_a_printable_character_is_one_the_rule_keeps_for_every_code_point() -> None:
    """clean_text returns a printable text at once (str.isprintable, in C): that is sound
    only if no printable character is one the rule refuses."""
    refused = [hex(c) for c in range(0x110000) if chr(c).isprintable() and not _xml_char_ok(chr(c))]
    assert refused == []
