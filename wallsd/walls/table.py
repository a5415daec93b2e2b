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
from ..errors import MeshError
from . import cache
from .images import ImageRules, periodic_sphere_blocks
from .slit import SlitWalls, _translation_rows, checked_mobility, sphere_patch_block

#: Largest dx spacing of the table [a]: p = ceil(h / PHASE_SPACING) phase samples per patch
#: column of width h (8 at the default run's edge 0.98, 4 at 0.5); Chebyshev-Lobatto nodes in y.
#: The interpolation error they cost is measured in benchmarks/walls_table.py (2.3e-5 and 3.1e-5
#: of the largest mobility entry at edges 1 and 0.5).
PHASE_SPACING = 0.125
Y_NODES = 64


def phases_for(walls: SlitWalls) -> int:
    """Phase samples per column: spacing <= `PHASE_SPACING`, and an even count of dx nodes per
    period (`pair_table` puts nodes at both x0 = -L/2 and +L/2)."""
    n = walls.columns.n
    p = max(2, int(np.ceil(walls.cell.period / n / PHASE_SPACING - 1e-9)))
    return p + 1 if (p * n) % 2 else p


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


_TABLE_SOURCE = cache.source_hash(__file__)


def _cached_table(walls: SlitWalls, a_t: float, a_s: float, level: str, phases, y_nodes) -> WallTable:
    key = (f"{walls._cache_key('table')}|{a_t!r}|{a_s!r}|{level}|{phases}|{y_nodes}|{_TABLE_SOURCE}|"
           f"{walls.far_region}")

    def build():
        t = build_table(walls, a_t, a_s, level, phases=phases, y_nodes=y_nodes)
        return dict(period=t.period, spacing=t.spacing, ys=t.ys, values=t.values, local=t.local)

    z, _ = cache.cached_arrays("table", key, build)  # counted and pruned with the patch systems
    return WallTable(float(z["period"]), float(z["spacing"]), z["ys"], z["values"], z["local"])


def build_table(walls: SlitWalls, a_t: float, a_s: float, level: str = "FTS", *, phases: int | None = None,
                y_nodes: int = Y_NODES) -> WallTable:
    """The phase-averaged wall correction of (target radius a_t, source radius a_s) pairs."""
    if walls.columns is None or walls.mirror_map is None:
        raise MeshError("a wall table needs meshes of uniform, mirror-symmetric columns (the generated ones)")
    system = walls.circulant_system_mirror
    n = walls.columns.n
    p = phases_for(walls) if phases is None else int(phases)
    h = walls.cell.period / n
    H = walls.cell.height
    reps, cols, scale = walls.mirror_reduction
    ys = chebyshev_nodes(min(a_t, a_s), H - min(a_t, a_s), y_nodes)
    ny = len(ys)
    phi = np.arange(p) * h / p

    pos = np.array([[x, y, 0.0] for x in phi for y in ys])  # phase-major, then y

    def probes(radius):
        d = DofMap(len(pos), level, "monolayer")
        Msp = sphere_patch_block(pos, np.full(len(pos), radius), d, walls, patches=reps)
        return Msp[:, cols] * scale, d

    Gt, dofs = probes(a_t)
    Gs = Gt if a_s == a_t else probes(a_s)[0]
    m = dofs.per_sphere
    bs = _translation_rows(dofs, (0, 1))
    far = _far_terms(walls, pos, a_t, a_s, dofs, Gt, Gs, bs, n)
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
    # C(phi_s + c h, phi_t) = (1/n) sum_k exp(2 pi i k c / n) Q_k[s, t] over all n modes (Hermitian
    # in k): an inverse real FFT over the modes per (s, t); the phase average adds 1/p
    c = np.arange(n)
    T = np.zeros((p * n, M, M))
    cons = cons.reshape(p, M, p, M)
    YtH = Yt.conj().transpose(0, 2, 1)
    for s in range(p):
        for t in range(p):
            Q = YtH[:, s * M:(s + 1) * M, :] @ Ys[:, :, t * M:(t + 1) * M]  # (nk, M, M)
            if far is not None:
                far(Q, s, t, M)
            blk = np.fft.irfft(Q, n=n, axis=0)
            T[(s - t + p * c) % (p * n)] += (blk - cons[s, :, t, :][None]) / p
    # float32: the interpolation error (2e-5) is far above its rounding (6e-8), and it halves memory and traffic
    values = np.ascontiguousarray(T.reshape(p * n, ny, m, ny, m).transpose(0, 1, 3, 2, 4), dtype=np.float32)
    return WallTable(float(walls.cell.period), h / p, ys, values, dofs.local)


