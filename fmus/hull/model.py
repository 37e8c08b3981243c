"""The hull: 6-DOF rigid body in the Cummins form with a 3-DOF reduced-order mode (docs/hull.md).

Equations (paper eqs 1-2, 5-11; Fossen 2011), about o in body axes::

    eta'  = J(eta) nu                                   (zyx Euler angles)
    (M_RB + A_inf) nu' = tau_ext + tau_res(eta, t) - mu - D nu_d - C_RB(nu) nu
    x_r'  = A_r x_r + B_r (nu - nu_avg),   mu = C_r x_r  (radiation memory, radiation.py)
    nu_avg' = (nu - nu_avg) / T_f                        (forgetting-factor moving average)

``tau_ext = tau_env + tau_act`` (inputs), ``tau_res`` the nonlinear restoring force of the block
mesh (hydrostatics.py). ``nu_d`` is what the damping acts on: ``nu`` (``damping_velocity =
"ground"``, the paper's D nu) or ``nu_r = nu - nu_c`` ("relative", Fossen 2011 eq. 10.1) with
``nu_c = [R(Theta)^T v_c^n; 0]`` from the current velocity over ground in NED, ``v_c^n = (u_c^n,
v_c^n, 0)`` [m/s] (an input, held over a step like tau_ext). As in the paper only C_RB appears (no added-mass Coriolis C_A(nu)):
docs/hull.md. State vector ``x = [eta (6), nu (6), nu_avg (6), x_r (n)]``.

3-DOF mode: heave, roll, pitch and their rates are held at zero (rows 2, 3, 4 are constrained),
so the surge/sway/yaw rows use the 3x3 sub-matrix of M_RB + A_inf; restoring is not evaluated
(with zero heel and trim it has no surge, sway or yaw component) and only memory entries between
surge, sway and yaw are kept. This equals the 6-DOF equations with those DOFs held by constraint
forces (tests/unit/hull/test_model.py). No FMI imports.
"""
from __future__ import annotations

import math

import numpy as np

from fmus.common import vessel
from fmus.common.integrators import METHODS
from fmus.common.kinematics import euler_rate_matrix, rotation_zyx
from fmus.common.seastate import SeaState, SeaStateParams
from fmus.hull.blockmesh import BlockMesh
from fmus.hull.hydrostatics import ColumnHydrostatics, restoring_from_buoyancy
from fmus.hull.params import DOF3, HullParams
from fmus.hull.radiation import HydroCoefficients, RadiationMemory

MAX_ANGLE = math.radians(80.0)   #: |phi|, |theta| beyond this: the state has diverged [rad]
MAX_SPEED = 100.0                #: |u|, |v|, |w| beyond this [m/s]
MAX_RATE = 5.0                   #: |p|, |q|, |r| beyond this [rad/s]


class DivergenceError(FloatingPointError):
    """The hull state left the physically meaningful range (the message says which)."""


def cross(a, b) -> tuple:
    """a x b of two 3-vectors as a tuple of floats (np.cross is ~20x slower on 3-vectors)."""
    a0, a1, a2 = a
    b0, b1, b2 = b
    return (a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0)


def coriolis_times_nu(M: np.ndarray, nu: np.ndarray) -> np.ndarray:
    """C(nu) nu for C of rigid_body.coriolis_matrix: ``[w x a; v x a + w x b]``, (a, b) = M nu."""
    ab = (M @ nu).tolist()
    a, b = ab[:3], ab[3:]
    v, w = nu[:3].tolist(), nu[3:].tolist()
    wa, va, wb = cross(w, a), cross(v, a), cross(w, b)
    return np.array([wa[0], wa[1], wa[2], va[0] + wb[0], va[1] + wb[1], va[2] + wb[2]])


