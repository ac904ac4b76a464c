"""Meta-tests over the registry: every kind fulfils every duty, on many seeds.

Round trips over 1,000 seeds per kind: the key's canonical text checks as correct, each
misconception's answer is reported as that misconception, a perturbed answer fails, the
parameters validate to themselves, and (on a sample) the worked solution is built and
agrees with the key.
"""

from __future__ import annotations

import json
import subprocess
import sys
from fractions import Fraction

import pytest

from cgtutor.kinds import get_kind, kind_names
from cgtutor.kinds.base import Verdict
from cgtutor.sheets.sheet import generate

ROUND_TRIP_SEEDS = range(1000)
EXPLAIN_SEEDS = range(0, 1000, 50)


def _perturbed(exp):
    """An answer that must fail: the first component moved well outside the tolerance."""
    vals = list(exp.values)
    if exp.choices is not None:
        return exp.choices[(int(vals[0]) + 1) % len(exp.choices)]
    v = vals[0]
    step = Fraction(1) if exp.integer else Fraction(1, 2) + abs(Fraction(v)) / 3
    vals[0] = Fraction(v) + step if isinstance(v, Fraction) else float(v) + float(step)
    return exp.text_for(vals, "en")


@pytest.mark.parametrize("name", kind_names())
def test_registry_kind_has_every_duty(name):
    k = get_kind(name)
    assert k.name == name
    assert k.title_de and k.title_en
    ex = generate(name, 0)
    for lang in ("de", "en"):
        st = k.statement(ex.params, lang)
        assert st.text.strip() and st.answer_format.strip()
    mis = k.misconceptions(ex.params)
    codes = {m.code for m in mis}
    assert len(codes) >= 3, f"{name}: at least three named misconceptions"
    for code in k.messages:
        de, en = k.messages[code]
        assert de.strip() and en.strip() and de != en


@pytest.mark.slow  # 1,000 seeds per kind: ~90 s for all kinds together
@pytest.mark.parametrize("name", kind_names())
def test_round_trip_over_seeds(name):
    k = get_kind(name)
    seen_codes: set[str] = set()
    for seed in ROUND_TRIP_SEEDS:
        ex = generate(name, seed)
        # generated parameters are JSON-serialisable and validate to themselves
        assert k.validate(json.loads(json.dumps(ex.params))) == ex.params, seed
        exp = k.expected(ex.params)
        for lang in ("en", "de"):
            res = k.check(ex.params, exp.canonical(lang), lang)
            assert res.verdict is Verdict.CORRECT, (seed, lang, exp.canonical(lang), res)
            assert res.score == 1.0
        wrong = k.misconceptions(ex.params)
        assert len({m.code for m in wrong}) >= 3
        for mis in wrong:
            text = exp.text_for(mis.values, "en")
            res = k.check(ex.params, text, "en")
            assert res.code == mis.code, (seed, mis, text, res)
            assert res.verdict is not Verdict.CORRECT
            seen_codes.add(mis.code)
        bad = _perturbed(exp)
        res = k.check(ex.params, bad, "en")
        assert res.verdict in (Verdict.INCORRECT, Verdict.PARTIAL), (seed, bad, res)
    assert seen_codes <= set(k.messages)


@pytest.mark.parametrize("name", kind_names())
def test_same_seed_same_exercise(name):
    assert generate(name, 12345).params == generate(name, 12345).params
    assert any(generate(name, s).params != generate(name, 12345).params for s in range(5))


@pytest.mark.parametrize("name", kind_names())
def test_explain_on_sample(name):
    k = get_kind(name)
    for seed in EXPLAIN_SEEDS:
        ex = generate(name, seed)
        for lang in ("de", "en"):
            sol = k.explain(ex.params, lang)
            assert sol.steps and sol.answer_exact
            for s in sol.steps:
                assert "nan" not in (s.exact + s.decimal).lower()
        # the worked solution's decimal answer is accepted by check
        exp = k.expected(ex.params)
        if exp.choices is None:
            res = k.check(ex.params, sol.answer_decimal, "en")
            assert res.verdict is Verdict.CORRECT, (seed, sol.answer_decimal, res)


def test_check_path_does_not_import_sympy():
    code = (
        "import sys\n"
        "from cgtutor.kinds import get_kind, kind_names\n"
        "from cgtutor.sheets.sheet import generate\n"
        "for n in kind_names():\n"
        "    k = get_kind(n); ex = generate(n, 3)\n"
        "    k.check(ex.params, k.expected(ex.params).canonical('en'))\n"
        "    k.statement(ex.params, 'de')\n"
        "assert 'sympy' not in sys.modules, 'sympy was imported'\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True)
