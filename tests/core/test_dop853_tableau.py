"""The package's own DOP853 tableau against SciPy's, bit for bit, and its order conditions.

SciPy's copy is read from its private module here only: the package itself must not
import SciPy (``slipgait.core`` has no SciPy dependency).
"""

import ast
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate._ivp import dop853_coefficients as scipy_dop

from slipgait.core import dop853, dop853_tableau

CORE = Path(dop853_tableau.__file__).resolve().parent


@pytest.mark.parametrize("name", ["A", "B", "C", "E3", "E5", "D"])
def test_tableau_equals_scipy_bitwise(name):
    ours = getattr(dop853_tableau, name)
    theirs = np.asarray(getattr(scipy_dop, name))
    assert ours.dtype == np.float64 and ours.shape == theirs.shape
    assert np.array_equal(ours.view(np.uint64), theirs.astype(np.float64).view(np.uint64))
    # the copies the kernels freeze are the same numbers
    kernel_copy = getattr(dop853, f"RK_{name}")
    assert np.array_equal(kernel_copy.view(np.uint64), ours.view(np.uint64))


def test_sizes_equal_scipy():
    assert dop853_tableau.N_STAGES == scipy_dop.N_STAGES
    assert dop853_tableau.N_STAGES_EXTENDED == scipy_dop.N_STAGES_EXTENDED
    assert dop853_tableau.INTERPOLATOR_POWER == scipy_dop.INTERPOLATOR_POWER


def test_order_conditions():
    """Row sums of A are the nodes, the weights sum to one, the error weights to zero."""
    t = dop853_tableau
    n = t.N_STAGES
    np.testing.assert_allclose(t.A[:n].sum(axis=1), t.C[:n], atol=1e-13)
    assert t.B.sum() == pytest.approx(1.0, abs=1e-14)
    assert t.E3.sum() == pytest.approx(0.0, abs=1e-14)
    assert t.E5.sum() == pytest.approx(0.0, abs=1e-14)
    # 8th order: sum_j b_j c_j^(q-1) = 1/q for q = 1..8
    for q in range(1, 9):
        assert t.B @ t.C[:n] ** (q - 1) == pytest.approx(1.0 / q, abs=1e-13)


def test_core_does_not_import_scipy():
    """No module of slipgait.core imports SciPy (the tableau is the package's own)."""
    for path in sorted(CORE.glob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                names = [node.module or ""]
            else:
                continue
            assert not any(n.split(".")[0] == "scipy" for n in names), path.name
