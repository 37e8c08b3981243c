"""Hull parameters and mass properties (docs/hull.md "Mass properties").

Choices where the paper is silent (all documented in docs/hull.md):

* m = rho L B T = 9.84e6 kg (the box's displacement), so the calm-water equilibrium is the design
  draft 4.8 m with zero heel and trim.
* KG = 3.4267 m above the keel, i.e. ``z_G = T - KG = 1.3733 m`` (z down): the value for which the
  *exact* (polygon-clipping) GZ curve of the 100 x 20 x 6.4 m box has the paper's range of
  stability 84.3 deg (``gz.calibrate_kg``). GM_T = 5.92 m, GZ_max = 1.565 m at 29 deg.
* Radii of gyration about G: k_xx = 0.35 B = 7 m, k_yy = k_zz = 0.25 L = 25 m (usual ship values;
  a homogeneous box would give 6.06 m and 28.9 m). Inertia about o by the parallel-axis theorem;
  no products of inertia (port-starboard symmetry, x_G = 0).
* Linear damping D = diag(m b_u, m b_v, m b_w, I_x b_p, I_y b_q, I_z b_r) with the paper's
  (1, 1, 3, 8, 8, 8) 1/s; I_x, I_y, I_z are the inertias about o. ``damping_velocity`` says what
  it acts on: "ground" (default, the paper's D nu) or "relative" (Fossen 2011, eq. 10.1: D nu_r,
  nu_r = nu - nu_c, nu_c = [R(Theta)^T v_c^n; 0] the current velocity in body axes).
No FMI imports.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from fmus.common import vessel
from fmus.common.params import (ParameterError, require_choice, require_finite, require_int,
                                require_nonnegative, require_positive, require_range)
from fmus.common.rigid_body import inertia_tensor, mass_matrix
from fmus.hull.blockmesh import BlockMeshParams

KG_DEFAULT = 3.4267069681353757          #: [m] above keel, from gz.calibrate_kg(84.3)
Z_G_DEFAULT = vessel.DRAFT - KG_DEFAULT  #: [m] body z of G (below o)
MODES = ("6dof", "3dof")
DOF3 = (0, 1, 5)                         #: surge, sway, yaw: the reduced-order model's DOFs
DAMPING_NAMES = ("b_u", "b_v", "b_w", "b_p", "b_q", "b_r")
DAMPING_VELOCITIES = ("ground", "relative")


@dataclass(frozen=True)
class HullParams:
    """Everything of the hull model except the sea state and the hydrodynamic coefficients."""

    mode: str = "6dof"                   #: "6dof" or "3dof" (surge, sway, yaw only)
    m: float = vessel.DISPLACEMENT       #: mass [kg]
    x_G: float = 0.0                     #: centre of gravity, body x [m]
    z_G: float = Z_G_DEFAULT             #: centre of gravity, body z (down) [m]
    k_xx: float = 0.35 * vessel.BEAM     #: roll radius of gyration about G [m]
    k_yy: float = 0.25 * vessel.LPP      #: pitch radius of gyration about G [m]
    k_zz: float = 0.25 * vessel.LPP      #: yaw radius of gyration about G [m]
    damping: tuple = (1.0, 1.0, 3.0, 8.0, 8.0, 8.0)   #: (b_u, ..., b_r) [1/s]
    damping_velocity: str = "ground"     #: D acts on nu ("ground") or on nu - nu_c ("relative")
    T_f: float = 20.0                    #: time constant of the moving average of nu [s]
    n_sub: int = 1                       #: internal sub-steps per communication step [-]
    method: str = "heun"                 #: "heun" or "rk4" (convergence study: docs/hull.md)
    grid_dx: float = 0.5                 #: node spacing of the wave-elevation grid [m]
    mesh: BlockMeshParams = field(default_factory=BlockMeshParams)

    def __post_init__(self):
        require_choice("mode", self.mode, MODES)
        require_positive("m", self.m, "kg")
        require_range("x_G", self.x_G, -self.mesh.length / 2, self.mesh.length / 2, unit="m")
        require_range("z_G", self.z_G, self.mesh.draft - self.mesh.depth, self.mesh.draft, unit="m")
        for name in ("k_xx", "k_yy", "k_zz"):
            require_positive(name, getattr(self, name), "m")
        if len(self.damping) != 6:
            raise ParameterError("damping", self.damping, "must have 6 entries (b_u..b_r) [1/s]")
        for name, b in zip(DAMPING_NAMES, self.damping):
            require_nonnegative(name, b, "1/s")
        require_choice("damping_velocity", self.damping_velocity, DAMPING_VELOCITIES)
        require_positive("T_f", self.T_f, "s")
        require_int("n_sub", self.n_sub, lo=1, hi=1000)
        require_choice("method", self.method, ("rk4", "heun"))
        require_range("grid_dx", self.grid_dx, 0.0, 5.0, lo_open=True, unit="m")

    @property
    def r_G(self) -> np.ndarray:
        return np.array([self.x_G, 0.0, self.z_G])

    def inertia_about_o(self) -> np.ndarray:
        """Inertia tensor about o [kg m^2]: m k^2 about G plus the parallel-axis terms."""
        m, x, z = self.m, self.x_G, self.z_G
        Ix = m * (self.k_xx**2 + z**2)
        Iy = m * (self.k_yy**2 + x**2 + z**2)
        Iz = m * (self.k_zz**2 + x**2)
        return inertia_tensor(Ix, Iy, Iz, Ixz=m * x * z)

    def mass_matrix(self) -> np.ndarray:
        """M_RB (6x6) about o (paper eqs 1-2)."""
        return mass_matrix(self.m, self.r_G, self.inertia_about_o())

    def damping_matrix(self) -> np.ndarray:
        """D = diag(m b_u, m b_v, m b_w, I_x b_p, I_y b_q, I_z b_r) [SI]."""
        I = np.diag(self.inertia_about_o())
        scale = np.array([self.m, self.m, self.m, I[0], I[1], I[2]])
        return np.diag(scale * np.asarray(self.damping, float))


def initial_state(values) -> np.ndarray:
    """Validated initial (eta, nu) (12,) from the 12 values x_init..r_init [m, rad, m/s, rad/s]."""
    names = ("x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r")
    out = np.array([require_finite(n + "_init", v) for n, v in zip(names, values)])
    for i in (3, 4):
        require_range(names[i] + "_init", out[i], -np.radians(80), np.radians(80), unit="rad")
    return out
