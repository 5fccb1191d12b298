"""Logging for the workflow scripts: everything goes to the rule's ``log:`` file.

Each script hands its ``main(snakemake)`` to :func:`run`, which sends ``logging``
records and Python warnings to the job's log file, logs the inputs, outputs and
run time, and reports a failure:

* an expected failure (a damaged or incomplete input, a full disk, an unusable
  result: :class:`slipgait.data.integrity.ResultError` or any ``OSError``) as one
  line, in the log and on stderr, and the job exits with status 1;
* anything else (a bug) with its traceback in the log, re-raised.

If the log file cannot be written (a full disk), the records go to stderr from then
on, announced by one line, instead of Python's "--- Logging error ---" blocks.
"""

from __future__ import annotations

import logging
import sys
import time
from collections.abc import Callable
from typing import Any

from slipgait.data.integrity import ResultError

EXPECTED_ERRORS = (ResultError, OSError)


def _describe(err: BaseException | None) -> str:
    if err is None:
        return "unknown error"
    if isinstance(err, OSError) and err.strerror and not isinstance(err, ResultError):
        where = f": {err.filename}" if err.filename else ""
        return f"{err.strerror}{where}"
    return str(err).splitlines()[0] if str(err) else type(err).__name__


class _LogFileHandler(logging.FileHandler):
    """A FileHandler that falls back to stderr, once and in one line, when writes fail."""

    def __init__(self, filename: str) -> None:
        super().__init__(filename, mode="w", encoding="utf-8", delay=False)
        self._fallback: logging.Handler | None = None

    def emit(self, record: logging.LogRecord) -> None:
        if self._fallback is not None:
            self._fallback.emit(record)
        else:
            super().emit(record)

    @property
    def to_stderr(self) -> bool:
        """Whether the records go to stderr (the log file could not be written)."""
        return self._fallback is not None

    def handleError(self, record: logging.LogRecord) -> None:  # noqa: N802 - logging API
        if self._fallback is not None:
            return
        err = sys.exc_info()[1]
        sys.stderr.write(
            f"slipgait: cannot write the log file {self.baseFilename} ({_describe(err)}); "
            "the job's messages go to stderr from here on\n"
        )
        self._fallback = logging.StreamHandler(sys.stderr)
        self._fallback.setFormatter(self.formatter)
        self._fallback.emit(record)


def _on_stderr(handler: logging.Handler) -> bool:
    if isinstance(handler, _LogFileHandler):
        return handler.to_stderr
    return isinstance(handler, logging.StreamHandler) and not isinstance(
        handler, logging.FileHandler
    )


def _handler(smk: Any) -> logging.Handler:
    if len(smk.log) == 0:
        return logging.StreamHandler(sys.stderr)
    try:
        return _LogFileHandler(str(smk.log[0]))
    except OSError as err:
        sys.stderr.write(
            f"slipgait: cannot open the log file {smk.log[0]} ({_describe(err)}); "
            "logging to stderr\n"
        )
        return logging.StreamHandler(sys.stderr)


def run(main: Callable[[Any], None], smk: Any) -> None:
    """Run ``main(smk)`` with logging redirected to ``smk.log[0]``.

    Parameters
    ----------
    main : callable
        The script's body, taking the ``snakemake`` object.
    smk : snakemake.script.Snakemake
        The ``snakemake`` object of the job.

    Raises
    ------
    SystemExit
        Status 1 after an expected failure (reported in one line).
    """
    handler = _handler(smk)
    logging.basicConfig(
        level=logging.INFO,
        format="%(asctime)s %(levelname)s %(name)s: %(message)s",
        handlers=[handler],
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
    except EXPECTED_ERRORS as err:
        message = _describe(err)
        log.error("job failed after %.1f s: %s", time.perf_counter() - start, message)
        if not _on_stderr(handler):  # else the record above was the line on stderr
            sys.stderr.write(f"slipgait: rule {smk.rule} failed: {message}\n")
        raise SystemExit(1) from None
    except BaseException:
        log.exception("job failed after %.1f s", time.perf_counter() - start)
        raise
    log.info("done in %.1f s", time.perf_counter() - start)
