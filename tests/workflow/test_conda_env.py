"""Issue 11 item 6: one conda environment that can run every rule, the book included.

No conda channel can be reached where the tests run, so ``--sdm conda`` itself is not run
here. What can be checked is checked: the file parses, it asks for every run-time
dependency of pyproject.toml with the same bounds (so the two cannot drift apart), the book's
tools are in it (Jupyter Book 1.x, npm for MathJax), every rule that runs code names it, and
the post-deploy script installs this checkout.
"""

import re
import subprocess
import tomllib
from pathlib import Path

import yaml

REPO = Path(__file__).resolve().parents[2]
ENV = REPO / "workflow" / "envs" / "slipgait.yaml"
POST_DEPLOY = ENV.with_name("slipgait.post-deploy.sh")
RULES = [REPO / "workflow" / "Snakefile", *sorted((REPO / "workflow" / "rules").glob("*.smk"))]

#: PyPI names whose conda-forge/bioconda package has another name.
CONDA_NAME = {"snakemake": "snakemake-minimal"}


def _split(spec: str) -> tuple[str, str]:
    """``"numpy>=1.26"`` -> (``"numpy"``, ``">=1.26"``), names normalised."""
    name, bounds = re.fullmatch(r"\s*([A-Za-z0-9_.\-]+)\s*(.*)", spec).groups()
    return name.lower().replace("_", "-"), bounds.replace(" ", "")


def _env() -> dict[str, str]:
    doc = yaml.safe_load(ENV.read_text())
    assert set(doc) == {"channels", "dependencies"}
    assert doc["channels"][0] == "conda-forge"
    specs = [d for d in doc["dependencies"] if isinstance(d, str)]
    return dict(_split(s) for s in specs)


def test_env_lists_every_runtime_dependency_with_its_bounds():
    project = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]
    env = _env()
    wanted = dict(_split(s) for s in project["dependencies"])
    assert "tqdm" in wanted and "jupyter-book" in wanted
    for name, bounds in wanted.items():
        conda = CONDA_NAME.get(name, name)
        assert conda in env, f"{conda} (pyproject: {name}{bounds}) is not in {ENV.name}"
        assert env[conda] == bounds, f"{conda}: {env[conda]!r} in the env, {bounds!r} in pyproject"
    # the Python of the env satisfies requires-python
    low = re.fullmatch(r">=(\d+)\.(\d+)", project["requires-python"]).groups()
    have = re.fullmatch(r"=(\d+)\.(\d+)", env["python"]).groups()
    assert tuple(map(int, have)) >= tuple(map(int, low))


def test_env_can_build_the_book():
    env = _env()
    assert "<2" in env["jupyter-book"].split(",")  # the book is a Jupyter Book 1.x project
    assert "nodejs" in env  # npm ci installs the offline MathJax (book/build.py)
    assert "npm" in (REPO / "book" / "build.py").read_text()
    assert {"git", "pip", "setuptools"} <= set(env)  # provenance; the post-deploy install


def test_every_rule_that_runs_code_uses_the_env():
    seen = 0
    for path in RULES:
        text = path.read_text()
        starts = [m.start() for m in re.finditer(r"^[ \t]*rule \w+:", text, re.MULTILINE)]
        for start, stop in zip(starts, [*starts[1:], len(text)][: len(starts)], strict=True):
            block = text[start:stop]
            name = re.search(r"rule (\w+):", block).group(1)
            if not re.search(r"^[ \t]*(script|shell|run|notebook|wrapper):", block, re.MULTILINE):
                continue  # a target-only rule (all) runs nothing
            seen += 1
            match = re.search(r"^[ \t]*conda:\s*\n\s*\"([^\"]+)\"", block, re.MULTILINE)
            assert match, f"rule {name} ({path.name}) has no conda: directive"
            assert (path.parent / match.group(1)).resolve() == ENV, (name, match.group(1))
            assert not re.search(r"^[ \t]*run:", block, re.MULTILINE), (
                f"rule {name}: a run: block ignores conda:"
            )
    assert seen >= 14, seen


def test_post_deploy_installs_this_checkout():
    text = POST_DEPLOY.read_text()
    assert text.startswith("#!/usr/bin/env bash") and "set -euo pipefail" in text
    assert re.search(r"pip install .*-e \"\$\{SLIPGAIT_SOURCE", text)
    subprocess.run(["bash", "-n", str(POST_DEPLOY)], check=True)
    common = (REPO / "workflow" / "rules" / "common.smk").read_text()
    assert 'os.environ.setdefault("SLIPGAIT_SOURCE"' in common
