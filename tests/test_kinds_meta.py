"""Meta-tests over the registry: every kind fulfils every duty, on many seeds.

Round trips over the seeds of the test depth (the quick depth: QUICK_SEEDS, chosen so that
every named mistake and null answer of every kind occurs, which the full depth proves over
1,000 seeds per kind, in the round trip itself): the key's canonical text checks as correct, each
misconception's answer is reported as that misconception, a perturbed answer fails, the
parameters validate to themselves, and (on a sample) the worked solution is built and
agrees with the key.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from fractions import Fraction

import pytest
from generated import generate

from cgtutor.kinds import get_kind, kind_names
from cgtutor.kinds.base import Verdict, distinct_misconceptions, values_match

FULL = os.environ.get("CGTUTOR_TEST_DEPTH") == "full"
#: The full depth's volume: 1,000 seeds per kind.
VOLUME_SEEDS = range(1000)
#: The quick depth's seeds: every misconception and null-answer code that any of the 1,000
#: seeds reaches first occurs by seed 14 (bump); the full depth's round trip checks that
#: these 40 reach every code the 1,000 do.
QUICK_SEEDS = range(40)
ROUND_TRIP_SEEDS = VOLUME_SEEDS if FULL else QUICK_SEEDS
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


def _credit_without(exp, nulls, changed_parts, given):
    """The score the credit model (docs/credit.md) gives the answer ``values`` of a named
    mistake: components right and outside the parts the mistake changes earn credit, unless
    a null answer is right there too; such a right "given-away" component does not count at
    all, every other one counts. ``given`` is the answer as parsed (the mistake's values
    written to the exercise's precision). An answer that is one constant everywhere (1, 2,
    −1 or ½ in an answer of several values, any one number in four or more where the key is
    not one number) shows nothing, whichever mistake it is too: 0."""
    tol = exp.tolerance
    part = exp.part_of()
    n = len(exp.values)
    vals = [g.value for g in given]
    if n >= 2 and len(set(vals)) == 1:
        for c in (1, 2, -1, Fraction(1, 2)):
            if all(tol.accepts(g, c) for g in given) and not all(
                tol.accepts_number(v, c) for v in exp.values
            ):
                return 0.0  # a guessed constant that the key is not
        if n >= 4 and not all(tol.accepts_number(v, exp.values[0]) for v in exp.values):
            return 0.0  # any one number where the key is not one number
    right = [tol.accepts(given[i], exp.values[i]) for i in range(n)]
    away = [any(tol.accepts_number(z.values[i], exp.values[i]) for z in nulls) for i in range(n)]
    credited = [right[i] and not away[i] and part[i] not in changed_parts for i in range(n)]
    counted = [not (right[i] and away[i]) or part[i] in changed_parts for i in range(n)]
    return sum(credited) / sum(counted) if any(counted) else 0.0


def _codes_over(name: str, seeds: range) -> set[str]:
    """Every misconception and null-answer code the variants of ``seeds`` name."""
    k = get_kind(name)
    codes: set[str] = set()
    for seed in seeds:
        params = generate(name, seed).params
        codes |= {m.code for m in k.misconceptions(params)}
        codes |= {z.code for z in k.null_answers(params)}
    return codes


@pytest.mark.parametrize("name", kind_names())
def test_quick_seeds_reach_several_codes(name):
    """A smoke check in the quick depth: the quick seeds name at least three mistakes."""
    assert len(_codes_over(name, QUICK_SEEDS)) >= 3


@pytest.mark.volume
@pytest.mark.parametrize("name", kind_names())
def test_round_trip_over_seeds(name, named):
    """Over the depth's generated variants (1,000 in the full depth): the key is correct; a
    null answer (all zeros, a copied input, the ambient term alone) scores 0; the named
    mistakes are pairwise distinct (and distinct from the key and the null answers), each is
    named alone and scores 0 on every part it changes; a mistake a kind names beyond those
    (``kept_apart``) may give another's answer, and then is named among the candidates; a
    perturbed answer fails."""
    k = get_kind(name)
    seen_codes: set[str] = set()
    seen_nulls: set[str] = set()
    for seed in ROUND_TRIP_SEEDS:
        ex = generate(name, seed)
        # generated parameters are JSON-serialisable and validate to themselves
        assert k.validate(json.loads(json.dumps(ex.params))) == ex.params, seed
        exp = k.expected(ex.params)
        for lang in ("en", "de"):
            res = k.check(ex.params, exp.canonical(lang), lang)
            assert res.verdict is Verdict.CORRECT, (seed, lang, exp.canonical(lang), res)
            assert res.score == 1.0
        nulls = k.null_answers(ex.params)
        seen_nulls |= {z.code for z in nulls}
        if exp.choices is None:
            assert any(z.code == "all-zero" or set(z.values) == {0} for z in nulls)
        for z in nulls:
            res = k.check(ex.params, exp.text_for(z.values, "en"), "en")
            assert res.score == 0 and res.verdict is Verdict.INCORRECT, (seed, z, res)
            assert res.code == z.code, (seed, z, res)
        wrong = k.misconceptions(ex.params)
        assert len({m.code for m in wrong}) >= 3
        # the mistakes the generator keeps apart are distinct; a kind may name more (issue
        # 21, its kept_apart() being the others) whose answers coincide with another's or a
        # null answer's: then every one is a candidate
        apart = getattr(k, "kept_apart", k.misconceptions)(ex.params)
        assert distinct_misconceptions(exp, apart, nulls), (seed, wrong)
        part = exp.part_of()
        for mis in wrong:
            res = named(k, ex.params, mis)
            text = exp.text_for(mis.values, "en")
            given = k.parse(ex.params, text, exp=exp).values
            hits = [m for m in wrong if values_match(given, m.values, exp.tolerance)]
            changed = {
                part[i]
                for m in hits
                for i in range(len(exp.values))
                if not exp.tolerance.accepts_number(m.values[i], exp.values[i])
            }
            # a null answer as grading reads them (a kind may add its own: a copied texture)
            evidence = k.null_evidence(ex.params, exp)[0]
            null_hit = any(values_match(given, z.values, exp.tolerance) for z in evidence)
            want = 0.0 if null_hit else _credit_without(exp, nulls, changed, given)
            assert res.score == pytest.approx(want), (seed, mis, res)
            assert res.score < 1
            seen_codes.add(mis.code)
        bad = _perturbed(exp)
        res = k.check(ex.params, bad, "en")
        assert res.verdict in (Verdict.INCORRECT, Verdict.PARTIAL), (seed, bad, res)
    assert seen_codes <= set(k.messages)
    if ROUND_TRIP_SEEDS is not QUICK_SEEDS:
        # the quick depth loses no path: what 1,000 seeds name, the quick seeds name too
        quick = _codes_over(name, QUICK_SEEDS)
        lost = (seen_codes | seen_nulls) - quick
        assert not lost, f"only seeds past {QUICK_SEEDS} name {sorted(lost)}"


#: The lighting generators' shares and forms over these seeds (the quick depth: 250, the same
#: bounds).
LIGHTING_SEEDS = VOLUME_SEEDS if FULL else range(250)


@pytest.mark.slow
def test_lighting_variants_stress_what_the_slides_stress():
    """A share of the diffuse and phong variants has a light behind the surface; no variant
    has N·L = 1 (then r_d ⊙ L_d is the answer and nothing is normalised); the specular and
    phong answers' exact forms stay short (each channel at most MAX_GENERATED_EXACT
    characters, as p/q: their directions all have rational lengths)."""
    from cgtutor.answers import fraction_text
    from cgtutor.kinds.lighting import _common as lc

    behind = {"diffuse": 0, "phong": 0}
    for name in ("diffuse", "specular", "phong"):
        for seed in LIGHTING_SEEDS:
            sc = lc.scene_of(generate(name, seed).params)
            assert not lc.cosine_is_one(sc), (name, seed)
            if name in behind:
                behind[name] += any(lc.behind(sc))
            if name != "diffuse":
                every = range(len(sc.lights)) if name == "phong" else None
                exact = lc.rational_answer(sc, specular=True, ambient=name == "phong",
                                           lights=every)  # fmt: skip
                assert exact is not None, (name, seed)
                assert max(len(fraction_text(v)) for v in exact) <= lc.MAX_GENERATED_EXACT
    n = len(LIGHTING_SEEDS)
    assert behind["diffuse"] >= n // 10 and behind["phong"] >= n // 10, behind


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


#: Seeds of the step meta-test in the full depth (every kind's solution as named steps,
#: practice --steps).
STEP_SEEDS = range(0, 1000, 10)
#: The quick depth's step seeds per kind: seed 0 and a few of STEP_SEEDS chosen so that every
#: step and every (step, step mistake code) pair that any of STEP_SEEDS reaches occurs (a
#: greedy cover); the full depth's step test checks that these reach all that STEP_SEEDS do.
QUICK_STEP_SEEDS: dict[str, tuple[int, ...]] = {
    "diffuse": (0, 20, 60, 100, 110, 250, 870),
    "specular": (0, 10, 50),
    "phong": (0, 360, 660, 680),
    "shading-count": (0, 280),
    "mesh-count": (0, 10),
    "texture-mapping": (0, 40, 80, 180, 450, 500),
    "texcoord": (0, 20),
    "wrap": (0,),
    "mipmap": (0, 600),
    "lod": (0,),
    "gouraud": (0, 20, 80, 150),
    "phong-shading": (0, 100),
    "bilinear": (0, 20, 180),
    "trilinear": (0, 20),
    "lightmap": (0, 60),
    "bump": (0, 10, 140),
    "envmap": (0, 40),
    "atlas": (0, 30),
}


def test_quick_step_seeds_name_every_kind():
    """Every kind has its quick step seeds, all of them among the full depth's."""
    assert set(QUICK_STEP_SEEDS) == set(kind_names())
    for name, seeds in QUICK_STEP_SEEDS.items():
        assert seeds and set(seeds) <= set(STEP_SEEDS), name