class HullModel:
    """Derivatives, restoring force and fixed-step integration of the hull state."""

    def __init__(self, params: HullParams = HullParams(), sea: SeaStateParams = SeaStateParams(),
                 hydro: HydroCoefficients = HydroCoefficients()):
        self.params = params
        self.three_dof = params.mode == "3dof"
        self.M_RB = params.mass_matrix()
        A = np.asarray(hydro.A_inf, float)
        self.A_inf = 0.5 * (A + A.T)    # BEM asymmetry is numerical; M must be symmetric (energy)
        self.M = self.M_RB + self.A_inf
        self.D = params.damping_matrix()
        self.relative_damping = params.damping_velocity == "relative"
        dofs = DOF3 if self.three_dof else tuple(range(6))
        self.mask = np.zeros(6)
        self.mask[list(dofs)] = 1.0
        self.Minv = np.zeros((6, 6))
        self.Minv[np.ix_(dofs, dofs)] = np.linalg.inv(self.M[np.ix_(dofs, dofs)])
        self.radiation = RadiationMemory(hydro.radiation_models, dofs)
        self.sea = SeaState(sea)
        self.hydrostatics = ColumnHydrostatics(BlockMesh(params.mesh), self.sea, params.grid_dx)
        self.weight = (params.m, params.r_G, vessel.RHO_WATER, vessel.G)
        self.n_state = 18 + self.radiation.n
        #: fastest radiation pole |lambda| [1/s]: sub-steps are raised so that dt |lambda| <= 0.5
        self.fastest_pole = float(np.abs(np.linalg.eigvals(self.radiation.A)).max()) if self.radiation.n else 0.0
        self._res_key = None
        self._res_val = np.zeros(6)

    # ---- state -----------------------------------------------------------------------------
    def initial(self, eta_nu) -> np.ndarray:
        """State vector from (eta, nu) (12,): nu_avg = nu (no initial perturbation), x_r = 0."""
        x = np.zeros(self.n_state)
        x[:12] = eta_nu
        if self.three_dof:
            x[[2, 3, 4, 8, 9, 10]] = 0.0
        x[12:18] = x[6:12]
        return x

    # ---- forces ----------------------------------------------------------------------------
    def restoring(self, t: float, eta: np.ndarray) -> np.ndarray:
        """Restoring force tau_res (6,) [N, N m] at pose ``eta`` and time ``t`` (cached)."""
        if self.three_dof:
            return np.zeros(6)
        key = (t, eta.tobytes())
        if key != self._res_key:
            R = rotation_zyx(eta[3], eta[4], eta[5])
            V, r_B = self.hydrostatics.submerged(R, eta[:3], t)
            self._res_val = restoring_from_buoyancy(V, r_B, R, self.weight)
            self._res_key = key
        return self._res_val

    def damped_velocity(self, eta: np.ndarray, nu: np.ndarray, v_c) -> np.ndarray:
        """nu, or nu_r = nu - nu_c with nu_c = [R^T v_c^n; 0] ("relative"); v_c^n (3,) [m/s] NED."""
        if not self.relative_damping or v_c is None:
            return nu
        nu_r = nu.copy()
        nu_r[:3] -= rotation_zyx(eta[3], eta[4], eta[5]).T @ np.asarray(v_c, float)
        return nu_r

    def forces(self, t: float, x: np.ndarray, v_c=None) -> dict:
        """Logged generalized forces on the hull (6,) each: restoring, radiation (-mu), damping."""
        nu_d = self.damped_velocity(x[:6], x[6:12], v_c)
        return {"restoring": self.restoring(t, x[:6]).copy(),
                "radiation": -self.radiation.force(x[18:]) * self.mask,
                "damping": -(self.D @ nu_d) * self.mask}

    # ---- dynamics --------------------------------------------------------------------------
    def derivatives(self, t: float, x: np.ndarray, tau_ext: np.ndarray, v_c=None) -> np.ndarray:
        """x' for state ``x`` at time ``t`` [s] with external force ``tau_ext`` (6,) and current
        velocity ``v_c`` (NED (3,) [m/s], used only with relative damping) held."""
        eta, nu, nu_avg, x_r = x[:6], x[6:12], x[12:18], x[18:]
        R = rotation_zyx(eta[3], eta[4], eta[5])
        T = euler_rate_matrix(eta[3], eta[4])
        nu_d = self.damped_velocity(eta, nu, v_c)
        f = (tau_ext + self.restoring(t, eta) - self.radiation.force(x_r)
             - self.D @ nu_d - coriolis_times_nu(self.M_RB, nu))
        dx = np.empty_like(x)
        dx[:3] = R @ nu[:3]
        dx[3:6] = T @ nu[3:]
        dx[6:12] = self.Minv @ f
        dnu = nu - nu_avg
        dx[12:18] = dnu / self.params.T_f
        dx[18:] = self.radiation.state_rate(x_r, dnu)
        if self.three_dof:
            dx[[2, 3, 4]] = 0.0
        return dx

    def stable_sub_steps(self, h: float) -> int:
        """Sub-steps the radiation poles need at communication step ``h`` (1 if none)."""
        return _stable_sub_steps(h, self.fastest_pole)

    def step(self, t: float, h: float, x: np.ndarray, tau_ext, n_sub: int | None = None, v_c=None):
        """State at ``t + h`` from ``x`` at ``t`` with ``tau_ext`` (and the NED current velocity
        ``v_c``, relative damping) held; n_sub equal sub-steps."""
        n = self.params.n_sub if n_sub is None else int(n_sub)
        n = max(n, self.stable_sub_steps(h))
        stepper = METHODS[self.params.method]
        tau = np.asarray(tau_ext, float)
        vc = None if v_c is None else np.asarray(v_c, float)
        dt = h / n
        f = lambda tt, xx: self.derivatives(tt, xx, tau, vc)  # noqa: E731
        for k in range(n):
            x = stepper(f, t + k * dt, x, dt)
        check_state(x)
        return x


def _stable_sub_steps(h: float, fastest_pole: float) -> int:
    """Fewest sub-steps keeping dt |lambda| <= 0.5 for the fastest memory pole (inside the
    stability regions of heun and rk4 also for lightly damped complex poles)."""
    return max(1, math.ceil(h * fastest_pole / 0.5 - 1e-12))


def check_state(x: np.ndarray) -> None:
    """Raise DivergenceError naming the first quantity out of range."""
    names = ("phi", "theta")
    for i, name in zip((3, 4), names):
        if not abs(x[i]) <= MAX_ANGLE:
            raise DivergenceError(f"{name} = {x[i]:.4g} rad exceeds 80 deg: the hull capsized or diverged")
    for i, name in enumerate(("u", "v", "w", "p", "q", "r")):
        lim = MAX_SPEED if i < 3 else MAX_RATE
        if not abs(x[6 + i]) <= lim:
            raise DivergenceError(f"{name} = {x[6 + i]:.4g} exceeds {lim:g}: the state diverged")
