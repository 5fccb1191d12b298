"""Brent's method as a jitted state machine with integer status codes.

Numba caches kernels that take no functions as arguments, so the root finder
is split the other way round: :func:`brent_next` is one iteration of Brent's
method (R. P. Brent, *Algorithms for Minimization without Derivatives*,
Prentice-Hall 1973, ch. 4; the ``zeroin`` of Forsythe, Malcolm & Moler), taking
the bracket state and returning the next point to evaluate, and the caller
owns the loop and the function evaluation (see
:func:`slipgait.core.events.locate_on_dense`). Status codes follow QuantEcon's
``brentq``: :data:`ROOT_CONVERGED`, :data:`ROOT_EXACT` (a bracket end is a zero)
and :data:`ROOT_MAX_ITER` (the best estimate after :data:`BRENT_MAX_ITER`
evaluations).
"""

from numba import njit

ROOT_CONVERGED = 0
ROOT_EXACT = 1
ROOT_MAX_ITER = 2

#: Function evaluations allowed to one root search.
BRENT_MAX_ITER = 100
#: Rounding unit in Brent's tolerance ``2 * ROUNDOFF * |b| + xtol / 2``.
ROUNDOFF = 2.2e-16


@njit(cache=True)
def brent_start(lo, hi, f_lo, f_hi):
    """Initial state ``(a, b, c, fa, fb, fc, d, e)`` for the bracket [lo, hi]."""
    return lo, hi, lo, f_lo, f_hi, f_lo, hi - lo, hi - lo


@njit(cache=True)
def brent_next(a, b, c, fa, fb, fc, d, e, xtol):
    """One iteration of Brent's method on the bracket state.

    ``b`` is the best estimate, ``c`` the other end of the bracket (``fb`` and
    ``fc`` of opposite signs), ``a`` the previous ``b``, ``d`` and ``e`` the
    last two steps. Returns ``(done, a, b, c, fa, fb, fc, d, e)``: with
    ``done`` the root is ``b`` to within ``xtol``; otherwise the caller sets
    ``fb = f(b)`` at the new ``b`` and iterates.
    """
    if (fb > 0.0) == (fc > 0.0):
        c = a
        fc = fa
        d = b - a
        e = d
    if abs(fc) < abs(fb):
        a = b
        b = c
        c = a
        fa = fb
        fb = fc
        fc = fa
    tol = 2.0 * ROUNDOFF * abs(b) + 0.5 * xtol
    m = 0.5 * (c - b)
    if abs(m) <= tol or fb == 0.0:
        return True, a, b, c, fa, fb, fc, d, e
    if abs(e) >= tol and abs(fa) > abs(fb):
        # inverse quadratic (or secant) interpolation, if it stays inside the bracket
        s = fb / fa
        if a == c:
            pp = 2.0 * m * s
            q = 1.0 - s
        else:
            q = fa / fc
            rr = fb / fc
            pp = s * (2.0 * m * q * (q - rr) - (b - a) * (rr - 1.0))
            q = (q - 1.0) * (rr - 1.0) * (s - 1.0)
        if pp > 0.0:
            q = -q
        else:
            pp = -pp
        if 2.0 * pp < min(3.0 * m * q - abs(tol * q), abs(e * q)):
            e = d
            d = pp / q
        else:
            d = m
            e = d
    else:
        d = m
        e = d
    a = b
    fa = fb
    if abs(d) > tol:
        b += d
    elif m > 0.0:
        b += tol
    else:
        b -= tol
    return False, a, b, c, fa, fb, fc, d, e
