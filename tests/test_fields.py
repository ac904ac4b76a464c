"""Reading a sheet's numbers (cgtutor.kinds.fields.exact): exact, refused with the field named,
and the same when read again from its cache."""

from __future__ import annotations

from fractions import Fraction

import pytest

from cgtutor.errors import SheetError
from cgtutor.kinds import fields


@pytest.mark.parametrize(
    ("value", "want"),
    [("1/3", Fraction(1, 3)), (0.1, Fraction(1, 10)), (7, Fraction(7)), ("-2.5", Fraction(-5, 2)),
     (Fraction(2, 7), Fraction(2, 7))],
)  # fmt: skip
def test_read_twice_is_the_same_exact_value(value, want):
    assert fields.exact(value) == want
    assert fields.exact(value) == want  # from the cache
    assert type(fields.exact(value)) is Fraction


@pytest.mark.parametrize("bad", [float("nan"), True, "x", 1e13, "1e-13", [1]])
def test_bad_numbers_are_refused_every_time(bad):
    for _ in range(2):
        with pytest.raises(SheetError) as err:
            fields.exact(bad, exercise="e", field="f")
        assert "field 'f'" in str(err.value)


def test_the_cache_is_bounded(monkeypatch):
    monkeypatch.setattr(fields, "EXACT_CACHE_MAX", 8)
    fields._EXACT_READ.clear()
    for k in range(50):
        assert fields.exact(f"{k}/7") == Fraction(k, 7)
        assert len(fields._EXACT_READ) <= 8
