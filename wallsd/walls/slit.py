"""Spheres between two parallel walls: the wall-corrected grand mobility (first part of the
wall layer; see ARCHITECTURE.md, "Walls").

Formulation (mean-traction splitting, method.md section 3): each wall's traction is the
particle-free Couette value (exact, analytic: it *is* the Couette flow) plus a deviation carried
by the near-region patches; the far region carries none. The deviation system is the free-space
(x-periodic) grand mobility of spheres and patches with

* patch rows: patch-averaged deviation velocity + C = 0 (the Couette flow already satisfies
  no-slip on both walls),
* force neutrality per period: sum of sphere forces + sum of patch deviation forces = 0,
  enforced with a Lagrange multiplier C (a uniform velocity), which removes the divergent
  constant of the periodic Stokeslet sum exactly.

Eliminating the patches and C gives the wall-corrected mobility of the spheres,

    M_eff = M_ss - [M_sp  B_s] K^-1 [M_ps ; B_s^T],   K = [[M_pp, B_p], [B_p^T, 0]],

symmetric, and positive definite for a valid configuration. Driving (set velocity / set force),
wall forces and lubrication with walls build on this in the next steps (issue 4, 5).
"""

from __future__ import annotations

import os
from pathlib import Path
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import scipy.linalg as sla

from .._kernels.slit import (assemble_patch_columns, assemble_patch_patch, assemble_sphere_patch)
from . import cache
from ..dofs import DofMap
from ..errors import MeshError, SolverError
from ..geometry import SlitCell
from ..hydro.linalg import cholesky_upper, matmul, tiled_for
from .circulant import Columns, columns_of, even_system, full_system
from .far import FarBorder, FarRegion, border
from .images import ImageRules, image_rules, periodic_sphere_blocks
from .mesh import PatchMesh, graded_edges, strip_mesh

#: Factored patch systems up to this size are cached on disk (`wallsd.diskcache`; the folder bound
#: WALLSD_CACHE_MAX_MB applies as well).
CACHE_MAX_BYTES = 512 * 2**20

#: Patch systems of uniform columns with fewer unknowns than this are factored densely all the
#: same (one cached Cholesky, whose triangular solves beat the per-mode FFT solves there).
#: Measured 2026-12-18 (benchmarks/walls_exact.py), classic cell: 1,040 even modes, elimination
#: 12 ms dense against 15-40 ms per mode; 2,496 even modes (edge 0.5), 24.6 ms dense against
#: 19.8 ms per mode, and 21 s against 1.2 s to assemble and factor.
CIRCULANT_MIN_UNKNOWNS = 2000


_HERE = Path(__file__).resolve().parents[1]  # the wallsd package folder
_KERNEL_HASH = cache.source_hash(*(_HERE / name for name in ("_kernels/patches.py", "_kernels/slit.py",
                                                             "walls/images.py", "walls/slit.py", "walls/far.py")))


#: Sphere-patch quadrature: distance thresholds (in patch diagonals) below which 6, 4, 3 and 2
#: point tensor Gauss rules are used (1 point beyond the last). Measured against a reference with
#: 6 points everywhere (benchmarks/quadrature.py): see the README.
SPHERE_PATCH_RULE = (3.0, 8.0, 8.0, 1e300)


def _sphere_patch_rules(thresholds=None):
    gx = np.zeros((5, 7))
    gw = np.zeros((5, 7))
    for r, n in enumerate((1, 2, 3, 4, 6)):
        x, w = np.polynomial.legendre.leggauss(n)
        gx[r, :n], gw[r, :n] = x, w
    # row 0 (the 1-point rule: node 0, weight 2, applied in the kernel) carries the thresholds
    gw[0, 1:5] = SPHERE_PATCH_RULE if thresholds is None else thresholds
    return gx, gw


