"""Memory estimates of the public calls, and their refusal before anything is allocated.

A request whose arrays would not fit in the memory the machine has available is refused with
the estimate and what to do instead (:class:`MemoryRequestError`, a :class:`ValueError`, so the
command line reports it in one line), instead of swapping for minutes and then dying with a
``MemoryError``. Used by :func:`slipgait.sweep`, :func:`slipgait.step_arrays`, the planner and
the ``slipgait`` command.
"""

from __future__ import annotations

import contextlib
import os

from .core import layout

__all__ = [
    "SMALL_REQUEST",
    "MemoryRequestError",
    "available_memory_bytes",
    "check_memory",
    "estimate_step_arrays_bytes",
    "estimate_sweep_bytes",
]

#: Bytes a sweep keeps per point, angle and family: the N_OUT float64 image slots, the
#: int64 outcome code of the kernel and the int8 outcome and gait label of the result.
_SWEEP_BYTES_PER_ENTRY = layout.N_OUT * 8 + 8 + 2
#: Bytes :func:`slipgait.step_arrays` allocates per element: three float64 inputs (raveled copies),
#: the images, the int64 outcome and the int8 outcome and gait label.
_STEP_BYTES_PER_ENTRY = 3 * 8 + _SWEEP_BYTES_PER_ENTRY
#: Requests up to this size [bytes] are not checked (reading ``/proc/meminfo`` costs more).
SMALL_REQUEST = 2**26


class MemoryRequestError(ValueError):
    """A request whose arrays would not fit in the machine's available memory."""


def available_memory_bytes() -> int:
    """Memory this machine can give a new allocation [bytes].

    ``MemAvailable`` of ``/proc/meminfo`` (Linux), else the free physical pages, else all
    physical pages (``os.sysconf``).
    """
    try:
        with open("/proc/meminfo") as handle:
            for line in handle:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    for pages in ("SC_AVPHYS_PAGES", "SC_PHYS_PAGES"):
        with contextlib.suppress(ValueError, OSError, AttributeError):
            return int(os.sysconf(pages)) * int(os.sysconf("SC_PAGE_SIZE"))
    return 2**63  # unknown: no refusal


def _gib(nbytes: float) -> str:
    return f"{nbytes / 2**30:.3g} GiB"


def check_memory(nbytes: int, what: str, advice: str) -> int:
    """Refuse, before allocating, a request larger than the available memory.

    Parameters
    ----------
    nbytes : int
        Estimated bytes of the arrays the request allocates.
    what : str
        The request, for the message (``"sweep of 100 points x 7 angles"``).
    advice : str
        What to do instead (``"use fewer points or angles"``).

    Returns
    -------
    int
        ``nbytes``.

    Raises
    ------
    MemoryRequestError
        ``"<what> needs ~N GiB; this machine has M GiB available: <advice>"``.
    """
    if nbytes <= SMALL_REQUEST:
        return int(nbytes)  # the root finders call step_arrays thousands of times
    free = available_memory_bytes()
    if nbytes > free:
        raise MemoryRequestError(
            f"{what} needs ~{_gib(nbytes)}; this machine has {_gib(free)} available: {advice}"
        )
    return int(nbytes)


def estimate_sweep_bytes(n_point: int, n_alpha: int, n_families: int = 2) -> int:
    """Bytes of the arrays :func:`slipgait.sweep` allocates [bytes].

    Parameters
    ----------
    n_point, n_alpha : int
        Points and angles of the sweep.
    n_families : int, optional
        Map families computed (R and D: 2).

    Examples
    --------
    >>> estimate_sweep_bytes(65896, 141) / 2**30  # doctest: +ELLIPSIS
    1.14...
    """
    return int(n_families) * int(n_alpha) * int(n_point) * _SWEEP_BYTES_PER_ENTRY


def estimate_step_arrays_bytes(n: int) -> int:
    """Bytes of the arrays :func:`slipgait.step_arrays` allocates for ``n`` broadcast elements."""
    return int(n) * _STEP_BYTES_PER_ENTRY
