"""FMU wrapper of the hull (class ``Hull``; docs/interfaces.md "hull"; docs/hull.md).

Thin: declares the variables, builds ``HullModel`` from the parameters at initialization, holds
the inputs over a step and copies the state out. Outputs are states, so no direct feedthrough.
"""
from __future__ import annotations

import math

import numpy as np

from fmus.common.fmi_slave import ShipSlave
from fmus.common.params import ParameterError, require_choice, require_nonnegative
from fmus.common.seastate import SeaStateParams
from fmus.hull.blockmesh import BlockMeshParams
from fmus.hull.model import HullModel
from fmus.hull.params import DAMPING_NAMES, HullParams, Z_G_DEFAULT, initial_state
from fmus.hull.radiation import load_hydro

AXES = ("X", "Y", "Z", "K", "M", "N")
STATES = ("x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r")
STATE_DOC = ("north position of o", "east position of o", "down position of o", "roll angle",
             "pitch angle", "yaw angle (heading)", "surge velocity", "sway velocity",
             "heave velocity", "roll rate", "pitch rate", "yaw rate")
STATE_UNIT = ("m", "m", "m", "rad", "rad", "rad", "m/s", "m/s", "m/s", "rad/s", "rad/s", "rad/s")
FORCE_UNIT = ("N", "N", "N", "N m", "N m", "N m")
SOURCES = {"env": "environment force (input)", "act": "actuator force (input)"}
#: current velocity over ground in NED (from the environment), used by relative damping
CURRENT_INPUTS = (("u_c_ned", "current velocity over ground, north component u_c^n"),
                  ("v_c_ned", "current velocity over ground, east component v_c^n"))
LOGGED = {"restoring": "restoring (buoyancy + weight) force", "radiation": "radiation memory force",
          "damping": "linear damping force"}


def _parameters():
    """(name, start, description) of every parameter; starts are the dataclass defaults."""
    d, s, mp = HullParams(), SeaStateParams(), BlockMeshParams()
    rows = [("mode", "6dof", "model: '6dof' or '3dof' (surge, sway, yaw) [-]")]
    rows += [(n + "_init", 0.0, f"initial {doc} [{u}]") for n, doc, u in zip(STATES, STATE_DOC, STATE_UNIT)]
    rows += [("Hs", s.Hs, "significant wave height [m]"),
             ("w0", s.w0, "modal wave frequency [rad/s]"),
             ("wave_seed", s.wave_seed, "seed of the sea-state draw [-]"),
             ("n_waves", s.n_waves, "number of wave components [-]"),
             ("dw", s.dw, "wave frequency bin width [rad/s]"),
             ("beta_wave", s.beta_wave, "direction waves travel towards, from north [rad]"),
             ("m", d.m, "mass [kg]"),
             ("x_G", d.x_G, "centre of gravity, body x from o [m]"),
             ("z_G", Z_G_DEFAULT, "centre of gravity, body z from o (down) [m]"),
             ("k_xx", d.k_xx, "roll radius of gyration about G [m]"),
             ("k_yy", d.k_yy, "pitch radius of gyration about G [m]"),
             ("k_zz", d.k_zz, "yaw radius of gyration about G [m]")]
    rows += [(n, b, f"linear damping coefficient {n} [1/s]") for n, b in zip(DAMPING_NAMES, d.damping)]
    rows += [("damping_velocity", d.damping_velocity,
              "damping acts on: 'ground' (D nu, paper) or 'relative' (D (nu - nu_c), inputs u_c_ned v_c_ned) [-]")]
    rows += [("draft", mp.draft, "design draft, keel to calm waterline at o [m]"),
             ("block_dx", mp.block_dx, "hydrostatic block length [m]"),
             ("block_dy", mp.block_dy, "hydrostatic block width [m]"),
             ("block_dz", mp.block_dz, "hydrostatic block height [m]"),
             ("grid_dx", d.grid_dx, "node spacing of the wave-elevation grid [m]"),
             ("T_f", d.T_f, "time constant of the moving average of nu [s]"),
             ("radiation", "auto", "radiation data: 'auto', 'database' (required) or 'none' [-]"),
             ("method", d.method, "integrator: 'heun' or 'rk4' [-]"),
             ("n_sub", d.n_sub, "internal sub-steps per step (if dt_sub = 0) [-]"),
             ("dt_sub", 0.0, "internal sub-step, 0: use n_sub [s]")]
    return rows


