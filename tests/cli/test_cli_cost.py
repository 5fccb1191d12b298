"""benchmarks/cli_cost.py writes its record under its own key and leaves the others alone."""

import importlib.util
import json
import sys
from pathlib import Path

import pytest

BENCH = Path(__file__).resolve().parents[2] / "benchmarks"


@pytest.fixture(scope="module")
def cli_cost():
    sys.path.insert(0, str(BENCH))  # cli_cost imports its sibling `common`
    try:
        spec = importlib.util.spec_from_file_location("cli_cost", BENCH / "cli_cost.py")
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        yield module
    finally:
        sys.path.remove(str(BENCH))


def test_record_replaces_only_its_key(cli_cost, tmp_path):
    out = tmp_path / "results.json"
    others = {"speedup": 312.5, "headline": {"ratios": [1, 2]}, "cli": {"old": True}}
    out.write_text(json.dumps(others))
    cli_cost.write_record({"slipgait_step_warm": {"median": 0.8}}, out)
    back = json.loads(out.read_text())
    assert list(back) == ["speedup", "headline", "cli"]  # order kept too
    assert back["speedup"] == 312.5 and back["headline"] == others["headline"]
    assert back[cli_cost.KEY] == {"slipgait_step_warm": {"median": 0.8}}
    assert sorted(p.name for p in tmp_path.iterdir()) == ["results.json"]  # no temporary left


def test_record_starts_a_missing_file_and_refuses_a_foreign_one(cli_cost, tmp_path):
    out = tmp_path / "results.json"
    cli_cost.write_record({"a": 1}, out)
    assert json.loads(out.read_text()) == {cli_cost.KEY: {"a": 1}}
    out.write_text("[1, 2]")
    with pytest.raises(ValueError, match="JSON object"):
        cli_cost.write_record({"a": 1}, out)
    assert out.read_text() == "[1, 2]"


def test_the_warm_step_is_timed_against_python_startup_in_the_same_run(cli_cost, monkeypatch):
    timed = []

    def fake_wall(cmd, repeats):
        timed.append(cmd)
        median = 0.9 if cmd[1:2] == ["step"] else 0.05
        return {"median": median, "cpu": {"median": median / 2}}

    monkeypatch.setattr(cli_cost, "_wall", fake_wall)
    monkeypatch.setattr(cli_cost, "import_offenders", lambda module="slipgait.cli": {})
    record = cli_cost.measure(repeats=1)
    assert [sys.executable, "-c", "pass"] in timed
    assert [str(Path(sys.executable).parent / "slipgait"), *cli_cost.STEP_ARGS] in timed
    assert cli_cost.STEP_ARGS[0] == "step"
    assert record["step_warm_minus_startup"] == pytest.approx(0.85)
    assert record["step_within_target"] is True and record["step_target_s"] == 1.0
