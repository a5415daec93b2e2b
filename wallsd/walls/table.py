"""The wall correction of a monolayer's mobility, tabulated once per cell (issue 16, item 3).

Between walls the far-field mobility is ``M_eff = M_ss - C`` with the wall correction

    C = [G Bs] K^-1 [G Bs]^T = G W^-1 G^T - D S^-1 D^T,   D = G W^-1 B - Bs,

G the sphere-patch couplings (`wallsd.walls.slit`). Assembling G costs (spheres x patches x
quadrature x images) per configuration and forming C costs (6N)^2 x patch unknowns. For a
monolayer (all centres at z = 0) in walls of uniform columns (`wallsd.walls.circulant`) the
correction of a pair depends on x_i - x_j, y_i, y_j and the phase of the pair relative to the
patch columns; the phase dependence is the patch mesh's discretisation error (the continuum walls
are translation invariant). This module tabulates the phase average

    T(dx, y_i, y_j) = (1/h) int_0^h C(x + s + dx, x + s) ds

once per cell and radius pair, and interpolates it per configuration (cubic Lagrange in dx on a
periodic grid of spacing h/p, in y_i and y_j on Chebyshev-Lobatto nodes clustered at the walls).
The table comes from p phase samples of n_y probe spheres in one column: with W block circulant,
a probe moved by c columns couples to the patches moved by c columns, so

    C(phi_s + c h, phi_t) = (1/n) sum_k exp(2 pi i k c / n) Ghat_k(s)^H W_k^-1 Ghat_k(t)

(Ghat the column DFT of the probe couplings), all column offsets from one inverse DFT; the
constraint part D depends on the phase only. Build cost: the couplings of p n_y probes, n//2 + 1
triangular solves of one column's size and the Gram products; per configuration: N^2 pair
interpolations instead of the coupling assembly and the (6N)^2 x patch-unknowns product.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
from numba import njit, prange

from ..dofs import DofMap
from ..errors import MeshError, SolverError
from ..hydro.linalg import cholesky_upper
from .circulant import CirculantPatchSystem, even_system
from .slit import SlitWalls, _translation_rows, sphere_patch_coupling, sphere_sphere_block

#: Largest dx spacing of the table [a]: p = ceil(h / PHASE_SPACING) phase samples per patch
#: column of width h (8 at the default run's edge 0.98, 4 at 0.5); Chebyshev-Lobatto nodes in y.
#: The interpolation error they cost is measured in benchmarks/walls_table.py (2.3e-5 and 3.1e-5
#: of the largest mobility entry at edges 1 and 0.5).
PHASE_SPACING = 0.125
Y_NODES = 64


def phases_for(walls: SlitWalls) -> int:
    return max(2, int(np.ceil(walls.cell.period / walls.columns.n / PHASE_SPACING - 1e-9)))


def chebyshev_nodes(lo: float, hi: float, n: int) -> np.ndarray:
    k = np.arange(n)
    return lo + (hi - lo) * 0.5 * (1.0 - np.cos(np.pi * k / (n - 1)))


@dataclass(frozen=True, eq=False)
class WallTable:
    """T (p n, n_y, n_y, m, m) for target radius ``a_t`` and source radius ``a_s``: the phase
    averaged wall correction of a monolayer pair at dx = u h / p, y_i = ys[i], y_j = ys[j]
    (components ``local`` of `wallsd.dofs`, monolayer layout)."""

    period: float
    spacing: float
    ys: np.ndarray
    values: np.ndarray
    local: np.ndarray


def _system(walls: SlitWalls) -> CirculantPatchSystem:
    system = walls.patch_system_mirror
    if isinstance(system, CirculantPatchSystem):
        return system
    i1, i2, w1, w2 = walls.mirror_pairs
    Bp = np.zeros((3 * walls.n_patches, 2))
    Bp[0::3, 0] = 1.0
    Bp[1::3, 1] = 1.0
    Be = w1[:, None] * Bp[i1] + w2[:, None] * Bp[i2]
    return even_system(walls.columns, walls.column_block, walls.mirror_pairs, Be)


def build_table(walls: SlitWalls, a_t: float, a_s: float, level: str = "FTS", *, phases: int | None = None,
                y_nodes: int = Y_NODES) -> WallTable:
    """The phase-averaged wall correction of (target radius a_t, source radius a_s) pairs."""
    if walls.columns is None or walls.mirror_map is None:
        raise MeshError("a wall table needs meshes of uniform, mirror-symmetric columns (the generated ones)")
    system = _system(walls)
    n = walls.columns.n
    p = phases_for(walls) if phases is None else int(phases)
    h = walls.cell.period / n
    H = walls.cell.height
    reps, cols, scale = walls.mirror_reduction
    ys = chebyshev_nodes(min(a_t, a_s), H - min(a_t, a_s), y_nodes)
    ny = len(ys)
    phi = np.arange(p) * h / p

    def probes(radius):
        pos = np.array([[x, y, 0.0] for x in phi for y in ys])  # phase-major, then y
        d = DofMap(len(pos), level, "monolayer")
        _, Msp = sphere_patch_coupling(pos, np.full(len(pos), radius), d, walls, patches=reps)
        return Msp[:, cols] * scale, d

    Gt, dofs = probes(a_t)
    Gs = Gt if a_s == a_t else probes(a_s)[0]
    m = dofs.per_sphere
    bs = _translation_rows(dofs, (0, 1))
    Dt = Gt @ system.WB - bs
    Ds = Dt if a_s == a_t else Gs @ system.WB - bs
    cons = Dt @ sla.cho_solve(system.S, Ds.T)  # (p ny m, p ny m), independent of the column offset

    def spectrum(G):
        Gc = G.T[system.perm].reshape(n, system.b, -1)
        return np.fft.rfft(Gc, axis=0)  # (nk, b, p ny m)

    Ht = spectrum(Gt)
    Hs = Ht if a_s == a_t else spectrum(Gs)
    M = ny * m
    nk = Ht.shape[0]
    Yt = np.empty((nk, system.b, p * M), complex)
    Ys = Yt if Hs is Ht else np.empty_like(Yt)
    for k in range(nk):
        f = system.factors[k]
        tr = "N" if f[1] else "C"  # W_k = L L^H (lower) or U^H U: Y = L^-1 G or U^-H G, C = Y^H Y
        Yt[k] = sla.solve_triangular(f[0], Ht[k], trans=tr, lower=f[1], check_finite=False)
        if Ys is not Yt:
            Ys[k] = sla.solve_triangular(f[0], Hs[k], trans=tr, lower=f[1], check_finite=False)
    # C(phi_s + c h, phi_t) = (1/n) sum_k mult_k Re(exp(2 pi i k c / n) Q_k[s, t]), one product per (s, t)
    k = np.arange(nk)
    mult = np.where((k == 0) | ((n % 2 == 0) & (k == n // 2)), 1.0, 2.0)
    c = np.arange(n)
    ph = np.exp(2j * np.pi * np.outer(c, k) / n) * (mult / (n * p))  # (n, nk), the phase average's 1/p too
    T = np.zeros((p * n, M, M))
    cons = cons.reshape(p, M, p, M)
    for s in range(p):
        ys_ = Yt[:, :, s * M:(s + 1) * M].conj()
        for t in range(p):
            Q = np.einsum("kbi,kbj->kij", ys_, Ys[:, :, t * M:(t + 1) * M], optimize=True)  # (nk, M, M)
            blk = (ph @ Q.reshape(nk, M * M)).real.reshape(n, M, M)
            T[(s - t + p * c) % (p * n)] += blk - cons[s, :, t, :][None] / p
    values = np.ascontiguousarray(T.reshape(p * n, ny, m, ny, m).transpose(0, 1, 3, 2, 4))
    return WallTable(float(walls.cell.period), h / p, ys, values, dofs.local)


@njit(cache=True)
def _lagrange4(x, nodes, j0, w):
    """Cubic Lagrange weights at x on nodes[j0:j0+4]."""
    for a in range(4):
        v = 1.0
        for b in range(4):
            if b != a:
                v *= (x - nodes[j0 + b]) / (nodes[j0 + a] - nodes[j0 + b])
        w[a] = v


@njit(cache=True)
def _y_stencil(y, nodes, w):
    n = nodes.shape[0]
    j = np.searchsorted(nodes, y) - 2
    j0 = min(max(j, 0), n - 4)
    _lagrange4(y, nodes, j0, w)
    return j0


@njit(cache=True, parallel=True)
def interpolate_pairs(pos_t, pos_s, L, spacing, ys, values, out):
    """out (Nt m, Ns m) = T interpolated at every pair (target i, source j), dx = x_i - x_j mod L."""
    Nt = pos_t.shape[0]
    Ns = pos_s.shape[0]
    nu = values.shape[0]
    m = values.shape[3]
    nodes_u = np.arange(4) * 1.0
    for i in prange(Nt):
        wu = np.empty(4)
        wy = np.empty(4)
        wz = np.empty(4)
        acc = np.empty((m, m))
        ji = _y_stencil(pos_t[i, 1], ys, wy)
        for j in range(Ns):
            jj = _y_stencil(pos_s[j, 1], ys, wz)
            u = ((pos_t[i, 0] - pos_s[j, 0]) % L) / spacing
            u0 = int(np.floor(u)) - 1
            _lagrange4(u - u0, nodes_u, 0, wu)
            acc[:, :] = 0.0
            for a in range(4):
                ua = (u0 + a) % nu
                for b in range(4):
                    for c in range(4):
                        w = wu[a] * wy[b] * wz[c]
                        for p in range(m):
                            for q in range(m):
                                acc[p, q] += w * values[ua, ji + b, jj + c, p, q]
            for p in range(m):
                for q in range(m):
                    out[i * m + p, j * m + q] = acc[p, q]


class TabulatedWalls:
    """The monolayer wall correction of one set of walls for the radii of a scene, tabulated
    (`build_table`) per ordered pair of distinct radii, built on first use."""

    def __init__(self, walls: SlitWalls, radii, level: str = "FTS", *, phases: int | None = None,
                 y_nodes: int = Y_NODES):
        self.walls = walls
        self.level = level
        self.radius_values, self.classes = np.unique(np.asarray(radii, float), return_inverse=True)
        self.phases, self.y_nodes = phases, y_nodes
        self._tables: dict = {}

    def table(self, a: int, b: int) -> WallTable:
        if (a, b) not in self._tables:
            self._tables[(a, b)] = build_table(self.walls, float(self.radius_values[a]), float(self.radius_values[b]),
                                               self.level, phases=self.phases, y_nodes=self.y_nodes)
        return self._tables[(a, b)]

    def correction(self, positions: np.ndarray, dofs: DofMap) -> np.ndarray:
        """The interpolated wall correction C (ns, ns) of a monolayer configuration."""
        pos = np.ascontiguousarray(positions, float)
        m = dofs.per_sphere
        out = np.zeros((dofs.size, dofs.size))
        idx = [np.nonzero(self.classes == c)[0] for c in range(len(self.radius_values))]
        for a, ia in enumerate(idx):
            for b, ib in enumerate(idx):
                if len(ia) == 0 or len(ib) == 0:
                    continue
                t = self.table(a, b)
                blk = np.zeros((len(ia) * m, len(ib) * m))
                interpolate_pairs(np.ascontiguousarray(pos[ia]), np.ascontiguousarray(pos[ib]), t.period, t.spacing,
                                  t.ys, t.values, blk)
                ra = (ia[:, None] * m + np.arange(m)).ravel()
                rb = (ib[:, None] * m + np.arange(m)).ravel()
                out[np.ix_(ra, rb)] = blk
        return out


def tabulated_mobility(positions: np.ndarray, radii: np.ndarray, dofs: DofMap, tables: TabulatedWalls) -> np.ndarray:
    """The spheres' wall-corrected mobility with the tabulated wall correction: the exact periodic
    free-space blocks minus the interpolated correction; symmetric, checked positive definite."""
    M = sphere_sphere_block(positions, radii, dofs, tables.walls) - tables.correction(positions, dofs)
    M = 0.5 * (M + M.T)
    try:
        cholesky_upper(M)
    except np.linalg.LinAlgError:
        raise SolverError(
            "the tabulated wall-corrected mobility is not positive definite for this configuration; use "
            "[walls] far_field = \"dense\", or refine the patches") from None
    return M
