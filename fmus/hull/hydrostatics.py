"""Fast nonlinear restoring force: the block mesh summed per column in closed form (docs/hull.md s. 3).

The paper's sum (eq. 9, ``blockmesh.submerged_direct``) costs 32000 blocks x 650 components per
evaluation. Two exact-or-nearly-exact shortcuts make it ~1000x cheaper (accuracy: docs/hull.md,
tests/unit/hull/test_hydrostatics.py):

1. Columns. The blocks of one column share (x_b, y_b); their NED centroids lie on a straight line,
   so with the surface elevation ``zeta*`` taken where the column pierces the surface the depth
   is linear in the block index j: ``d_j = D0 - R22 dz j`` and ``sigma_j = clip(a + b j, 0, 1)``
   with ``a = D0/dz + 1/2``, ``b = -R22``. The sums ``sum sigma_j`` and ``sum j sigma_j`` of a
   clipped linear ramp over j = 0..n-1 have closed forms (fully wet part + partial part), so a
   column costs O(1). ``zeta*`` comes from a fixed-point iteration on the piercing point (2 passes).
2. Long-crested sea. zeta depends on ``s = X cos(beta) + Y sin(beta)`` only; it is computed exactly
   on a 1-D grid following the ship (``seastate.ElevationGrid``) and interpolated linearly.

Forces: buoyancy ``rho g V_sub`` up (NED) at the centre of buoyancy, weight ``m g`` down at G,
both expressed in body axes about o: ``tau = [f; r x f]`` summed (paper eqs 10-11).
No FMI imports.
"""
from __future__ import annotations

import math

import numpy as np

from fmus.common.seastate import ElevationGrid, SeaState
from fmus.hull.blockmesh import BlockMesh


def _q(n):
    """sum_{j=0}^{n} j^2 (n may be -1 or any float-valued integer array)."""
    return n * (n + 1.0) * (2.0 * n + 1.0) / 6.0


def ramp_sums(a: np.ndarray, b: float, n: int):
    """Closed-form ``S0 = sum_j clip(a + b j, 0, 1)`` and ``S1 = sum_j j clip(a + b j, 0, 1)``.

    Sums over j = 0..n-1 for an array of offsets ``a`` and one slope ``b`` (any sign, 0 allowed).
    Fully wet indices j <= jf contribute 1, partial ones jf < j <= jw contribute a + b j.
    """
    b = float(b)
    flip = b > 0.0
    if flip:                                           # mirror j -> n-1-j: decreasing ramp
        a = a + b * (n - 1)
    c = max(abs(b), 1e-300)                            # ramp a - c j
    top = n - 1.0
    jf = np.floor(np.minimum(np.maximum((a - 1.0) / c, -1.0), top))      # last fully wet index
    jw = np.minimum(np.maximum(np.ceil(np.minimum(a / c, n)) - 1.0, jf), top)  # last wet index
    npart = jw - jf
    sj = 0.5 * (jf + 1.0 + jw) * npart
    s0 = (jf + 1.0) + a * npart - c * sj
    s1 = 0.5 * jf * (jf + 1.0) + a * sj - c * (_q(jw) - _q(jf))
    if flip:
        s1 = top * s0 - s1
    return s0, s1


def restoring_from_buoyancy(V: float, r_B, R: np.ndarray, weight: tuple) -> np.ndarray:
    """Restoring generalized force (6,) [N, N m] in body axes about o (paper eqs 10-11).

    ``weight = (m, r_G, rho, g)``: buoyancy ``rho g V`` acts up at ``r_B``, ``m g`` down at ``r_G``.
    """
    m, r_G, rho, g = weight
    down = R[2]                                    # NED unit vector z expressed in body axes
    f_b = -rho * g * V * down
    f_w = m * g * down
    # r_B x f_b + r_G x f_w with f parallel to ``down``: (rho g V r_B - m g r_G) x (-down)
    lever = m * g * np.asarray(r_G) - rho * g * V * np.asarray(r_B)
    l0, l1, l2 = lever.tolist()
    d0, d1, d2 = down.tolist()
    tau = np.empty(6)
    tau[:3] = f_b + f_w
    tau[3:] = (l1 * d2 - l2 * d1, l2 * d0 - l0 * d2, l0 * d1 - l1 * d0)
    return tau


