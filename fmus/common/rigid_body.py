"""Rigid-body mass and Coriolis matrices about the body origin o (paper eqs 1-2; Fossen 2011 eq. 3.44).

``M_RB nu' + C_RB(nu) nu = tau`` reproduces the six scalar equations of paper eqs 1-2
for a body with mass ``m`` [kg], centre of gravity ``r_G = (x_G, y_G, z_G)`` [m] in body axes
and inertia tensor ``I_o`` [kg m^2] about o. ``C_RB`` is the velocity-independent
parametrization of Fossen (2011) Thm 3.2, skew-symmetric so that ``nu . C_RB(nu) nu = 0``.
No FMI imports.
"""
from __future__ import annotations

import numpy as np

from fmus.common.kinematics import skew


def inertia_tensor(Ix: float, Iy: float, Iz: float, Ixy: float = 0.0, Ixz: float = 0.0,
                   Iyz: float = 0.0) -> np.ndarray:
    """Inertia tensor about o [kg m^2] with products of inertia I_xy = int xy dm (paper sign)."""
    return np.array([[Ix, -Ixy, -Ixz], [-Ixy, Iy, -Iyz], [-Ixz, -Iyz, Iz]])


def mass_matrix(m: float, r_G, I_o: np.ndarray) -> np.ndarray:
    """M_RB (6x6) [kg, kg m, kg m^2] about o."""
    S = skew(r_G)
    M = np.zeros((6, 6))
    M[:3, :3] = m * np.eye(3)
    M[:3, 3:] = -m * S
    M[3:, :3] = m * S
    M[3:, 3:] = I_o
    return M


def coriolis_matrix(M: np.ndarray, nu: np.ndarray) -> np.ndarray:
    """C(nu) (6x6) for a symmetric mass matrix M (rigid body or added mass), Fossen Thm 3.2."""
    nu1, nu2 = nu[:3], nu[3:]
    a = M[:3, :3] @ nu1 + M[:3, 3:] @ nu2
    b = M[3:, :3] @ nu1 + M[3:, 3:] @ nu2
    C = np.zeros((6, 6))
    C[:3, 3:] = -skew(a)
    C[3:, :3] = -skew(a)
    C[3:, 3:] = -skew(b)
    return C
