"""The tutor's practice session, end to end on piped standard input (one line, one input),
and the session engine with a scripted terminal (no terminal needed)."""

from __future__ import annotations

import json
import math
from fractions import Fraction

import pytest

from cgtutor.kinds import get_kind, kind_names
from cgtutor.sheets.sheet import generate
from cgtutor.tutor import Session, Settings

# diffuse@7 (read off `cgtutor show diffuse@7 --lang en`): x = (1, 1, 2), n = (0, 1, 1),
# one white light at (5, 3, 8), r_d = (0.4, 0.6, 0.7). By hand: L = (4, 2, 6)/√56,
# N = (0, 1, 1)/√2, N·L = 8/√112 = 2/√7, so the diffuse colour is r_d · 2/√7.
COS = 2 / math.sqrt(7)
DIFFUSE_7 = " ".join(f"{c * COS:.3f}" for c in (0.4, 0.6, 0.7))


def test_the_statement_of_diffuse_7_is_the_one_computed_by_hand():
    p = generate("diffuse", 7).params
    assert p["point"] == [1, 1, 2] and p["normal"] == [0, 1, 1]
    assert [lt["position"] for lt in p["lights"]] == [[5, 3, 8]]
    assert DIFFUSE_7 == "0.302 0.454 0.529"


def test_wrong_then_right_then_quit(run):
    """The issue's done-when: a wrong answer, then the right one, then q."""
    res = run(
        "practice", "diffuse", "--seed", "7", "--lang", "en",
        input=f"0.5 0.5 0.5\n{DIFFUSE_7}\nq\n",
    )  # fmt: skip
    assert res.exit_code == 0, res.output
    out = res.output
    wrong = out.index("incorrect  score 0.00")
    right = out.index("correct  score 1.00")
    assert wrong < right
    # the same exercise: no second statement between the two verdicts
    assert out.count("Exercise 1/5") == 1 and "Exercise 2/5" not in out
    assert "Answer (attempt 2/3)> " + DIFFUSE_7 in out
    summary = out[out.index("Summary") :]
    assert "diffuse@7" in summary
    row = next(line for line in summary.splitlines() if "diffuse@7" in line)
    assert row.split("│")[3].strip() == "2"  # two attempts
    assert row.split("│")[5].strip() == "0.75"  # the second attempt: 1 − 0.25
    assert out.rstrip().endswith("Score: 0.75 of 1")


def test_keys_and_rules_are_stated_once_at_the_start(run):
    res = run("practice", "diffuse", "--seed", "7", "--lang", "de", input="q\n")
    head = res.output.split("Aufgabe 1/5")[0]
    assert "h Hinweis" in head and "s Lösung" in head and "q Ende" in head
    assert "n andere Variante" in head and "hilfe" in head
    assert "3 Versuche je Aufgabe, ab dem zweiten je 25 % Abzug; Hinweise kosten nichts." in head
    assert res.output.count("Tasten:") == 1
    assert all(len(line) <= 80 for line in head.splitlines())


def test_german_words_for_the_keys(run):
    res = run("practice", "diffuse", "--seed", "7", "--lang", "de", input="hilfe\nende\n")
    assert res.exit_code == 0
    assert "Hinweis 1/" in res.output
    assert "nicht lesbar" not in res.output


def test_attempts_run_out_then_the_solution_is_offered(run):
    res = run(
        "practice", "diffuse", "--seed", "7", "--lang", "en", "--attempts", "2",
        input="0.5 0.5 0.5\n0.4 0.4 0.4\ns\n\nq\n",
    )  # fmt: skip
    out = res.output
    assert res.exit_code == 0
    assert "Answer (attempt 3/" not in out
    assert "No attempts left" in out
    after = out[out.index("No attempts left") :]
    assert "Answer: " in after  # the worked solution's last line
    # a pause after the solution: the next exercise comes only after Enter
    assert after.index("Enter → next") < after.index("Exercise 2/5")
    assert "Score: 0.00 of 1" in out


def test_garbage_is_not_an_attempt(run):
    res = run(
        "practice", "diffuse", "--seed", "7", "--lang", "en",
        input=f"foo bar\n{DIFFUSE_7}\nq\n",
    )  # fmt: skip
    assert "does not count as an attempt" in res.output
    assert "Answer (attempt 1/3)> " + DIFFUSE_7 in res.output
    assert "Score: 1.00 of 1" in res.output