class ColumnHydrostatics:
    """V_sub and centre of buoyancy of the block mesh by columns, in calm water or waves."""

    def __init__(self, mesh: BlockMesh, sea: SeaState | None, grid_dx: float = 0.5,
                 n_iter: int = 2):
        self.mesh = mesh
        p = mesh.params
        self.sea = sea if (sea is not None and np.any(sea.amp > 0)) else None
        self.n_iter = int(n_iter)
        self.h = float(grid_dx)
        # half extent of the hull in any horizontal direction, plus a margin of two nodes
        self._half = 0.5 * math.hypot(p.length, p.beam) + p.depth + 2.0 * self.h
        if self.sea is not None:
            n_nodes = int(math.ceil(2.0 * self._half / self.h)) + 8   # >= any window of _nodes
            self.grid = ElevationGrid(self.sea, self.h, n_nodes)
            self._offsets = self.h * np.arange(n_nodes)
        self._z_lo, self._z_hi = p.draft - p.depth, p.draft
        self._z_abs = max(abs(self._z_lo), abs(self._z_hi))
        self._cache = {}

    # ---- wave surface ----------------------------------------------------------------------
    def _nodes(self, t: float, lo: float, hi: float):
        """Grid start and node values covering projected positions [lo, hi] [m] at time t.

        The start is rounded down to a multiple of 4 h so that the RK stages of one step (which
        move the ship by centimetres) share the cached nodes; the window only spans the hull's
        extent along the wave direction (the full length in head/following seas, the beam in beam
        seas).
        """
        q = 4.0 * self.h
        s_min = math.floor(lo / q) * q
        n = min(int(math.ceil((hi - s_min) / self.h)) + 2, self.grid.n)
        key = (t, s_min)
        hit = self._cache.get(key)
        if hit is None or hit.size < n:
            if len(self._cache) > 8:
                self._cache.clear()
            hit = self.grid.nodes(t, s_min, n)
            self._cache[key] = hit
        return s_min, hit

    def _zeta_star(self, R, pos, t, h0):
        """Surface elevation [m] where each column pierces it (fixed-point iteration)."""
        sea, mesh = self.sea, self.mesh
        cb, sb = sea.cos_beta, sea.sin_beta
        s_o = cb * pos[0] + sb * pos[1]
        s_rel = (cb * R[0, :2] + sb * R[1, :2]) @ mesh.col_xy     # column at body z = 0, from o
        bz = cb * R[0, 2] + sb * R[1, 2]
        tilt = abs(bz) * self._z_abs + self.h                       # column drift along s
        s_min, z_nodes = self._nodes(t, s_o + s_rel.min() - tilt, s_o + s_rel.max() + tilt)
        s_col = s_rel + (s_o - s_min)
        r22 = R[2, 2] if abs(R[2, 2]) > 1e-9 else 1e-9
        offsets = self._offsets[:z_nodes.size]
        zeta = np.interp(s_col, offsets, z_nodes)
        for _ in range(self.n_iter):
            zc = np.minimum(np.maximum(-(h0 + zeta) / r22, self._z_lo), self._z_hi)
            zeta = np.interp(s_col + bz * zc, offsets, z_nodes)
        return zeta

    # ---- volume and centre -----------------------------------------------------------------
    def submerged(self, R: np.ndarray, pos, t: float):
        """V_sub [m^3] and centre of buoyancy r_B (3,) [m, body axes] at pose (R, pos), time t."""
        mesh = self.mesh
        h0 = pos[2] + R[2, :2] @ mesh.col_xy                        # NED depth of column at z=0
        zeta = 0.0 if self.sea is None else self._zeta_star(R, pos, t, h0)
        d0 = h0 + R[2, 2] * mesh.z[0] + zeta                          # depth of keel-block centroid
        s0, s1 = ramp_sums(d0 / mesh.dz + 0.5, -R[2, 2], mesh.nz)
        S, mx, my = (s0 @ mesh.col_1xy).tolist()
        if S <= 0.0:
            return 0.0, np.zeros(3)
        mz = mesh.z[0] * S - mesh.dz * float(s1.sum())
        return S * mesh.v_block, np.array([mx, my, mz]) / S
