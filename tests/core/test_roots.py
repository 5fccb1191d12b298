"""The jitted Brent iteration (``slipgait.core.roots``) against SciPy's brentq."""

import math

import pytest
from scipy.optimize import brentq

from slipgait.core import roots


def _brent(f, lo, hi, xtol):
    """Drive ``brent_next`` as ``events.locate_on_dense`` does; returns (status, root, calls)."""
    f_lo, f_hi = f(lo), f(hi)
    if f_hi == 0.0:
        return roots.ROOT_EXACT, hi, 0
    a, b, c, fa, fb, fc, d, e = roots.brent_start(lo, hi, f_lo, f_hi)
    for calls in range(roots.BRENT_MAX_ITER):
        done, a, b, c, fa, fb, fc, d, e = roots.brent_next(a, b, c, fa, fb, fc, d, e, xtol)
        if done:
            return roots.ROOT_CONVERGED, min(max(b, lo), hi), calls
        fb = f(b)
    return roots.ROOT_MAX_ITER, min(max(b, lo), hi), roots.BRENT_MAX_ITER


CASES = [
    (lambda x: x**3 - 2.0 * x - 5.0, 2.0, 3.0),
    (lambda x: math.cos(x) - x, 0.0, 1.0),
    (lambda x: math.exp(x) - 10.0, 0.0, 5.0),
    (lambda x: math.tanh(20.0 * (x - 0.3)), 0.0, 1.0),  # steep in a flat function
    (lambda x: math.sin(30.0 * x) + 0.2, 0.05, 0.15),
]


@pytest.mark.parametrize(("f", "lo", "hi"), CASES)
def test_brent_matches_scipy(f, lo, hi):
    xtol = 1e-13
    status, root, calls = _brent(f, lo, hi, xtol)
    assert status == roots.ROOT_CONVERGED
    assert calls < roots.BRENT_MAX_ITER
    expected = brentq(f, lo, hi, xtol=xtol)
    assert abs(root - expected) <= 4.0 * xtol + 4e-15 * abs(expected)
    assert lo <= root <= hi


def test_exact_end_and_iteration_cap():
    status, root, _ = _brent(lambda x: x - 1.0, 0.0, 1.0, 1e-12)
    assert (status, root) == (roots.ROOT_EXACT, 1.0)
    # a zero tolerance cannot be met on a function without an exact zero in floats
    # within a handful of iterations: the cap ends the loop with the bracketed estimate
    status, root, calls = _brent(lambda x: x * x - 2.0, 1.0, 2.0, 0.0)
    assert status in (roots.ROOT_CONVERGED, roots.ROOT_MAX_ITER)
    assert calls <= roots.BRENT_MAX_ITER
    assert root == pytest.approx(math.sqrt(2.0), abs=1e-15)
    # a flat (fifth-order) zero exhausts the evaluations, as it does in SciPy's brentq;
    # the estimate stays bracketed
    status, root, calls = _brent(lambda x: (x - 0.3) ** 5, 0.0, 1.0, 1e-13)
    assert status in (roots.ROOT_CONVERGED, roots.ROOT_MAX_ITER)
    assert calls <= roots.BRENT_MAX_ITER
    assert 0.0 <= root <= 1.0 and abs(root - 0.3) < 1e-2
