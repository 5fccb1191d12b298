"""Numba kernels of the hybrid SLIP model.

Floats and arrays in, arrays and integer codes out: nothing here raises,
allocates Python objects or imports SciPy, xarray, snakemake or matplotlib. The
typed, validated public layer is :mod:`slipgait`.

Modules, bottom up:

- :mod:`~slipgait.core.layout`, :mod:`~slipgait.core.outcomes`: slots of the
  float arrays passed between kernels; outcome codes, gait labels, chart ids.
- :mod:`~slipgait.core.flight`, :mod:`~slipgait.core.single_stance`,
  :mod:`~slipgait.core.double_stance`: each chart's equations and guards;
  :mod:`~slipgait.core.charts` dispatches on the chart id.
- The integrator: :mod:`~slipgait.core.dop853_tableau` (coefficients),
  :mod:`~slipgait.core.dop853` (one step, error norm, step-size control),
  :mod:`~slipgait.core.dense` (dense output); the same for RK45, the
  Dormand-Prince 5(4) pair of MATLAB's ode45, in :mod:`~slipgait.core.rk45_tableau`
  and :mod:`~slipgait.core.rk45`; :mod:`~slipgait.core.methods` (dispatch on the
  method code), :mod:`~slipgait.core.roots` (Brent's method),
  :mod:`~slipgait.core.events` (event location, under either event rule) and
  :mod:`~slipgait.core.rk` (the driver loop, :func:`~slipgait.core.rk.integrate_chart`).
  Method and event rule are codes in the ``tol`` array (``T_METHOD``, ``T_EVENTS``
  of :mod:`~slipgait.core.layout`); :meth:`slipgait.Tolerances.paper_numerics`
  selects RK45 with events at step ends only, as the paper's ode45 ran.

Numba's on-disk cache (``cache=True``) does not notice when a kernel in another
module changes: after editing a kernel, delete this package's ``__pycache__/*.nbi``
and ``*.nbc`` files, or callers in unchanged modules keep running the old code.
- The maps: :mod:`~slipgait.core.section` (the section S and shared pieces),
  :mod:`~slipgait.core.samples` (trajectory samples), :mod:`~slipgait.core.one_step`
  (R_alpha, D_alpha, one gait), :mod:`~slipgait.core.sweeps` (batched, parallel
  drivers); :mod:`~slipgait.core.maps` gathers what the public layer calls.
"""

from .outcomes import GAIT_NAMES, OUTCOME_NAMES

__all__ = ["GAIT_NAMES", "OUTCOME_NAMES"]
