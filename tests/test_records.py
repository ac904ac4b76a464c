"""cgtutor.records.Record behaves like a frozen dataclass (the expected values are the
standard library's own: an equivalent ``@dataclass(frozen=True)`` built in the test)."""

from __future__ import annotations

import copy
import dataclasses
import os
import pickle
import subprocess
import sys
from fractions import Fraction
from typing import ClassVar

import pytest
from hypothesis import given
from hypothesis import strategies as st

from cgtutor.records import FrozenRecordError, Record, as_dict, replace


class Pair(Record):
    a: int
    b: str = "x"


class Triple(Pair):
    c: tuple[int, ...] = ()
    LIMIT: ClassVar[int] = 3


@dataclasses.dataclass(frozen=True)
class PairDC:
    a: int
    b: str = "x"


class Checked(Record):
    n: Fraction

    def __post_init__(self) -> None:
        if self.n < 0:
            raise ValueError("negative")
        object.__setattr__(self, "n", Fraction(self.n))


values = st.one_of(st.integers(), st.text(max_size=5), st.fractions(), st.none())


@given(values, values, values, values)
def test_equality_hash_and_repr_match_a_frozen_dataclass(a, b, c, d):
    r1, r2 = Pair(a, b), Pair(c, d)
    d1, d2 = PairDC(a, b), PairDC(c, d)
    assert (r1 == r2) == (d1 == d2)
    assert hash(r1) == hash(d1)
    assert repr(r1) == repr(d1).replace("PairDC", "Pair")
    assert as_dict(r1) == dataclasses.asdict(d1)


def test_defaults_keywords_and_fields_in_order():
    assert Pair(1) == Pair(a=1, b="x") == Pair(1, "x")
    t = Triple(1, c=(2,))
    assert (t.a, t.b, t.c) == (1, "x", (2,))
    assert Triple._fields == ("a", "b", "c")  # the ClassVar is not a field
    assert Triple.LIMIT == 3
    assert Pair(1) != Triple(1)  # exactly the same class, as for dataclasses
    assert Pair(1) != (1, "x")


def test_frozen():
    p = Pair(1)
    with pytest.raises(FrozenRecordError):
        p.a = 2  # type: ignore[misc]
    with pytest.raises(AttributeError):
        del p.b
    assert p == Pair(1)


@pytest.mark.parametrize(
    ("args", "kwargs", "message"),
    [
        ((), {}, "missing a"),
        ((1, "y", 3), {}, "takes 2 arguments"),
        ((1,), {"a": 2}, "two values for 'a'"),
        ((1,), {"z": 2}, "no field 'z'"),
    ],
)
def test_wrong_arguments_are_type_errors(args, kwargs, message):
    with pytest.raises(TypeError, match=message):
        Pair(*args, **kwargs)


def test_post_init_runs_on_construction_and_replace():
    assert Checked(1).n == Fraction(1)
    with pytest.raises(ValueError):
        Checked(-1)
    with pytest.raises(ValueError):
        replace(Checked(1), n=-2)
    assert replace(Triple(1), b="z") == Triple(1, "z")
    with pytest.raises(TypeError):
        replace(Pair(1), z=1)


def test_pickle_and_copy_round_trip():
    t = Triple(1, "q", (2, 3))
    for clone in (pickle.loads(pickle.dumps(t)), copy.copy(t), copy.deepcopy(t)):
        assert clone == t and type(clone) is Triple
    c = pickle.loads(pickle.dumps(Checked(Fraction(1, 3))))
    assert c.n == Fraction(1, 3)


def test_the_kept_hash_is_the_values_hash_and_never_pickled():
    t = Triple(1, "q", (2, 3))
    assert hash(t) == hash((1, "q", (2, 3))) == hash(t)  # computed once, then kept
    state = pickle.dumps(t)
    assert b"_record_hash" not in state and b"_record_hash" not in pickle.dumps(copy.copy(t))
    # in a process with another str hash (PYTHONHASHSEED) a kept hash would be wrong there
    code = (
        "import pickle, sys; sys.path.insert(0, 'tests'); "
        "import test_records as m; t = pickle.loads(sys.stdin.buffer.read()); "
        "print(hash(t) == hash((1, 'q', (2, 3))) and {t: 1}[m.Triple(1, 'q', (2, 3))] == 1)"
    )
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    env = {**os.environ, "PYTHONHASHSEED": "12345"}
    out = subprocess.run(
        [sys.executable, "-c", code], input=state, capture_output=True, env=env, cwd=root
    )  # no check=: the assertion shows stderr
    assert out.stdout.strip() == b"True", out.stderr
    assert replace(t, b="z") != t and hash(replace(t, b="z")) == hash((1, "z", (2, 3)))


def test_class_definition_errors():
    with pytest.raises(TypeError, match="mutable default"):

        class Bad(Record):
            xs: list[int] = []  # noqa: RUF012

    with pytest.raises(TypeError, match="has no default"):

        class Bad2(Record):
            a: int = 0
            b: int