def test_hints_escalate_and_cost_what_is_set(run):
    res = run(
        "practice", "diffuse", "--seed", "7", "--lang", "en", "--hint-cost", "0.1", "--json",
        input=f"h\nh\nh\n{DIFFUSE_7}\nq\n",
    )  # fmt: skip
    assert res.exit_code == 0
    log = json.loads(res.stdout)
    ex = log["exercises"][0]
    assert ex["hints"] == [1, 2, 3]
    assert ex["score"] == pytest.approx(1 - 3 * 0.1)
    assert log["settings"] == {"attempts": 3, "penalty": 0.25, "hint_cost": 0.1, "steps": False}
    levels = get_kind("diffuse").hint_ladder(generate("diffuse", 7).params, "en")
    assert len(levels) >= 3
    # level 1 the idea, level 2 the formulas, level 3 the first step with the numbers
    err = res.stderr
    assert err.index("Hint 1/") < err.index("Hint 2/") < err.index("Hint 3/")
    assert levels[1][0] in err and levels[2][0] in err
    assert "0.302" not in err.split(DIFFUSE_7)[0]  # no hint gives the answer away


def test_another_variant_after_a_solved_one(run):
    res = run(
        "practice", "diffuse", "--seed", "7", "--count", "1", "--lang", "en", "--json",
        input=f"{DIFFUSE_7}\nn\nq\n",
    )  # fmt: skip
    log = json.loads(res.stdout)
    refs = [e["exercise"] for e in log["exercises"]]
    assert refs[0] == "diffuse@7" and len(refs) == 2 and refs[1].startswith("diffuse@")
    assert refs[1] != refs[0]
    assert "Exercise 2/2" in res.stderr
    assert log["ended_by"] == "quit"


def test_end_of_input_ends_cleanly_with_the_score_on_its_own_line(run):
    res = run("practice", "diffuse", "--seed", "7", "--lang", "de", input="0.5 0.5 0.5\n")
    assert res.exit_code == 0
    lines = res.output.rstrip().splitlines()
    assert lines[-1] == "Punkte: 0,00 von 1"
    assert not any(line.startswith("Antwort") and "Punkte" in line for line in lines)


def test_log_file_is_the_json_of_the_session(run, tmp_path):
    log = tmp_path / "log.json"
    res = run(
        "practice", "diffuse", "--seed", "7", "--lang", "en", "--log", str(log),
        input=f"0.5 0.5 0.5\n{DIFFUSE_7}\nq\n",
    )  # fmt: skip
    assert res.exit_code == 0
    data = json.loads(log.read_text("utf-8"))
    a = data["exercises"][0]["attempts"]
    assert [x["verdict"] for x in a] == ["incorrect", "correct"]
    assert [x["earned"] for x in a] == [0.0, 0.75]
    assert data["score"] == 0.75 and data["out_of"] == 1


class Scripted:
    """A terminal that types the given lines and records what it is shown."""

    def __init__(self, lines, *, interrupt_at=None):
        self.lines = list(lines)
        self.interrupt_at = interrupt_at
        self.asked = 0
        self.shown: list[tuple[str, object]] = []

    def ask(self, prompt):
        self.asked += 1
        if self.interrupt_at is not None and self.asked == self.interrupt_at:
            raise KeyboardInterrupt
        return self.lines.pop(0) if self.lines else None

    def keys(self, lines):
        self.shown.append(("keys", lines))

    def exercise(self, index, total, kind, ex, st):
        self.shown.append(("exercise", (index, total, ex.id)))

    def result(self, res, note=""):
        self.shown.append(("result", res))

    def solution(self, sol):
        self.shown.append(("solution", sol))

    def hint(self, level, levels, lines):
        self.shown.append(("hint", level))

    def say(self, line):
        self.shown.append(("say", line))

    def summary(self, log):
        self.shown.append(("summary", log))


def test_ctrl_c_ends_the_session_with_a_summary():
    term = Scripted(["0.5 0.5 0.5"], interrupt_at=2)
    log = Session(term, [("diffuse", 7), ("diffuse", 8)], lang="en").run()
    assert log.ended_by == "interrupt"
    assert term.shown[-1][0] == "summary"
    assert len(log.exercises[0].attempts) == 1


def test_steps_follow_through_in_a_session():
    """lod's steps build on each other: a wrong ρ, then λ computed from it, is credited as
    follow-through (the step's verdict is correct, its basis says why)."""
    kind = get_kind("lod")
    ex = generate("lod", 3)
    chain = kind.steps(ex.params)
    assert [st.name for st in chain][:2] == ["rho", "lam"]
    first = chain[0]
    # a wrong ρ that is evidence of the method (issue 21): the smaller footprint
    # 1·1024/100 = 10.24 (min-footprint) instead of max(4·1024/40, 10.24) = 102.4, by hand
    wrong = [Fraction(256, 25)]
    given = {first.name: wrong}
    second = kind.steps(ex.params, given)[1]
    assert second.after and first.name in second.after
    text1 = first.expected.text_for(wrong, "en")
    text2 = second.expected.text_for(second.expected.values, "en")
    term = Scripted([text1, "w", text2, "q"])
    log = Session(term, [("lod", 3)], lang="en", settings=Settings(steps=True)).run()
    steps = log.exercises[0].steps
    assert steps[0].score == 0.0
    assert steps[1].attempts[0].verdict == "correct"
    assert "follow-through" in steps[1].attempts[0].basis


