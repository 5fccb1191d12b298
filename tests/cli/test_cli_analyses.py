"""``slipgait fixed-points`` and ``slipgait plan``: output, exit status and one-line errors."""

import json

import pytest

from slipgait import step
from slipgait.cli import main

W_FIXED = ["--r", "0.9762897750679743", "--vy", "0"]


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_fixed_points_json(capsys):
    code, out, err = run(capsys, "fixed-points", "W", "--alpha", "70", "--json")
    assert code == 0 and err == ""
    data = json.loads(out)
    assert data["gait"] == "W" and data["alpha"] == 70.0 and data["energy"] == 820.0
    assert data["n_fixed_points"] == 1
    (fp,) = data["fixed_points"]
    assert fp["stable"] is True and fp["vy"] == 0.0
    assert len(fp["eigenvalues"]) == 2 and all(len(e) == 2 for e in fp["eigenvalues"])
    assert max(abs(complex(*e)) for e in fp["eigenvalues"]) < 1.0
    res = step("W", fp["r"], fp["vy"], 70.0)
    assert abs(res.r - fp["r"]) < 1e-9 and abs(res.vy) < 1e-9


def test_fixed_points_text(capsys):
    code, out, err = run(capsys, "fixed-points", "R", "--alpha", "85")
    assert code == 0 and err == ""
    lines = out.strip().splitlines()
    assert lines[0].startswith("R at alpha = 85.00 deg, E = 820 J: 1 symmetric fixed point")
    assert "unstable" in lines[1] and "r* = 0.869" in lines[1]
    code, out, _ = run(capsys, "fixed-points", "GR", "--alpha", "80")
    assert code == 0 and "0 symmetric fixed points" in out


@pytest.mark.parametrize(
    "argv, needle",
    [
        (["fixed-points", "Q", "--alpha", "70"], "unknown gait"),
        (["fixed-points", "W", "--alpha", "95"], "alpha"),
        (["fixed-points", "W", "--alpha", "70", "--energy", "700"], "too low"),
        (["fixed-points", "W", "--alpha", "nan"], "not a finite number"),
        (["plan", *W_FIXED, "--to", "X"], "unknown gait"),
        (["plan", "--r", "0.7", "--vy", "0", "--to", "W"], "outside the energy disk"),
        (["plan", *W_FIXED, "--to", "W", "--energy", "700"], "too low"),
        (["plan", *W_FIXED, "--to", "W", "--alpha-max", "95"], "--alpha-max"),
        (["plan", *W_FIXED, "--to", "W", "--trials", "5"], "--noise"),
        (["plan", *W_FIXED, "--to", "W", "--noise", "-1"], "--noise"),
    ],
)
def test_bad_input_is_one_line_with_status_2(capsys, argv, needle):
    code, out, err = run(capsys, *argv)
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and err.startswith("slipgait: error:")
    assert needle in err
    assert "Traceback" not in err


def test_plan_json_with_noise_free_monte_carlo(capsys):
    code, out, err = run(
        capsys,
        "plan",
        *W_FIXED,
        "--from",
        "W",
        "--to",
        "GR",
        "--max-steps",
        "4",
        "--noise",
        "0",
        "--trials",
        "2",
        "--json",
    )
    assert code == 0 and err == ""
    data = json.loads(out)
    assert data["ok"] is True and data["verified"] is True and data["from"] == "W"
    assert data["gaits"][-1] == "GR"
    for s in data["steps"]:
        assert s["window"][0] <= s["alpha"] <= s["window"][1] and s["margin"] >= 0.0
    assert data["goal"]["gait"] == "GR" and data["goal"]["hold_steps"] == 25
    assert data["monte_carlo"]["success_rate"] == 1.0


def test_plan_text(capsys):
    code, out, err = run(capsys, "plan", "--r", "0.982", "--vy", "0", "--from", "GR", "--to", "W")
    assert code == 0 and err == ""
    assert out.startswith("plan to W at E = 820 J")
    assert "goal: fixed point of W" in out and "(stable," in out


def test_infeasible_plan_exits_1(capsys):
    code, out, err = run(capsys, "plan", *W_FIXED, "--to", "GR", "--require-stable")
    assert code == 1 and err == ""
    assert (
        out.startswith("no plan: GR has no self-stable fixed point")
        and len(out.strip().splitlines()) == 1
    )
    code, out, err = run(capsys, "plan", *W_FIXED, "--to", "GR", "--require-stable", "--json")
    assert code == 1
    data = json.loads(out)
    assert data["ok"] is False and "self-stable" in data["reason"]