class Hull(ShipSlave):
    """Barge hull: 6-DOF (or 3-DOF) rigid body with nonlinear hydrostatics and radiation memory."""

    direct_feedthrough = False

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.declare_table("parameter", _parameters())
        for src, doc in SOURCES.items():
            for a, u in zip(AXES, FORCE_UNIT):
                self.declare(f"{a}_{src}", "input", 0.0, f"{doc} {a}, body axes about o [{u}]")
        for n, doc in CURRENT_INPUTS:
            self.declare(n, "input", 0.0, f"{doc} (damping_velocity = 'relative') [m/s]")
        for n, doc, u in zip(STATES, STATE_DOC, STATE_UNIT):
            self.declare(n, "output", 0.0, f"{doc} [{u}]")
        for src, doc in LOGGED.items():
            for a, u in zip(AXES, FORCE_UNIT):
                self.declare(f"{a}_{src}", "output", 0.0, f"{doc} {a}, body axes about o [{u}]")
        self.state = None
        self._t_out = None

    # ---- ShipSlave hooks ---------------------------------------------------------------------
    def setup_model(self):
        mesh = BlockMeshParams(block_dx=self.block_dx, block_dy=self.block_dy,
                               block_dz=self.block_dz, draft=self.draft)
        params = HullParams(mode=self.mode, m=self.m, x_G=self.x_G, z_G=self.z_G, k_xx=self.k_xx,
                            k_yy=self.k_yy, k_zz=self.k_zz,
                            damping=tuple(getattr(self, n) for n in DAMPING_NAMES),
                            damping_velocity=self.damping_velocity, T_f=self.T_f,
                            n_sub=self.n_sub, method=self.method, grid_dx=self.grid_dx, mesh=mesh)
        require_nonnegative("dt_sub", self.dt_sub, "s")
        sea = SeaStateParams(Hs=self.Hs, w0=self.w0, wave_seed=self.wave_seed,
                             n_waves=self.n_waves, dw=self.dw, beta_wave=self.beta_wave)
        require_choice("radiation", self.radiation, ("auto", "database", "none"))
        hydro = load_hydro(self.radiation)
        if hydro.source != "database":
            self.log(f"{self.instance_name}: radiation data: {hydro.source}")
        self.model = HullModel(params, sea, hydro)
        self.state = self.model.initial(initial_state([getattr(self, n + "_init") for n in STATES]))
        self._t_out = None

    def _n_sub(self, h: float) -> int:
        """Sub-steps for communication step ``h``; dt_sub > h is refused (first do_step)."""
        if self.dt_sub == 0.0:
            return self.model.params.n_sub
        if self.dt_sub > h * (1 + 1e-12):
            raise ParameterError("dt_sub", self.dt_sub, f"must be <= the communication step {h:g} [s]")
        return max(1, math.ceil(h / self.dt_sub - 1e-9))

    def _times(self, t: float, h: float):
        """(start, end) of the step as t0 + k h from the step counter (the master's t otherwise)."""
        k = self._step_index
        tk = self._t0 + k * h
        if abs(tk - t) <= 1e-9 * max(1.0, abs(t)):
            return tk, self._t0 + (k + 1) * h
        return t, t + h

    def advance(self, t: float, h: float):
        tau = np.array([getattr(self, f"{a}_{s}") for s in SOURCES for a in AXES]).reshape(2, 6).sum(0)
        t_start, self._t_out = self._times(t, h)
        self.state = self.model.step(t_start, h, self.state, tau, self._n_sub(h), self._current())

    def _current(self) -> np.ndarray:
        """v_c^n = (u_c_ned, v_c_ned, 0) [m/s]: the current over ground in NED."""
        return np.array([self.u_c_ned, self.v_c_ned, 0.0])

    def compute_outputs(self, t: float):
        t = self._t_out if self._t_out is not None else t
        x = self.state
        for i, n in enumerate(STATES):
            setattr(self, n, float(x[i]))
        for src, f in self.model.forces(t, x, self._current()).items():
            for a, v in zip(AXES, f):
                setattr(self, f"{a}_{src}", float(v))