def test_settings_refuse_nonsense():
    with pytest.raises(ValueError):
        Settings(attempts=0)
    with pytest.raises(ValueError):
        Settings(penalty=2)
    assert [Settings().factor(k) for k in (1, 2, 3, 5, 9)] == [1.0, 0.75, 0.5, 0.0, 0.0]


def test_check_one_step_with_the_students_own_earlier_value(run):
    """lod@3 (1024² texture, 40 × 100 pixels, coordinates up to (4, 1)): by hand
    ρ = max(4·1024/40, 1·1024/100) = 102.4. With the student's own wrong ρ = 10.24 (the
    smaller footprint, a named mistake: evidence, issue 21), λ = log₂ 10.24 = 10 − log₂ 100
    ≈ 3.36 is follow-through; the same λ alone is wrong (log₂ 102.4 ≈ 6.68). ρ = 4 is no
    slip (96 % off, no named mistake): λ = log₂ 4 = 2 from it earns nothing."""
    res = run(
        "check", "lod@3", "--step", "lam", "3.36", "--given", "rho=10.24", "--lang", "en",
        "--json",
    )  # fmt: skip
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    assert data["step"] == "lam" and data["basis"] == ["follow-through"]
    res = run("check", "lod@3", "--step", "lam", "3.36", "--lang", "en")
    assert res.exit_code == 1
    res = run("check", "lod@3", "--step", "lam", "2", "--given", "rho=4", "--lang", "en")
    assert res.exit_code == 1  # credited as follow-through before issue 21
    res = run("check", "lod@3", "--step", "lam", f"{math.log2(102.4):.2f}", "--lang", "en")
    assert res.exit_code == 0, res.output
    res = run("check", "lod@3", "--step", "nope", "2", "--lang", "en")
    assert res.exit_code == 2 and "rho" in res.stderr  # names the steps there are


def test_practice_steps_on_piped_input_shows_follow_through(run):
    res = run(
        "practice", "lod", "--seed", "3", "--steps", "--lang", "en", "--json",
        input="10.24\nw\n3.36\nq\n",  # ρ from the smaller footprint, λ = log₂ 10.24
    )  # fmt: skip
    assert res.exit_code == 0, res.stderr
    log = json.loads(res.stdout)
    steps = log["exercises"][0]["steps"]
    assert [s["step"] for s in steps] == ["rho", "lam", "d"]  # quit at d
    assert steps[2]["attempts"] == []
    assert steps[1]["attempts"][0]["basis"] == ["follow-through"]
    assert "Follow-through" in res.stderr
    n = len(get_kind("lod").steps(generate("lod", 3).params))
    assert log["exercises"][0]["score"] == round(1 / n, 6)  # one step of n credited


def test_a_step_answer_of_the_wrong_length_is_not_carried_on(run):
    res = run(
        "practice", "diffuse", "--seed", "7", "--steps", "--lang", "en", "--json",
        input="1.5\nw\n0 0 0\n0 0 0\n0 0 0\n1\n1\n1\nq\n",
    )  # fmt: skip
    assert res.exit_code == 0, res.stderr
    assert "Traceback" not in res.stderr and "Internal error" not in res.stderr


def test_a_real_ctrl_c_ends_practice_with_the_score_on_its_own_line():
    """SIGINT (what Ctrl-C sends) while practice waits for an answer: the session ends,
    the summary and the score follow on lines of their own, exit 0, no traceback."""
    import os
    import signal
    import subprocess
    import sys
    import time

    if os.name != "posix":
        pytest.skip("POSIX signals")
    env = {**os.environ, "COLUMNS": "80", "NO_COLOR": "1"}
    proc = subprocess.Popen(
        [sys.executable, "-m", "cgtutor", "practice", "diffuse", "--seed", "7", "--lang", "de"],
        stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),  # noqa: PLW1509
    )  # fmt: skip
    assert proc.stdin is not None and proc.stdout is not None
    proc.stdin.write(b"0.5 0.5 0.5\n")
    proc.stdin.flush()
    deadline = time.monotonic() + 60
    seen = b""
    while b"Versuch 2/3" not in seen and time.monotonic() < deadline:
        seen += os.read(proc.stdout.fileno(), 4096)
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=60)
    text = (seen + out).decode()
    assert proc.returncode == 0, err.decode()
    assert "Traceback" not in err.decode()
    lines = text.rstrip().splitlines()
    assert lines[-1] == "Punkte: 0,00 von 1"
    assert any(line.startswith("Antwort (Versuch 2/3)>") for line in lines)
    assert not any(line.startswith("Antwort") and "Punkte" in line for line in lines)


