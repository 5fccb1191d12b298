"""Logging for the workflow scripts: everything goes to the rule's ``log:`` file.

Each script hands its ``main(snakemake)`` to :func:`run`, which sends ``logging``
records and Python warnings to the job's log file, logs the inputs, outputs and
run time, and logs any exception with its traceback before re-raising it (so the
job fails and Snakemake names the log file).
"""

from __future__ import annotations

import logging
import sys
import time
from collections.abc import Callable
from typing import Any


def run(main: Callable[[Any], None], smk: Any) -> None:
    """Run ``main(smk)`` with logging redirected to ``smk.log[0]``.

    Parameters
    ----------
    main : callable
        The script's body, taking the ``snakemake`` object.
    smk : snakemake.script.Snakemake
        The ``snakemake`` object of the job.
    """
    handlers: list[logging.Handler] = []
    if len(smk.log) > 0:
        handlers.append(logging.FileHandler(smk.log[0], mode="w", encoding="utf-8"))
    else:
        handlers.append(logging.StreamHandler(sys.stderr))
    logging.basicConfig(
        level=logging.INFO,
        format="%(asctime)s %(levelname)s %(name)s: %(message)s",
        handlers=handlers,
        force=True,
    )
    logging.captureWarnings(True)
    log = logging.getLogger(f"slipgait.workflow.{smk.rule}")
    log.info("python %s", sys.executable)
    log.info("wildcards %s", dict(smk.wildcards.items()))
    log.info("input %s", list(smk.input))
    log.info("output %s", list(smk.output))
    log.info("threads %d", smk.threads)
    start = time.perf_counter()
    try:
        main(smk)
    except BaseException:
        log.exception("job failed after %.1f s", time.perf_counter() - start)
        raise
    log.info("done in %.1f s", time.perf_counter() - start)