class PatchSystem:
    """The factored patch system ``K = [[W, B], [B^T, 0]]`` (W the patch block, B the
    neutrality rows) and the two operations the walls need from it.

    W is the Galerkin average of a positive definite kernel and is factored by Cholesky,
    ``W = U^T U``; the constraint is eliminated through ``Z = U^-T B`` and ``S = Z^T Z``:

        [G_p B_s] K^-1 [G_p B_s]^T = Y^T Y - (V - B_s) S^-1 (V - B_s)^T,  Y = U^-T G_p^T, V = Y^T Z

    (one triangular solve and one symmetric rank-k product: half the work of an LU solve and a
    general product). Should W not be numerically positive definite (a degenerate mesh from a
    file), K is LU-factored instead and the same operations use it."""

    def __init__(self, W: np.ndarray | None, B: np.ndarray, factors=None):
        self.B = B
        if factors is None:
            try:
                factors = ("chol", cholesky_upper(W))  # tiled when large (no crash, wallsd.hydro.linalg)
            except np.linalg.LinAlgError:
                if tiled_for(W.shape[0]):
                    raise SolverError(
                        f"the patch block ({W.shape[0]} unknowns) is not positive definite and too large for the "
                        "LU fallback on this machine's LAPACK; check the wall meshes (degenerate or overlapping "
                        "patches) or use generated meshes") from None
                K = np.block([[W, B], [B.T, np.zeros((B.shape[1],) * 2)]])
                factors = ("lu",) + sla.lu_factor(K, overwrite_a=True, check_finite=False)
        self.factors = factors
        if factors[0] == "chol":
            self.Z = sla.solve_triangular(factors[1], B, trans="T", check_finite=False)
            self.S = sla.cho_factor(self.Z.T @ self.Z)

    @property
    def method(self) -> str:
        return self.factors[0]

    def eliminate(self, Gp: np.ndarray, Bs: np.ndarray) -> np.ndarray:
        """``[Gp Bs] K^-1 [Gp Bs]^T`` (ns, ns) for couplings Gp (ns, np) and constraint rows Bs."""
        if self.method == "chol":
            Y = sla.solve_triangular(self.factors[1], Gp.T, trans="T", check_finite=False)
            D = Y.T @ self.Z - Bs
            return matmul(Y.T, Y) - D @ sla.cho_solve(self.S, D.T)
        G = np.hstack([Gp, Bs])
        return G @ sla.lu_solve(self.factors[1:], G.T, check_finite=False)

    def solve(self, b: np.ndarray, c: np.ndarray) -> np.ndarray:
        """The patch part x of the solution of ``W x + B lam = b, B^T x = c`` (`solve_full`)."""
        return self.solve_full(b, c)[0]

    def solve_full(self, b: np.ndarray, c: np.ndarray, sparse: bool = False):
        """(x, lam) of ``W x + B lam = b, B^T x = c`` (b (n,) or (n, k), c (constraints,) or (.., k));
        ``sparse`` is for `CirculantPatchSystem.solve_full` (the same call for both)."""
        if self.method == "chol":
            U = self.factors[1]
            wb = sla.solve_triangular(U, sla.solve_triangular(U, b, trans="T", check_finite=False), check_finite=False)
            lam = sla.cho_solve(self.S, self.B.T @ wb - c)
            return wb - sla.solve_triangular(U, self.Z @ lam, check_finite=False), lam
        sol = sla.lu_solve(self.factors[1:], np.concatenate([b, c]), check_finite=False)
        return sol[:len(b)], sol[len(b):]


