"""Checked dense linear algebra of the solve: SPD factorisations that raise a clear error
instead of returning garbage, and the partitioned solve of a mixed problem.

A symmetric positive definite ``A`` (a grand mobility or resistance) is split into known and
unknown entries; the principal block of the unknowns is factored by Cholesky; the residual and
LAPACK's reciprocal condition estimate are reported, and a solve whose residual exceeds
`RESIDUAL_TOL` is rejected (`SolverError`).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla

from ..errors import SolverError

__all__ = ["RESIDUAL_TOL", "spd_inverse", "partitioned_solve"]

#: Relative residual above which a solve is rejected.
RESIDUAL_TOL = 1e-8


def _factor_spd(A: np.ndarray, what: str):
    try:
        c = sla.cho_factor(A, lower=False, check_finite=True)
    except np.linalg.LinAlgError:
        raise SolverError(
            f"{what} is not positive definite (Cholesky failed, size {A.shape[0]}); the "
            "configuration is probably unphysical (overlapping or touching spheres)"
        ) from None
    except ValueError as exc:
        raise SolverError(f"{what} contains NaN or inf ({exc}); check the configuration") from None
    return c


def spd_inverse(A: np.ndarray, what: str) -> np.ndarray:
    """Inverse of a symmetric positive definite matrix by LAPACK potrf + potri (n^3 flops),
    returned symmetric. Raises SolverError if A is not positive definite."""
    c, info = sla.lapack.dpotrf(A, lower=False, clean=False)
    if info != 0:
        raise SolverError(
            f"{what} is not positive definite (Cholesky failed at row {info}, size {A.shape[0]}); the "
            "configuration is probably unphysical (overlapping or touching spheres)"
        )
    inv, info = sla.lapack.dpotri(c, lower=False)
    if info != 0:
        raise SolverError(f"{what}: inversion failed (LAPACK dpotri info {info})")
    upper = np.triu(inv)
    return upper + np.triu(inv, 1).T


def _rcond(c, A) -> float:
    anorm = float(np.abs(A).sum(axis=0).max())
    rcond, info = sla.lapack.dpocon(c[0], anorm, uplo="L" if c[1] else "U")
    return float(rcond)


def partitioned_solve(A: np.ndarray, known_x: np.ndarray, x: np.ndarray, y: np.ndarray, what: str):
    """Solve ``y = A x`` for symmetric positive definite A, x known where ``known_x`` and y known
    elsewhere. Returns the completed (x, y) and diagnostics. ``x`` and ``y`` are not modified."""
    Pk = np.nonzero(known_x)[0]
    Qk = np.nonzero(~known_x)[0]
    x = np.array(x, dtype=float)
    y = np.array(y, dtype=float)
    diag = {"factored_size": len(Qk), "residual": 0.0, "rcond": 1.0}
    if len(Qk):
        AQQ = A[np.ix_(Qk, Qk)]
        rhs = y[Qk] - A[np.ix_(Qk, Pk)] @ x[Pk]
        c = _factor_spd(AQQ, what)
        xQ = sla.cho_solve(c, rhs)
        res = np.linalg.norm(AQQ @ xQ - rhs)
        scale = np.linalg.norm(rhs)
        diag["residual"] = float(res / scale) if scale > 0 else float(res)
        diag["rcond"] = _rcond(c, AQQ)
        if not np.all(np.isfinite(xQ)) or diag["residual"] > RESIDUAL_TOL:
            raise SolverError(
                f"{what}: solve residual {diag['residual']:.3g} exceeds {RESIDUAL_TOL:g} "
                f"(reciprocal condition {diag['rcond']:.3g}); the configuration is too stiff "
                "to solve reliably"
            )
        x[Qk] = xQ
    y[Pk] = A[np.ix_(Pk, Pk)] @ x[Pk] + (A[np.ix_(Pk, Qk)] @ x[Qk] if len(Qk) else 0.0)
    return x, y, diag