def _same(exp, a, b):
    return len(a) == len(b) and all(
        exp.tolerance.accepts_number(x, y) for x, y in zip(a, b, strict=True)
    )


@pytest.mark.volume
@pytest.mark.parametrize("name", kind_names())
def test_steps_over_seeds(name):
    """Every kind's steps, over the depth's step seeds (QUICK_STEP_SEEDS, or STEP_SEEDS in the
    full depth): named in ASCII, titled in both languages, ending in the whole answer; the key
    of each step checks as correct in both languages; given the right earlier values a step
    expects its key; each step mistake is named at its step, not correct; a step only builds
    on earlier ones. The full depth also checks that the quick seeds lose no path: every step
    and (step, mistake code) pair that STEP_SEEDS reach, the quick seeds reach too."""
    from cgtutor.kinds.base import SHARED_MESSAGES

    k = get_kind(name)
    reached: dict[int, set[tuple[str, str]]] = {}
    for seed in STEP_SEEDS if FULL else QUICK_STEP_SEEDS[name]:
        ex = generate(name, seed)
        steps = k.steps(ex.params)
        names = [st.name for st in steps]
        reached[seed] = {("step", n) for n in names}
        reached[seed] |= {(st.name, m.code) for st in steps for m in st.mistakes}
        assert steps and len(set(names)) == len(names), (seed, names)
        exp = k.expected(ex.params)
        last = steps[-1]
        assert _same(exp, last.key, exp.values), (seed, last.key, exp.values)
        right = {st.name: [Fraction(v) for v in st.key] for st in steps}
        for st, again in zip(steps, k.steps(ex.params, right), strict=True):
            assert _same(st.expected, again.expected.values, st.key), (seed, st.name)
        for i, st in enumerate(steps):
            assert st.name.isascii() and st.name.replace("_", "").isalnum(), st.name
            assert st.title_de and st.title_en and st.title_de != "" and st.title_en != ""
            assert set(st.after) <= set(names[:i]), (seed, st.name, st.after)
            assert _same(st.expected, st.expected.values, st.key), (seed, st.name)
            for lang in ("de", "en"):
                text = st.expected.text_for(st.key, lang)
                res = k.check_step(ex.params, st.name, text, lang)
                assert res.verdict is Verdict.CORRECT, (seed, st.name, text, res)
            for m in st.mistakes:
                assert m.code in k.messages or m.code in SHARED_MESSAGES, (st.name, m.code)
                assert not _same(st.expected, m.values, st.key), (seed, st.name, m.code)
                text = st.expected.text_for(m.values, "en")
                res = k.check_step(ex.params, st.name, text, "en")
                assert not res.correct and m.code in res.candidates, (seed, st.name, m, res)
    if FULL:
        quick = set().union(*(reached[s] for s in QUICK_STEP_SEEDS[name]))
        lost = {p: min(s for s in reached if p in reached[s])
                for p in set().union(*reached.values()) - quick}  # fmt: skip
        assert not lost, f"{name}: the quick step seeds miss (path: first seed) {lost}"