def _far_terms(walls: SlitWalls, pos, a_t, a_s, dofs, Gt, Gs, bs, n):
    """The far region's part of the table (`wallsd.walls.far`, even Hele-Shaw modes), or None: a
    function that adds, for target probes of phase s and source probes of phase t, each mode's
    D_t R(k c h) S^-1 D_s^T (D = Gf - G X - Bs Lam, R the shift by c columns) to the spectrum Q
    that `build_table` transforms: mode n gets (n_cols / 2) (A - i B), A = D_t S^-1 D_s^T,
    B = D_t J S^-1 D_s^T (J the quarter-period shift)."""
    fb = walls.far_border_mirror
    if fb is None:
        return None

    def d_of(radius, G):
        Gf = fb.sphere_rows(pos, np.full(len(pos), radius), dofs)
        return Gf - (fb.XT @ G.T).T - bs @ fb.Lam

    Dt = d_of(a_t, Gt)
    Ds = Dt if (a_s == a_t and Gs is Gt) else d_of(a_s, Gs)
    P = sla.cho_solve(fb.S, Ds.T)  # (nf, probes m)
    DJ = np.empty_like(Dt)
    DJ[:, 0::2], DJ[:, 1::2] = -Dt[:, 1::2], Dt[:, 0::2]  # (cos, sin) pairs of each unknown
    per = 12  # even unknowns per mode: 2 walls x 3 components x (cos, sin)
    modes = fb.size // per
    if modes + 1 > n // 2:
        raise MeshError(f"the far region's {modes} modes need more than {2 * modes + 2} patch columns")

    def add(Q, s, t, M):
        rs, rt = slice(s * M, (s + 1) * M), slice(t * M, (t + 1) * M)
        for q in range(modes):
            c = slice(q * per, (q + 1) * per)
            A = Dt[rs, c] @ P[c, rt]
            B = DJ[rs, c] @ P[c, rt]
            Q[q + 1] += 0.5 * n * (A - 1j * B)

    return add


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


@njit(cache=True)
def _balanced(k, n):
    return k // 2 if k % 2 == 0 else n - 1 - k // 2


@njit(cache=True)
def _stencils(pos, ys):
    """(N,) first node and (N, 4) cubic weights of each sphere's y on the nodes ys."""
    N = pos.shape[0]
    j0 = np.empty(N, dtype=np.int64)
    w = np.empty((N, 4))
    for i in range(N):
        j0[i] = _y_stencil(pos[i, 1], ys, w[i])
    return j0, w


#: Grid of the spheres' image remainder (the exact periodic sum beyond the images of `WINDOW`,
#: smooth on |x0| <= L/2: its nearest singularity is L/2 away): points per period in x0 (even, so
#: that no node is at r = 0, where the difference of the two sums is 0/0) and the same spacing
#: in y_i - y_j. Measured: 8e-8 of the largest mobility entry in the classic cell.
REMAINDER_POINTS = 64
#: Images on each side of the minimum one summed explicitly on the tabulated route (the remainder
#: is smooth on |x0| <= L/2 for any window; 0 leaves its nearest singularity L/2 away).
WINDOW = 0


def window_rules(walls: SlitWalls) -> ImageRules:
    """The walls' image rules cut to the minimum image (and `WINDOW` more on each side), without
    the tail: the explicit part of the spheres' blocks on the tabulated route."""
    ir = walls.image_rules
    nodes = np.zeros((WINDOW + 1, 1, 1))  # K <= 0: no tail terms
    return ImageRules(ir.period, WINDOW, nodes, np.zeros_like(nodes), ir.gauge)


@dataclass(frozen=True, eq=False)
class RemainderTable:
    """R (nx, ny, m, m) on x0 = xs (the minimum-image x separation, -L/2..L/2) and dy = ds: the
    spheres' exact periodic blocks minus those of the explicit window (monolayer, dz = 0)."""

    xs: np.ndarray
    ds: np.ndarray
    values: np.ndarray


