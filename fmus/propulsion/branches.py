"""Root selection for the propeller's thrust and torque inversions (paper eqs 13-16).

At a fixed advance speed V_pr != 0 the thrust is a function of one angle only. With
``x = atan2(|V_pr|, w) in (0, pi)``, ``w = 0.35 D n_pr`` the blade-section tangential speed [m/s]
and ``s = sign(V_pr)`` (so the hydrodynamic pitch angle is ``beta = s x``, eq 16):

    F_th = K V_pr^2 g(x),   g(x) = C_T*(s x) / sin^2 x,   K = (pi/8) rho D^2      (eqs 13, 14)
    T_pr = K D V_pr^2 h(x), h(x) = C_Q*(s x) / sin^2 x

and ``w = |V_pr| cot x`` falls monotonically from +inf (x -> 0) to -inf (x -> pi). g tends to
+inf at x -> 0 (C_T*(0) > 0) and to -inf at x -> pi (C_T*(+-pi) < 0), so a solution always
exists, but g is not monotonic in between (e.g. for V_pr > 0 it has a local minimum near
x = 75 deg and a maximum near 95 deg): for small commands of either sign there can be up to
three shaft speeds. :class:`BranchTable` samples g on a grid once and brackets the root chosen by
the rule of docs/propulsion.md:

* command >= 0: the largest shaft speed (smallest x) -- the outer "ahead" branch, on which
  F_th rises monotonically with n_pr; for u >= 0 it is the unique positive-thrust solution;
* command < 0: the smallest (most negative) shaft speed (largest x) -- the outer "astern"
  branch, on which F_th falls monotonically as n_pr becomes more negative.

Running minima (from x -> 0) and maxima (from x -> pi) of g are monotonic, so the bracketing
cell is found by binary search (``bisect``); the root is then refined by the caller.
No FMI imports.
"""
from __future__ import annotations

import math
from bisect import bisect_left, bisect_right

import numpy as np

from fmus.propulsion.fourquadrant import ct_cq_array

#: the grid ends this close to 0 and pi [rad]; closer roots use the V_pr = 0 closed form
X_EDGE = 1e-10
#: outside (MONOTONE_EDGE, pi - MONOTONE_EDGE) g and h are monotonic in x (checked in tests)
MONOTONE_EDGE = np.radians(20.0)


def _grid() -> np.ndarray:
    """x grid on (0, pi): geometric towards both ends (g ~ 1/x^2 there), uniform in between."""
    edge = np.geomspace(X_EDGE, 0.05, 240, endpoint=False)
    mid = np.linspace(0.05, np.pi - 0.05, 1201)
    return np.concatenate([edge, mid, (np.pi - edge)[::-1]])


class BranchTable:
    """Sampled g(x) (thrust) and h(x) (torque) for one sign of V_pr, with root brackets."""

    def __init__(self, sign: float):
        self.sign = 1.0 if sign >= 0 else -1.0
        self.x = _grid()
        ct, cq = ct_cq_array(self.sign * self.x)
        s2 = np.sin(self.x) ** 2
        self.g = ct / s2
        self.h = cq / s2
        # nonincreasing in index: running min from the left, running max from the right
        self._neg_min_left = -np.minimum.accumulate(self.g)
        self._neg_max_right = -np.maximum.accumulate(self.g[::-1])[::-1]
        # plain lists: bisect and scalar indexing are several times faster than numpy for scalars
        self._xl, self._gl = self.x.tolist(), self.g.tolist()
        self._nml, self._nmr = self._neg_min_left.tolist(), self._neg_max_right.tolist()
        mid = (self.x > MONOTONE_EDGE) & (self.x < np.pi - MONOTONE_EDGE)
        #: max |h| over the middle band: for T_max/(K D V^2) above it the torque root is unique
        self.h_mid_max = float(np.max(np.abs(self.h[mid])))

    def thrust_bracket(self, c: float):
        """Grid cell (x_a, x_b, x0) holding the chosen root of g(x) = c, or None off the grid.

        x0 is the linear interpolation of g in the cell, a starting point for Newton.

        c >= 0: the smallest root x (largest shaft speed); c < 0: the largest root x.
        None means the root lies in (0, X_EDGE) or (pi - X_EDGE, pi): the caller then uses
        the V_pr = 0 closed form (relative error ~ 2 x, below 1e-9).
        """
        if c >= 0.0:
            i = bisect_left(self._nml, -c)
            if i == 0 or i >= len(self.x):
                return None
            i -= 1
        else:
            i = bisect_right(self._nmr, -c) - 1
            if i < 0 or i >= len(self.x) - 1:
                return None
        xa, xb, ga, gb = self._xl[i], self._xl[i + 1], self._gl[i], self._gl[i + 1]
        return xa, xb, xa + (c - ga) * (xb - xa) / (gb - ga) if gb != ga else 0.5 * (xa + xb)

    def torque_bracket(self, x0: float, c_abs: float, q_sign: float):
        """Cell between x0 and the first grid point towards x = pi/2 with q_sign*h(x) <= c_abs.

        Moving x towards pi/2 lowers |n_pr| (w = |V_pr| cot x). Returns (x_a, x_b) with the
        root between them, or None if |T_pr| stays above the limit all the way to n_pr = 0.
        """
        i0 = int(np.searchsorted(self.x, x0))
        if x0 < 0.5 * np.pi:
            idx = np.arange(i0, int(np.searchsorted(self.x, 0.5 * np.pi)))
        else:
            idx = np.arange(i0 - 1, int(np.searchsorted(self.x, 0.5 * np.pi)) - 1, -1)
        if idx.size == 0:
            return None
        ok = np.nonzero(q_sign * self.h[idx] <= c_abs)[0]
        if ok.size == 0:
            return None
        j = idx[ok[0]]
        prev = x0 if ok[0] == 0 else self.x[idx[ok[0] - 1]]
        return prev, self.x[j]


def newton_bracketed(fd, w_neg: float, w_pos: float, w: float, tol: float = 1e-13,
                     max_iter: int = 60) -> float:
    """Root of f with f(w_neg) <= 0 <= f(w_pos); ``fd(w) -> (f, f')``; Newton from ``w``.

    Steps leaving the current bracket are replaced by bisection, so it always converges.
    Once a Newton step is below ``sqrt(tol) * max(1, |w|)`` convergence is quadratic and the
    error after that step is ~ |f''/(2 f')| step^2 <= ~tol |w| for the smooth thrust and torque
    curves (f ~ w^2, f''/(2 f') ~ 1/(2 w)): the step is taken and no further evaluation is made.
    """
    if not (min(w_neg, w_pos) <= w <= max(w_neg, w_pos)):
        w = 0.5 * (w_neg + w_pos)
    quad = math.sqrt(tol)
    for _ in range(max_iter):
        f, df = fd(w)
        if f == 0.0:
            return w
        if f < 0.0:
            w_neg = w
        else:
            w_pos = w
        lo, hi = (w_neg, w_pos) if w_neg < w_pos else (w_pos, w_neg)
        scale = max(1.0, abs(w))
        w_new = w - f / df if df != 0.0 else 0.5 * (lo + hi)
        if not (lo <= w_new <= hi):
            w_new = 0.5 * (lo + hi)
        elif abs(w_new - w) <= quad * scale:
            return w_new
        if hi - lo <= tol * scale:
            return w_new
        w = w_new
    return w