def _perturb(st):
    """A wrong value for step ``st`` that is still a slip of the method, so that it founds
    follow-through (issue 21, :func:`cgtutor.kinds.base.a_slip`): a whole number one off;
    of several values the first half moved well outside the tolerance, the rest right; a
    single value 5 % off (within the 10 % of a slip)."""
    n = len(st.key)
    out = []
    for i, v in enumerate(st.key):
        f = Fraction(v)
        if st.expected.integer:
            out.append(f + 1)
        elif n == 1:
            out.append(f * Fraction(21, 20))
        else:
            out.append(f + Fraction(1, 2) + abs(f) / 3 if i < n // 2 else f)
    return out


@pytest.mark.parametrize("name", kind_names())
def test_follow_through_is_live_for_every_kind(name):
    """Every kind has, on some of its first 40 seeds, a step that builds on an earlier one, and
    a wrong earlier value carries into it: the later step computed from the wrong value is
    credited as follow-through, while that same value without the wrong earlier one is not
    correct."""
    k = get_kind(name)
    for seed in range(40):
        ex = generate(name, seed)
        steps = k.steps(ex.params)
        by_name = {st.name: st for st in steps}
        for later in steps:
            for earlier_name in later.after:
                earlier = by_name[earlier_name]
                if earlier.expected.choices is not None:
                    continue
                wrong = _perturb(earlier)
                given = {earlier_name: wrong}
                moved = next(x for x in k.steps(ex.params, given) if x.name == later.name)
                if moved.expected.choices is not None or _same(
                    moved.expected, moved.expected.values, later.key
                ):
                    continue  # this wrong value happens to change nothing later
                text = moved.expected.text_for(moved.expected.values, "en")
                res = k.check_step(ex.params, later.name, text, "en", given=given)
                if res.correct and "follow-through" in res.basis:
                    alone = k.check_step(ex.params, later.name, text, "en")
                    assert not alone.correct, (seed, later.name, text)
                    return
    pytest.fail(f"{name}: no step credited a later value computed from a wrong earlier one")


def _answers_in_parts(k, params, rng):
    """Exact answers of the key's length: the key, mistakes' values, zeros, and the key with
    some parts moved (slips, far values, whole numbers off by one)."""
    exp = k.expected(params)
    key = [Fraction(v) for v in exp.values]
    out = [key, [Fraction(0)] * len(key)]
    out += [[Fraction(v) for v in m.values] for m in k.misconceptions(params)
            if len(m.values) == len(key)]  # fmt: skip
    if exp.parts and len(exp.parts[0]) == 3:  # a first vector along each axis (envmap's
        for axis in range(6):  # sphere map has no m for R = (0, 0, -1))
            moved = list(key)
            for j, i in enumerate(exp.parts[0]):
                moved[i] = Fraction((j == axis % 3) * (1 if axis < 3 else -1))
            out.append(moved)
    for _ in range(12):
        moved = list(key)
        for idx in exp.parts or ():
            if rng.random() < 0.5:
                f = rng.choice([Fraction(21, 20), Fraction(3), Fraction(-1), Fraction(1, 7)])
                for i in idx:
                    moved[i] = moved[i] * f + rng.choice([0, 1, Fraction(1, 3)])
        out.append(moved)
    return exp, out


@pytest.mark.parametrize("name", kind_names())
def test_follows_is_a_promise_kept(name):
    """Where a kind promises follow-through (:meth:`Kind.follows`), it gives values for every
    exact answer of the key's length; and grading that skips it where the first wrong part is
    unfounded gives the same flags as grading that asks for it."""
    import random

    from cgtutor.answers import Scalar
    from cgtutor.kinds import base as kb

    k = get_kind(name)
    rng = random.Random(21)
    for seed in QUICK_SEEDS[:15]:
        params = generate(name, seed).params
        exp = k.expected(params)
        if exp.choices is not None or exp.parts is None:
            continue
        exp, answers = _answers_in_parts(k, params, rng)
        wrong = k.misconceptions(params)

        class Asks(type(k)):  # the same kind, promising nothing: follow_through is asked
            def follows(self, params):
                return False

        asks = Asks()
        for vals in answers:
            if k.follows(params):
                assert k.follow_through(params, vals) is not None, (seed, vals)
            given = [Scalar(float(v), v, None) for v in vals]
            comps = [exp.tolerance.accepts(g, t) for g, t in zip(given, exp.values)]
            void = kb._void_part(exp, given, comps)
            assert kb._followed(k, params, exp, given, comps, wrong, void=void) == kb._followed(
                asks, params, exp, given, comps, wrong, void=void
            ), (seed, vals)


@pytest.mark.parametrize("name", kind_names())
def test_the_key_alone_is_the_key_with_the_mistakes(name):
    """``Kind.key`` (the key without the named mistakes, where a kind has ``compute_key``: the
    JSON export, the key file and the records ask for it alone) is ``compute``'s key, on
    fresh memos, for the generated seeds and every question a kind asks."""
    from cgtutor.kinds.base import forget_variants

    k = get_kind(name)
    for seed in QUICK_SEEDS:
        p = generate(name, seed).params
        forget_variants()
        k.__dict__.pop("_solved", None)
        alone = k.key(p)
        assert alone == k.compute(p)[0], (name, seed)