def build_remainder(walls: SlitWalls, a_t: float, a_s: float, level: str = "FTS") -> RemainderTable:
    L, H = walls.cell.period, walls.cell.height
    nx = REMAINDER_POINTS
    # the end nodes a hair inside: a probe at exactly +L/2 would take -L/2 as its minimum image
    xs = np.linspace(-0.5 * L, 0.5 * L, nx) * (1.0 - 1e-12)
    dmax = max(H - 2.0 * min(a_t, a_s), 1e-3)  # the y_i - y_j of the tables' nodes (`build_table`)
    nd = max(4, int(np.ceil(2 * dmax / (L / REMAINDER_POINTS))) + 1)
    ds = np.linspace(-dmax, dmax, nd)
    pos = np.zeros((2 * nx * nd, 3))
    pos[1::2, 0] = np.repeat(xs, nd)  # pairs (source at 0, target at (x0, dy))
    pos[1::2, 1] = np.tile(ds, nx)
    pos[:, 1] += dmax + a_s  # both inside the gap
    d = DofMap(2, level, "monolayer")
    m = d.per_sphere
    exact, win = walls.image_rules, window_rules(walls)
    values = np.zeros((nx * nd, m, m))
    rad = np.array([a_s, a_t])
    for k in range(nx * nd):
        pr = np.ascontiguousarray(pos[2 * k:2 * k + 2])
        blk = []
        for ir in (exact, win):
            out = np.zeros((2 * m, 2 * m))
            periodic_sphere_blocks(pr, rad, d.local, ir, out)
            blk.append(out[m:, :m])  # target (row) 1, source (column) 0
        values[k] = blk[0] - blk[1]
    return RemainderTable(xs, ds, values.reshape(nx, nd, m, m))


@njit(cache=True, parallel=True)
def interpolate_remainder(pos_t, pos_s, L, xs, ds, values, out):
    """out (Nt m, Ns m) += R at every pair (target i, source j): x0 the minimum-image x
    separation, dy = y_i - y_j."""
    Nt = pos_t.shape[0]
    Ns = pos_s.shape[0]
    m = values.shape[2]
    for i in prange(Nt):
        wx = np.empty(4)
        wd = np.empty(4)
        for j in range(Ns):
            dx = pos_t[i, 0] - pos_s[j, 0]
            x0 = dx - np.floor(dx / L + 0.5) * L
            jx = _y_stencil(x0, xs, wx)
            jd = _y_stencil(pos_t[i, 1] - pos_s[j, 1], ds, wd)
            for a in range(4):
                for b in range(4):
                    w = wx[a] * wd[b]
                    for p in range(m):
                        for q in range(m):
                            out[i * m + p, j * m + q] += w * values[jx + a, jd + b, p, q]


@dataclass(frozen=True, eq=False)
class PairTable:
    """V (K + 1, n_y, n_y, m, m) = R - T for one ordered pair of radius classes on the
    minimum-image separation x0 = -L/2 + k L/K (k = 0..K, both ends included), y_i = ys, y_j = ys:
    the spheres' periodic remainder (`build_remainder`) less the wall correction (`build_table`),
    so that a pair's far-field block is its minimum-image DBB87 block plus one interpolation."""

    period: float
    spacing: float
    ys: np.ndarray
    values: np.ndarray


