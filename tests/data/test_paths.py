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
    assert paths.energy_pattern("results/", paths.MAPS) == "results/E{energy}/maps.nc"
    assert paths.energy_pattern("res", paths.MESH, "820") == (
        result_path("res", 820.0, paths.MESH).as_posix()
    )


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
