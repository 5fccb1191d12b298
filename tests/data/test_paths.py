"""Layout of the results folder, and the Snakemake rules spelling no file name of their own."""

import re
from pathlib import Path

import pytest

from slipgait.data import paths
from slipgait.data.paths import energy_tag, format_energy, parse_energy_tag, result_path

WORKFLOW = Path(__file__).resolve().parents[2] / "workflow"


@pytest.mark.parametrize(
    "energy, tag",
    [(820, "E820"), (820.0, "E820"), (820.5, "E820.5"), (780.25, "E780.25"), (1000, "E1000")],
)
def test_energy_tags(energy, tag):
    assert energy_tag(energy) == tag
    assert parse_energy_tag(tag) == float(energy)
    assert parse_energy_tag(f"results/{tag}") == float(energy)
    assert result_path("results", energy, "maps.nc").as_posix() == f"results/{tag}/maps.nc"


@pytest.mark.parametrize("bad", [0.0, -5.0, float("nan"), float("inf"), 1e20])
def test_energy_format_rejects(bad):
    with pytest.raises(ValueError):
        format_energy(bad)


@pytest.mark.parametrize("bad", ["820", "Eabc", "E8.2.0", "E-5"])
def test_parse_energy_tag_rejects(bad):
    with pytest.raises(ValueError, match="energy folder"):
        parse_energy_tag(bad)


def test_chunk_and_pattern_names():
    assert paths.chunk_label(7) == "007"
    assert paths.chunk_name(7) == "maps_007.nc"
    assert re.fullmatch(paths.CHUNK_PATTERN, paths.chunk_label(999))
    with pytest.raises(ValueError, match="chunk index"):
        paths.chunk_label(1000)
    assert paths.figure_name("viability.png") == "figures/viability.png"
    assert paths.log_name("mesh") == "logs/mesh.log"
    assert paths.param_set_pattern("results/", paths.MAPS) == "results/{pset}/maps.nc"
    assert paths.param_set_pattern("res", paths.MESH, "E820") == (
        result_path("res", 820.0, paths.MESH).as_posix()
    )


# --- parameter sets ----------------------------------------------------------------------

REFERENCE = {"m": 80.0, "k": 15000.0, "r0": 1.0, "g": 9.81}


@pytest.mark.parametrize(
    "values, tag",
    [
        ({"energy": 820}, "E820"),
        # a parameter at its reference value is not written: the energy study's folders
        ({"energy": 820.0, "k": 15000, "m": 80.0, "r0": 1, "g": 9.81}, "E820"),
        ({"energy": 820, "k": 12000}, "E820_k12000"),
        ({"energy": 820.5, "k": 12500.25}, "E820.5_k12500.25"),
        ({"energy": 1300, "k": 12000, "m": 70}, "E1300_m70_k12000"),
        ({"energy": 820, "r0": 0.9, "g": 1.62}, "E820_r00.9_g1.62"),
    ],
)
def test_param_set_names_round_trip(values, tag):
    assert paths.format_param_set(values, REFERENCE) == tag
    assert re.fullmatch(paths.PARAM_SET_PATTERN, tag)
    full = paths.parse_param_set(tag, REFERENCE)
    assert list(full) == ["m", "k", "r0", "g", "energy"]  # slipgait.Params' order
    assert full == {**REFERENCE, **{k: float(v) for k, v in values.items()}}
    assert paths.format_param_set(full, REFERENCE) == tag
    # without a reference only what the name says
    assert set(paths.parse_param_set(f"results/{tag}")) == {"energy"} | {
        k for k, v in values.items() if k != "energy" and float(v) != REFERENCE[k]
    }
    assert paths.param_set_dir("res", tag) == Path("res") / tag
    # an energy-only set is the energy folder of before
    if tag == "E820":
        assert paths.energy_tag(820.0) == tag and paths.parse_energy_tag(tag) == 820.0


@pytest.mark.parametrize(
    "bad, match",
    [
        ("820", "not a parameter-set folder"),
        ("E820_x5", "not a parameter-set folder"),
        ("E820_k", "not a parameter-set folder"),
        ("E820_k1e4", "not a parameter-set folder"),
        ("E820_k12000_k13000", "k twice"),
        ("E820_k12000_m70", "out of order"),
        ("E820_k15000", "reference value"),
    ],
)
def test_parse_param_set_rejects(bad, match):
    with pytest.raises(ValueError, match=match):
        paths.parse_param_set(bad, REFERENCE)


@pytest.mark.parametrize(
    "values, match",
    [
        ({"k": 12000.0}, "needs an energy"),
        ({"energy": 820.0, "L": 1.0}, "not a study parameter"),
        ({"energy": 820.0, "k": -1.0}, "k must be finite and positive"),
        ({"energy": 820.0, "k": 1e-7}, "plain decimal"),
    ],
)
def test_format_param_set_rejects(values, match):
    with pytest.raises(ValueError, match=match):
        paths.format_param_set(values, REFERENCE)


def test_study_names(tmp_path):
    assert paths.study_name(["energy"]) == paths.ENERGY_STUDY
    assert paths.study_figures(["energy"]) == paths.ENERGY_STUDY_FIGURES
    assert paths.study_name(["k"]) == "k_study.nc"
    assert paths.study_figures(("energy", "k")) == (
        "energy_k_study.png",
        "energy_k_study_angles.png",
    )
    for axes in (("energy",), ("k",), ("energy", "k"), ("m", "r0"), ("g",)):
        assert paths.parse_study_name(paths.study_name(axes)) == axes
    for bad in ((), ("k", "energy"), ("k", "k"), ("L",), ("energy", "k", "m")):
        with pytest.raises(ValueError, match="study"):
            paths.study_name(bad)
    with pytest.raises(ValueError, match="not a study dataset"):
        paths.parse_study_name("k_energy_study.nc")
    for name in ("k_study.nc", "energy_study.nc", "atlas.nc", "energy_k_study.nc", "x_study.nc"):
        (tmp_path / name).write_bytes(b"")
    found = [p.name for p in paths.study_files(tmp_path)]
    assert found == ["energy_study.nc", "energy_k_study.nc", "k_study.nc"]
    assert paths.study_files(tmp_path / "missing") == []


def _code_lines(path: Path) -> list[str]:
    return [line.split("#", 1)[0] for line in path.read_text(encoding="utf-8").splitlines()]


def test_rules_take_every_result_name_from_paths():
    # a result's file name or folder written in a rule would drift from slipgait.data.paths
    literal = re.compile(r"""["'][^"']*(\.(nc|png|gif|json|log)\b|\bE\{)[^"']*["']""")
    files = [WORKFLOW / "Snakefile", *sorted((WORKFLOW / "rules").glob("*.smk"))]
    offenders = [
        f"{path.name}: {line.strip()}"
        for path in files
        for line in _code_lines(path)
        if literal.search(line) and "book/_build" not in line
    ]
    assert offenders == []
