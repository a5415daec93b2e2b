"""The far field's Schur inverse (`wallsd.hydro.resistance.SchurInverse`) against one
factorisation of the whole matrix, tried and not adopted (issue 30, second pass), on the
far-field matrices of the step-cost cells.

Both compute the same blocks (U_c, Y = U_c^-T M_sf, S^-1 of the force-torque Schur complement
S = M_ff - Y^T Y) with the same flops:

* "separate calls" (wallsd): potrf of the stresslet block, a triangular solve for Y, the product
  Y^T Y, potrf + potri of S;
* "one factorisation" (tried, written out here): M gathered once in (stresslet, force-torque)
  order, one LAPACK potrf (its blocks are U_c, Y and the factor of S), S^-1 from the last block
  by potri.

The matrices are the tabulated wall-corrected mobilities of `step_cost.py`'s cells (phi_A = 0.4
monolayers, the default run's numerics) at their start configurations. Each time is the best
of ``--repeat`` blocks, the two alternating so that both see the same machine; beside them one
Cholesky of the 6N block in the same run, on the BLAS threads of the model's solves.

Usage: python benchmarks/schur_inverse.py [--n 49 200 400 1000] [--repeat 5] [--docs]
"""

from __future__ import annotations

import argparse
import datetime
import os
import time

import wallsd  # noqa: F401  (first, before numpy: OpenBLAS's spin time)
import numpy as np
import scipy.linalg as sla

from _docs import commit, publish
from step_cost import scene
from wallsd.hydro.linalg import mirror_upper
from wallsd.hydro.resistance import SchurInverse


def one_factorisation(M, f, s):
    """The blocks from one potrf of M in (s, f) order and potri of its last block (the variant
    tried; below the BLAS guard's size only)."""
    ms = len(s)
    order = np.concatenate([s, f])
    P = M[np.ix_(order, order)]
    c, info = sla.lapack.dpotrf(P.T, lower=False, clean=False, overwrite_a=True)
    if info:
        raise SystemExit(f"one_factorisation: not positive definite (row {info})")
    Uc = np.array(c[:ms, :ms], order="F")
    Y = np.ascontiguousarray(c[:ms, ms:])
    inv, info = sla.lapack.dpotri(np.array(c[ms:, ms:], order="F"), lower=False)
    return Uc, Y, mirror_upper(inv)


def row(n: int, repeat: int) -> dict:
    model = wallsd.Model(scene(n))
    x = model.cell.wrap(np.asarray(model.scene.spheres.positions, float))
    M = model.far_field_matrix(x, check=False)
    f, s = model._ft_entries, model._s_entries
    k = 10 if n <= 49 else 3 if n <= 400 else 1
    best = {"one": np.inf, "sep": np.inf, "cho": np.inf}
    with model.blas():
        sep, one = SchurInverse(M, f, s, "M"), one_factorisation(M, f, s)  # warm-up; and the agreement
        diff = float(np.abs(one[2] - sep.ff).max() / np.abs(sep.ff).max())
        for _ in range(repeat):
            for key, fn in (("sep", lambda: SchurInverse(M, f, s, "M")), ("one", lambda: one_factorisation(M, f, s)),
                            ("cho", lambda: sla.cho_factor(M, check_finite=False))):
                t0 = time.perf_counter()
                for _ in range(k):
                    fn()
                best[key] = min(best[key], (time.perf_counter() - t0) / k)
    return {"n": n, "size": M.shape[0], **best, "diff": diff}


def table(rows) -> str:
    head = ("| N | unknowns (6N) | separate calls (wallsd) ms | / cho | one factorisation (tried) ms | / cho | "
            "one / separate | cho(6N) ms | S^-1 agreement |")
    lines = [head, "|" + "---|" * (head.count("|") - 1)]
    for r in rows:
        c = r["cho"]
        lines.append(f"| {r['n']} | {r['size']} | {1e3 * r['sep']:.3g} | {r['sep'] / c:.2f} | {1e3 * r['one']:.3g} | "
                     f"{r['one'] / c:.2f} | {r['one'] / r['sep']:.2f} | {1e3 * c:.3g} | {r['diff']:.1e} |")
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, nargs="+", default=[49, 200, 400, 1000])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--docs", action="store_true", help="write the table into docs/accuracy-and-speed.md")
    a = ap.parse_args(argv)
    rows = [row(n, a.repeat) for n in a.n]
    stamp = f"(benchmarks/schur_inverse.py, {datetime.date.today()}, commit {commit()}, {os.cpu_count()} cores)"
    publish(stamp, table(rows), "schur_inverse", docs=a.docs, page="docs/accuracy-and-speed.md")


if __name__ == "__main__":
    main()
