"""Build the Jupyter Book on this run's results (rule ``book``)."""

import importlib.util
import logging
import os
from pathlib import Path

from _wflog import run

from slipgait.data.paths import BOOK_ENERGY_ENV

LOG = logging.getLogger("slipgait.workflow")
BUILD = Path(__file__).resolve().parents[2] / "book" / "build.py"


def main(smk) -> None:
    spec = importlib.util.spec_from_file_location("slipgait_book_build", BUILD)
    build = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(build)
    os.environ[BOOK_ENERGY_ENV] = str(smk.params.energy)
    html = build.build_book(
        Path(smk.params.results).resolve(),
        Path(smk.params.out).resolve(),
        jobs=smk.threads,  # notebooks executed at once, each in its own kernel
    )
    LOG.info("book built: %s", html / "index.html")


run(main, snakemake)  # noqa: F821