@pytest.mark.usefixtures("english")
def test_practice_a_shipped_sheet_with_its_own_settings(run, tmp_path):
    res = run("practice", "slides", "--lang", "en", "--json", input="q\n")
    assert res.exit_code == 0, res.stderr
    assert "Exercise 1/5" in res.stderr and "slides#diffus" in res.stderr
    sheet = tmp_path / "p.toml"
    sheet.write_text(
        'title = "p"\nlang = "en"\npractice = { attempts = 2, hint_cost = 0.1 }\n'
        '[[exercise]]\nid = "m"\nkind = "mipmap"\nchannel = [[1, 2], [3, 4]]\n',
        encoding="utf-8",
    )
    # level 1 of [[1, 2], [3, 4]] by hand: (1 + 2 + 3 + 4)/4 = 2.5
    res = run("practice", str(sheet), "--json", input="h\n9\n2.5\nq\n")
    assert res.exit_code == 0, res.stderr
    log = json.loads(res.stdout)
    assert log["settings"]["attempts"] == 2 and log["settings"]["hint_cost"] == 0.1
    ex = log["exercises"][0]
    assert ex["exercise"] == f"{sheet}#m"
    assert ex["score"] == pytest.approx(0.75 - 0.1)  # second attempt, one hint
    res = run("practice", str(sheet), "--attempts", "1", "--json", input="9\nq\n")
    assert json.loads(res.stdout)["settings"]["attempts"] == 1  # the option wins
    sheet.write_text(sheet.read_text("utf-8").replace("attempts = 2", "attempts = 0"), "utf-8")
    res = run("practice", str(sheet))
    assert res.exit_code == 2 and "practice.attempts" in res.stderr
    res = run("practice", "nosuch")
    assert res.exit_code == 2 and "neither a kind" in res.stderr


@pytest.mark.parametrize("name", kind_names())
def test_steps_session_for_every_kind(name):
    """`practice --steps` for every kind: each step answered with its key, in German, is
    correct at the first attempt, and the exercise scores 1."""
    kind = get_kind(name)
    ex = generate(name, 3, lang="de")
    lines = [st.expected.text_for(st.key, "de") for st in kind.steps(ex.params)]
    term = Scripted([*lines, "q"])
    log = Session(term, [(name, 3)], lang="de", settings=Settings(steps=True)).run()
    steps = log.exercises[0].steps
    assert [s.name for s in steps] == [st.name for st in kind.steps(ex.params)]
    assert all(len(s.attempts) == 1 and s.attempts[0].verdict == "correct" for s in steps)
    assert log.exercises[0].score == 1.0 and log.exercises[0].solved


def test_steps_a_right_zero_that_shows_nothing_counts_neither_way():
    """diffuse@0 has two lights, the second behind the surface: its term diff2 is 0 0 0 (the
    key), so all zeros gets it right without any working (issue 21). Zeros then ``w`` at every
    step: every other step's zeros are a degenerate value (0), diff2's right zeros count
    neither way, so the mean over the 6 counted steps is 0 (it was 1/7 before). Every step
    answered with its key: 6 of 6 counted steps, 1."""
    kind = get_kind("diffuse")
    chain = kind.steps(generate("diffuse", 0).params)
    assert [st.name for st in chain] == ["L1", "NL1", "diff1", "L2", "NL2", "diff2", "sum"]
    assert chain[5].key == (0, 0, 0) and all(any(v != 0 for v in st.key) for st in chain[:5])
    lines = []
    for st in chain:
        lines.append(" ".join("0" for _ in st.key))
        if st.name != "diff2":
            lines.append("w")
    log = Session(Scripted(lines), [("diffuse", 0)], lang="en", settings=Settings(steps=True)).run()
    ex = log.exercises[0]
    assert ex.steps[5].attempts[0].basis == ("given-away",) * 3
    assert ex.best == 0.0
    keys = [st.expected.text_for(st.key, "en") for st in chain]
    log = Session(Scripted(keys), [("diffuse", 0)], lang="en", settings=Settings(steps=True)).run()
    assert log.exercises[0].best == 1.0