@dataclass(frozen=True, eq=False)
class SlitWalls:
    """Two patch walls of a slit cell.

    Attributes
    ----------
    cell : SlitCell (height H, period L)
    bottom, top : PatchMesh on y = 0 and y = H
    images : int, images summed explicitly on each side of the minimum image before the Gauss
        tail (`wallsd.walls.images`); the sums are exact whatever it is (to ~1e-11 per entry), it
        is kept to show that
    structured : bool, factor the patch block per Fourier mode in x when the meshes are uniform
        columns (`wallsd.walls.circulant`); False keeps the dense Cholesky (the reference)
    far_region : bool, the far unknowns of `wallsd.walls.far` (Hele-Shaw modes beyond |z| = Zc and
        the z-force's pressure jump); False: the far walls carry the mean Couette traction only
        (as before issue 27, for comparisons)
    """

    cell: SlitCell
    bottom: PatchMesh
    top: PatchMesh
    images: int = 0
    structured: bool = True
    far_region: bool = True

    def __post_init__(self):
        H, L = self.cell.height, self.cell.period
        if L is None:
            raise MeshError("patch walls need a periodic cell (period L in x)")
        for name, m, y in (("bottom", self.bottom, 0.0), ("top", self.top, H)):
            if abs(m.y_wall - y) > 1e-12 * H or abs(m.period - L) > 1e-12 * L:
                raise MeshError(f"{name} mesh is for y = {m.y_wall:g}, L = {m.period:g}; the cell needs "
                                f"y = {y:g}, L = {L:g}")

    @property
    def n_patches(self) -> int:
        return self.bottom.n_patches + self.top.n_patches

    @cached_property
    def image_rules(self) -> ImageRules:
        """The exact image sums' rules for this cell: no pair in it is farther apart than half a
        period in x, the gap in y and the near region's width in z, plus the largest patch."""
        rects, _ = self.patch_arrays()
        zc = max(self.bottom.half_width, self.top.half_width)
        reach = np.sqrt((self.cell.period / 2) ** 2 + self.cell.height**2 + (2 * zc) ** 2)
        reach += float(np.max(np.hypot(rects[:, 1] - rects[:, 0], rects[:, 3] - rects[:, 2])))
        return image_rules(self.cell.period, reach, self.images)

    @cached_property
    def columns(self) -> Columns | None:
        """The meshes' column structure (uniform columns in x, the same patches in each), or None
        (then, or with ``structured = False``, the patch block is factored densely)."""
        if not self.structured:
            return None
        rects, ys = self.patch_arrays()
        return columns_of(rects, ys, self.cell.period)

    def circulant_for(self, unknowns: int) -> bool:
        """Whether a patch system of that many unknowns is factored per Fourier mode."""
        return self.columns is not None and unknowns >= CIRCULANT_MIN_UNKNOWNS

    @cached_property
    def column_block(self) -> np.ndarray:
        """(3P, 3m): every patch's rows of the patch block against the m patches of column 0 (in
        column order): all of the block-circulant W there is."""
        rects, ys = self.patch_arrays()
        src = np.ascontiguousarray(self.columns.order[:self.columns.m])
        out = np.zeros((3 * len(rects), 3 * len(src)))
        ir = self.image_rules
        gx, gw = _sphere_patch_rules()
        assemble_patch_columns(rects, ys, src, ir.period, ir.images, ir.nodes, ir.weights, ir.gauge, gx, gw, out)
        return out

    @cached_property
    def patch_matrix(self) -> np.ndarray:
        """The patch-patch block W_pp (3P, 3P): Galerkin-averaged periodic Stokeslet between
        patches, summed exactly over the images (it depends only on the meshes and the period)."""
        rects, ys = self.patch_arrays()
        P = len(rects)
        W = np.zeros((3 * P, 3 * P))
        ir = self.image_rules
        gx, gw = _sphere_patch_rules()
        assemble_patch_patch(rects, ys, ir.period, ir.images, ir.nodes, ir.weights, ir.gauge, gx, gw, W, 0)
        return W

    def _cache_key(self, kind: str) -> str:
        """Hash of everything the factored patch system depends on: patches, period, images,
        quadrature and the kernel sources."""
        import hashlib

        rects, ys = self.patch_arrays()
        h = hashlib.sha1()
        for a in (rects, ys, np.array([self.cell.period, self.cell.height, self.images], float),
                  np.asarray(SPHERE_PATCH_RULE, float)):
            h.update(np.ascontiguousarray(a, float).tobytes())
        h.update(kind.encode())
        h.update(_KERNEL_HASH.encode())
        return h.hexdigest()[:20]

    def _factored(self, kind: str, build, B: np.ndarray) -> PatchSystem:
        """The `PatchSystem` of the patch block ``build()`` with constraint rows B, its factors
        from the on-disk cache when possible (`wallsd.diskcache`)."""
        d = cache.cache_dir()
        path = None if d is None else d / f"patch_{kind}_{self._cache_key(kind)}.npz"
        if path is not None and path.is_file():
            try:
                with np.load(path) as z:
                    f = (str(z["method"]),) + tuple(z[k] for k in ("a", "piv") if k in z)
                cache.touch(path)
                return PatchSystem(None, B, f)
            except Exception:
                pass  # unreadable cache entry: rebuild and overwrite
        ps = PatchSystem(build(), B)
        f = ps.factors
        if path is not None and f[1].nbytes <= min(CACHE_MAX_BYTES, cache.max_bytes()):
            try:
                d.mkdir(parents=True, exist_ok=True)
                tmp = path.with_name(path.name + f".{os.getpid()}.tmp.npz")
                np.savez(tmp, method=f[0], a=f[1], **({"piv": f[2]} if len(f) > 2 else {}))
                os.replace(tmp, path)
                cache.prune(d, keep=path)
            except OSError:
                pass  # a read-only or full cache directory only costs speed
        return ps

    @cached_property
    def patch_system(self):
        """The `PatchSystem` of the patch-patch block W_pp and the neutrality rows B_p, factored
        once (it does not depend on the spheres); the factors are cached on disk keyed by a hash
        of the walls (`wallsd.diskcache`)."""
        P = self.n_patches
        Bp = np.zeros((3 * P, 3))
        for c in range(3):
            Bp[c::3, c] = 1.0
        if self.circulant_for(3 * P):
            return full_system(self.columns, self.column_block, Bp)
        return self._factored("full", lambda: self.patch_matrix, Bp)

    @cached_property
    def mirror_map(self):
        """(P,) index of each patch's mirror image under z -> -z, or None if the meshes are not
        mirror symmetric (then the monolayer reduction keeps every patch)."""
        rects, ys = self.patch_arrays()
        key = {(round(r[0], 9), round(r[1], 9), round(-r[3], 9), round(-r[2], 9), round(y, 9)): i
               for i, (r, y) in enumerate(zip(rects, ys))}
        out = np.empty(len(rects), dtype=np.int64)
        for i, (r, y) in enumerate(zip(rects, ys)):
            j = key.get((round(r[0], 9), round(r[1], 9), round(r[2], 9), round(r[3], 9), round(y, 9)))
            if j is None:
                return None
            out[i] = j
        return out

    @cached_property
    def mirror_pairs(self):
        """The even (monolayer) patch modes in index form, one per column of `mirror_basis`:
        (i1, i2, w1, w2), column k = w1[k] e_{i1[k]} + w2[k] e_{i2[k]} over the 3P patch-force
        entries (f_x, f_y even, f_z odd under z -> -z; a self-mirrored patch keeps f_x, f_y with
        i2 = i1, w2 = 0)."""
        mp = self.mirror_map
        i1, i2, w1, w2 = [], [], [], []
        r = 1.0 / np.sqrt(2.0)
        for p in range(len(mp)):
            q = mp[p]
            if q < p:
                continue
            for c in range(2 if q == p else 3):
                i1.append(3 * p + c)
                if q == p:
                    i2.append(3 * p + c)
                    w1.append(1.0)
                    w2.append(0.0)
                else:
                    i2.append(3 * q + c)
                    w1.append(r)
                    w2.append(r if c < 2 else -r)
        return (np.array(i1, dtype=np.int64), np.array(i2, dtype=np.int64), np.array(w1), np.array(w2))

    @cached_property
    def mirror_basis(self):
        """(3P, Pe) orthonormal basis of patch-force vectors even under z -> -z (f_x, f_y even,
        f_z odd) and the (3, 2) neutrality rows kept (x, y): z forces of even vectors sum to 0.
        Dense, for inspection; the solver uses the index form `mirror_pairs`."""
        i1, i2, w1, w2 = self.mirror_pairs
        T = np.zeros((3 * self.n_patches, len(i1)))
        k = np.arange(len(i1))
        T[i1, k] += w1
        T[i2, k] += w2
        return T

    def _mirror_project(self, W: np.ndarray) -> np.ndarray:
        """``T^T W T`` for T = `mirror_basis`, by gathering rows and columns (two entries per
        column of T) instead of dense products."""
        i1, i2, w1, w2 = self.mirror_pairs
        A = W[:, i1] * w1 + W[:, i2] * w2
        return w1[:, None] * A[i1] + w2[:, None] * A[i2]

    @cached_property
    def mirror_reduction(self):
        """(patches, columns, scale) that give ``M_sp @ mirror_basis`` for spheres in the plane
        z = 0 from the rows of one patch per mirror pair: the monolayer rows (U_x, U_y, Omega_z,
        E_xx-yy, E_xy, E_xx+yy-2zz) are even under z -> -z, so a sphere couples to the mirror
        patch q of p exactly as to p with f_z reversed, and the even column of the pair is
        sqrt(2) times p's column (p's own column for a self-mirrored patch). ``patches`` (K,)
        the representatives, ``columns`` (Pe,) indices into their 3K columns, ``scale`` (Pe,)."""
        i1, i2, w1, w2 = self.mirror_pairs
        reps, rank = np.unique(i1 // 3, return_inverse=True)  # i1 ascending: one rank per patch p
        cols = 3 * rank + i1 % 3
        scale = np.where(w2 == 0.0, 1.0, np.sqrt(2.0))
        return reps.astype(np.int64), cols.astype(np.int64), scale

    @cached_property
    def mirror_constraints(self) -> np.ndarray:
        """(Pe, 2) the x, y neutrality rows in the even (monolayer) patch modes (z forces of even
        modes sum to 0)."""
        Bp = np.zeros((3 * self.n_patches, 2))
        Bp[0::3, 0] = 1.0
        Bp[1::3, 1] = 1.0
        i1, i2, w1, w2 = self.mirror_pairs
        return w1[:, None] * Bp[i1] + w2[:, None] * Bp[i2]

    @cached_property
    def circulant_system_mirror(self):
        """The even-mode patch system factored per Fourier mode (meshes of uniform columns only),
        whatever its size (the wall tables need its per-mode factors)."""
        return even_system(self.columns, self.column_block, self.mirror_pairs, self.mirror_constraints)

    @cached_property
    def patch_system_mirror(self):
        """`patch_system` restricted to the even (monolayer) patch modes, with x, y neutrality:
        per Fourier mode (`circulant_for`), else dense with its factors cached on disk like
        `patch_system`."""
        if self.circulant_for(len(self.mirror_pairs[0])):
            return self.circulant_system_mirror
        return self._factored("mirror", lambda: self._mirror_project(self.patch_matrix), self.mirror_constraints)

    @cached_property
    def far(self) -> FarRegion | None:
        """The far region's unknowns (`wallsd.walls.far`), or None (``far_region = False``)."""
        if not self.far_region:
            return None
        f = FarRegion(self)
        return f if f.size else None

    @cached_property
    def _far_couplings(self):
        return self.far.patch_couplings(), self.far.far_block(), self.far.constraints()

    @cached_property
    def far_border(self) -> FarBorder | None:
        """The far unknowns bordering `patch_system` (every unknown, the cross-sections too)."""
        if self.far is None:
            return None
        E, F, bf = self._far_couplings
        return border(self.far, self.patch_system, E, bf, F, None)

    @cached_property
    def far_border_mirror(self) -> FarBorder | None:
        """The even far unknowns bordering `patch_system_mirror` (no cross-sections: odd)."""
        if self.far is None or not self.far.n_modes:
            return None
        E, F, _ = self._far_couplings
        n = self.far.n_modes
        T = np.zeros((self.far.size, n // 2))
        T[:n] = self.far.even_basis()
        i1, i2, w1, w2 = self.mirror_pairs
        Em = (w1[:, None] * E[i1] + w2[:, None] * E[i2]) @ T
        return border(self.far, self.patch_system_mirror, Em, np.zeros((2, n // 2)), T.T @ F @ T, T)

    def patch_arrays(self):
        """(rects (P, 4), ys (P,)): bottom patches first, then top."""
        rb, rt = self.bottom.rectangles(), self.top.rectangles()
        ys = np.r_[np.zeros(len(rb)), np.full(len(rt), self.cell.height)]
        return np.ascontiguousarray(np.vstack([rb, rt])), ys


def graded_walls(height: float, period: float, half_width: float, h_min: float, growth: float, *,
                 x_centre: float | None = None, images: int = 0, far_region: bool = True) -> SlitWalls:
    """Walls with patches of size ``h_min`` under ``z = 0`` (and under ``x = x_centre`` if given,
    else uniform in x) growing by ``growth`` away from there, out to ``|z| = half_width``."""
    ze = graded_edges(half_width, h_min, growth)
    if x_centre is None:
        kw = {"nx": max(1, int(round(period / h_min)))}
    else:
        xe = graded_edges(period / 2, h_min, growth) + period / 2
        shift = x_centre - period / 2
        if abs(shift) > 1e-12 * period:
            raise MeshError("graded_walls: x grading is centred at L/2; place the sphere there")
        kw = {"x_edges": xe}
    cell = SlitCell(height, period)
    return SlitWalls(cell, strip_mesh(0.0, period, half_width, z_edges=ze, **kw),
                     strip_mesh(height, period, half_width, z_edges=ze, **kw), images, far_region=far_region)


def combined_mobility(positions: np.ndarray, radii: np.ndarray, dofs: DofMap, walls: SlitWalls) -> np.ndarray:
    """The symmetric grand mobility of spheres (layout ``dofs``) and patches (3 force components
    each, bottom then top), exact x-periodic free-space Stokeslet (`wallsd.walls.images`)."""
    rects, ys = walls.patch_arrays()
    ns = dofs.size
    n = ns + 3 * len(rects)
    out = np.zeros((n, n))
    Mss, Msp = sphere_patch_coupling(positions, radii, dofs, walls)
    out[:ns, :ns] = Mss
    out[:ns, ns:] = Msp
    out[ns:, :ns] = Msp.T
    out[ns:, ns:] = walls.patch_matrix
    return out


def sphere_patch_coupling(positions: np.ndarray, radii: np.ndarray, dofs: DofMap, walls: SlitWalls,
                          patches: np.ndarray | None = None):
    """(sphere-sphere block (ns, ns), sphere-patch block (ns, 3P)), periodic images included;
    ``patches`` (indices) restricts the columns to those patches (in that order)."""
    return (sphere_sphere_block(positions, radii, dofs, walls),
            sphere_patch_block(positions, radii, dofs, walls, patches))


def sphere_patch_block(positions: np.ndarray, radii: np.ndarray, dofs: DofMap, walls: SlitWalls,
                       patches: np.ndarray | None = None) -> np.ndarray:
    """(ns, 3P) the spheres' rows for the patch forces (exact image sums); ``patches`` (indices)
    restricts the columns to those patches (in that order)."""
    rects, ys = walls.patch_arrays()
    if patches is not None:
        rects, ys = np.ascontiguousarray(rects[patches]), np.ascontiguousarray(ys[patches])
    ir = walls.image_rules
    Msp = np.zeros((dofs.size, 3 * len(rects)))
    gx, gw = _sphere_patch_rules()
    assemble_sphere_patch(np.ascontiguousarray(positions, float), np.ascontiguousarray(radii, float), dofs.local,
                          rects, ys, ir.period, ir.images, ir.nodes, ir.weights, ir.gauge, gx, gw, Msp)
    return Msp


def sphere_sphere_block(positions: np.ndarray, radii: np.ndarray, dofs: DofMap, walls: SlitWalls) -> np.ndarray:
    """(ns, ns) the x-periodic free-space DBB87 blocks of the spheres (exact image sums, the same
    gauge as the patches)."""
    return periodic_sphere_blocks(positions, radii, dofs.local, walls.image_rules, np.zeros((dofs.size, dofs.size)))


def _translation_rows(dofs: DofMap, comps) -> np.ndarray:
    """(ns, len(comps)) indicator of the spheres' translational entries of the given components
    (the columns of the neutrality constraint)."""
    Bs = np.zeros((dofs.size, len(comps)))
    for k, c in enumerate(comps):
        if c in dofs.local:
            Bs[dofs.mask([c]), k] = 1.0
    return Bs


def patch_forces(positions, radii, dofs: DofMap, walls: SlitWalls, P_spheres: np.ndarray) -> np.ndarray:
    """Deviation forces (3P,) that the patches exert on the fluid when the spheres exert the
    force-like vector ``P_spheres`` (layout ``dofs``, F, L and S on the fluid): the patch rows of
    the eliminated system. Their sum over a wall is the *direct* excess wall force, the
    momentum-balance diagnostic of the reciprocal value (full patch set, no mirror pairing)."""
    Msp = sphere_patch_block(positions, radii, dofs, walls)
    Bs = _translation_rows(dofs, (0, 1, 2))
    b, c = -(Msp.T @ P_spheres), -(Bs.T @ P_spheres)
    fb = walls.far_border
    if fb is None:
        return walls.patch_system.solve(b, c)
    return fb.solve(walls.patch_system, b, c, -(fb.sphere_rows(positions, radii, dofs).T @ P_spheres))


def wall_corrected_mobility(positions: np.ndarray, radii: np.ndarray, dofs: DofMap, walls: SlitWalls) -> np.ndarray:
    """The spheres' grand mobility with the walls eliminated (patches and the neutrality
    multiplier), laid out by ``dofs``; symmetric. The patch system is factored once per walls."""
    if dofs.symmetry == "monolayer" and walls.mirror_map is not None:
        # even patch modes only (half the wall unknowns), x and y neutrality; the rows of one
        # patch per mirror pair give them (`SlitWalls.mirror_reduction`)
        system = walls.patch_system_mirror
        reps, cols, scale = walls.mirror_reduction
        Mss, Msp = sphere_patch_coupling(positions, radii, dofs, walls, patches=reps)
        Msp = Msp[:, cols] * scale
        comps = (0, 1)
        fb = walls.far_border_mirror
    else:
        Mss, Msp = sphere_patch_coupling(positions, radii, dofs, walls)
        system = walls.patch_system
        comps = (0, 1, 2)
        fb = walls.far_border
    Bs = _translation_rows(dofs, comps)
    M = Mss - system.eliminate(Msp, Bs)
    if fb is not None:  # the far unknowns: a border of the patch system (`wallsd.walls.far`)
        M -= fb.correction(fb.sphere_rows(positions, radii, dofs), Msp, Bs)
    return checked_mobility(M,
                            f"the wall discretisation is not consistent for this configuration ({walls.n_patches} "
                            "patches); refine the patches or widen the near region")


def checked_mobility(M: np.ndarray, advice: str) -> np.ndarray:
    """M symmetrised, or a SolverError (with ``advice``) when it is not positive definite."""
    M = 0.5 * (M + M.T)
    try:
        cholesky_upper(M)
    except np.linalg.LinAlgError:
        raise SolverError(f"the wall-corrected mobility is not positive definite: {advice}") from None
    return M