@njit(cache=True, parallel=True)
def _combine(T, ys, L, xs, ds, R, out):
    """out[k] = R(x0_k, y_a - y_b) - T(x0_k mod L, y_a, y_b), x0_k = -L/2 + k L/K (R cubic in its grid)."""
    K = T.shape[0]
    ny = T.shape[1]
    m = T.shape[3]
    spacing = L / K
    for k in prange(K + 1):
        wx = np.empty(4)
        wd = np.empty(4)
        x0 = min(max(-0.5 * L + k * spacing, xs[0]), xs[-1])
        jx = _y_stencil(x0, xs, wx)
        src = (k - K // 2) % K
        for a in range(ny):
            for b in range(ny):
                jd = _y_stencil(ys[a] - ys[b], ds, wd)
                for p in range(m):
                    for q in range(m):
                        r = 0.0
                        for u in range(4):
                            for v in range(4):
                                r += wx[u] * wd[v] * R[jx + u, jd + v, p, q]
                        out[k, a, b, p, q] = r - T[src, a, b, p, q]


def pair_table(table: WallTable, remainder: RemainderTable) -> PairTable:
    """The combined table of one ordered pair of radius classes (`PairTable`)."""
    K = table.values.shape[0]
    if K % 2:
        raise ValueError(f"a wall table needs an even number of dx nodes per period (phases x columns), got {K}")
    v = np.empty((K + 1,) + table.values.shape[1:], dtype=np.float32)
    _combine(table.values, table.ys, table.period, remainder.xs, remainder.ds, remainder.values, v)
    return PairTable(table.period, table.period / K, table.ys, v)


@njit(cache=True, parallel=True, fastmath=True)
def add_pairs(pos_t, pos_s, L, ys, values, symmetric, out):
    """out (Nt m, Ns m) += V interpolated at every pair (target i, source j) at its minimum-image
    separation x0 = x_i - x_j (cubic Lagrange in x0, one-sided at +-L/2, and in y_i, y_j).
    ``symmetric`` (pos_t is pos_s, one radius class): pairs j >= i only, the block (j, i) += the
    transpose (V(-x0, y_j, y_i) = V(x0, y_i, y_j)^T), the diagonal blocks symmetrised."""
    Nt = pos_t.shape[0]
    Ns = pos_s.shape[0]
    nu = values.shape[0]
    K = nu - 1
    spacing = L / K
    m = values.shape[3]
    mm = m * m
    flat = values.reshape(nu, values.shape[1], values.shape[2], mm)
    jt, wt = _stencils(pos_t, ys)
    js, ws = _stencils(pos_s, ys)
    nodes_u = np.arange(4) * 1.0
    for k in prange(Nt):
        i = _balanced(k, Nt)
        wu = np.empty(4)
        acc = np.empty(mm, dtype=np.float32)
        ji = jt[i]
        j0 = i if symmetric else 0
        for j in range(j0, Ns):
            jj = js[j]
            dx = pos_t[i, 0] - pos_s[j, 0]
            u = (dx - np.floor(dx / L + 0.5) * L + 0.5 * L) / spacing
            u0 = min(max(int(np.floor(u)) - 1, 0), K - 3)
            _lagrange4(u - u0, nodes_u, 0, wu)
            acc[:] = 0.0
            for a in range(4):
                ua = u0 + a
                for b in range(4):
                    wab = wu[a] * wt[i, b]
                    for c in range(4):
                        w = np.float32(wab * ws[j, c])
                        row = flat[ua, ji + b, jj + c]
                        for e in range(mm):
                            acc[e] += w * row[e]
            if symmetric and j == i:
                for p in range(m):
                    for q in range(m):
                        out[i * m + p, i * m + q] += 0.5 * (acc[p * m + q] + acc[q * m + p])
            else:
                for p in range(m):
                    for q in range(m):
                        out[i * m + p, j * m + q] += acc[p * m + q]
                        if symmetric:
                            out[j * m + q, i * m + p] += acc[p * m + q]


class TabulatedWalls:
    """The monolayer wall correction of one set of walls for the radii of a scene, tabulated
    (`build_table`) per ordered pair of distinct radii, built on first use and combined with the
    spheres' periodic remainder (`pair_table`)."""

    def __init__(self, walls: SlitWalls, radii, level: str = "FTS", *, phases: int | None = None,
                 y_nodes: int = Y_NODES):
        self.walls = walls
        self.level = level
        self.radius_values, self.classes = np.unique(np.asarray(radii, float), return_inverse=True)
        if phases is not None and (int(phases) * walls.columns.n) % 2:
            raise ValueError(f"TabulatedWalls: phases x columns must be even (got phases = {phases}, "
                             f"{walls.columns.n} columns)")
        self.phases, self.y_nodes = phases, y_nodes
        self._tables: dict = {}
        self._remainders: dict = {}
        self._combined: dict = {}
        self._window = window_rules(walls)

    def table(self, a: int, b: int) -> WallTable:
        """The table of (target radius class a, source class b): from memory, from the on-disk cache
        (`wallsd.walls.cache`, keyed by the walls, the radii, the level, the grid and the sources
        of the kernels), or built and written there."""
        if (a, b) not in self._tables:
            at, bs = float(self.radius_values[a]), float(self.radius_values[b])
            self._tables[(a, b)] = _cached_table(self.walls, at, bs, self.level, self.phases, self.y_nodes)
        return self._tables[(a, b)]

    def remainder(self, a: int, b: int) -> RemainderTable:
        if (a, b) not in self._remainders:
            self._remainders[(a, b)] = build_remainder(self.walls, float(self.radius_values[a]),
                                                       float(self.radius_values[b]), self.level)
        return self._remainders[(a, b)]

    def combined(self, a: int, b: int) -> PairTable:
        """R - T of (a, b) (`pair_table`); the wall table itself is not kept in memory after."""
        if (a, b) not in self._combined:
            self._combined[(a, b)] = pair_table(self.table(a, b), self.remainder(a, b))
            del self._tables[(a, b)]
        return self._combined[(a, b)]

    def _pairs(self):
        idx = [np.nonzero(self.classes == c)[0] for c in range(len(self.radius_values))]
        for a, ia in enumerate(idx):
            for b, ib in enumerate(idx):
                if len(ia) and len(ib):
                    yield a, ia, b, ib

    def _minimum_images(self, pos: np.ndarray, radii: np.ndarray, dofs: DofMap) -> np.ndarray:
        return periodic_sphere_blocks(pos, radii, dofs.local, self._window, np.zeros((dofs.size, dofs.size)))

    def sphere_blocks(self, positions: np.ndarray, radii: np.ndarray, dofs: DofMap) -> np.ndarray:
        """The spheres' exact periodic free-space blocks (ns, ns): the minimum image of each pair
        explicitly, the rest interpolated (`build_remainder`)."""
        pos = np.ascontiguousarray(positions, float)
        out = self._minimum_images(pos, radii, dofs)
        m = dofs.per_sphere
        for a, ia, b, ib in self._pairs():
            t = self.remainder(a, b)
            blk = np.zeros((len(ia) * m, len(ib) * m))
            interpolate_remainder(np.ascontiguousarray(pos[ia]), np.ascontiguousarray(pos[ib]), self.walls.cell.period,
                                  t.xs, t.ds, t.values, blk)
            _scatter(out, ia, ib, m, blk)
        return out

    def mobility(self, positions: np.ndarray, radii: np.ndarray, dofs: DofMap) -> np.ndarray:
        """The wall-corrected far-field mobility (ns, ns), symmetric: the minimum-image blocks plus
        the combined tables interpolated at every pair (one pass, `add_pairs`)."""
        pos = np.ascontiguousarray(positions, float)
        out = self._minimum_images(pos, radii, dofs)
        m = dofs.per_sphere
        single = len(self.radius_values) == 1
        for a, ia, b, ib in self._pairs():
            t = self.combined(a, b)
            pa, pb = np.ascontiguousarray(pos[ia]), np.ascontiguousarray(pos[ib])
            if single:
                add_pairs(pa, pb, t.period, t.ys, t.values, True, out)
                continue
            blk = np.zeros((len(ia) * m, len(ib) * m))
            add_pairs(pa, pb, t.period, t.ys, t.values, a == b, blk)
            _scatter(out, ia, ib, m, blk)
        if not single:  # the (a, b) and (b, a) tables agree to their interpolation error only
            out = 0.5 * (out + out.T)
        return out


def _scatter(out, ia, ib, m, blk):
    """out[rows of spheres ia, columns of spheres ib] += blk."""
    if len(ia) * m == out.shape[0] and len(ib) * m == out.shape[1]:
        out += blk  # one class of radii: the spheres in order
        return
    ra = (ia[:, None] * m + np.arange(m)).ravel()
    rb = (ib[:, None] * m + np.arange(m)).ravel()
    out[np.ix_(ra, rb)] += blk


def tabulated_mobility(positions: np.ndarray, radii: np.ndarray, dofs: DofMap, tables: TabulatedWalls, *,
                       check: bool = True) -> np.ndarray:
    """The spheres' wall-corrected mobility with the tabulated wall correction
    (`TabulatedWalls.mobility`), symmetric; ``check``: a Cholesky factorisation proves it positive
    definite (a caller that factors it anyway, the resistance route, passes False)."""
    M = tables.mobility(positions, radii, dofs)
    return checked_mobility(M, TABLE_ADVICE) if check else M


#: What to do when the tabulated mobility of a configuration is not positive definite.
TABLE_ADVICE = "the tabulated wall correction does not fit this configuration; use [walls] far_field = \"dense\", " \
               "or refine the patches"
