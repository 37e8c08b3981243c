"""Euler-angle kinematics, zyx convention (Fossen 2011, ch. 2; docs/interfaces.md).

``eta = (x, y, z, phi, theta, psi)`` in NED, ``nu = (u, v, w, p, q, r)`` in body axes; the
rotation ``R = Rz(psi) Ry(theta) Rx(phi)`` maps body vectors to NED, ``eta' = J(eta) nu``.
No FMI imports.
"""
from __future__ import annotations

import numpy as np


def rotation_zyx(phi: float, theta: float, psi: float) -> np.ndarray:
    """Body-to-NED rotation matrix R(Theta) (3x3, dimensionless); angles in [rad]."""
    cphi, sphi = np.cos(phi), np.sin(phi)
    cth, sth = np.cos(theta), np.sin(theta)
    cpsi, spsi = np.cos(psi), np.sin(psi)
    return np.array([
        [cpsi * cth, -spsi * cphi + cpsi * sth * sphi, spsi * sphi + cpsi * cphi * sth],
        [spsi * cth, cpsi * cphi + sphi * sth * spsi, -cpsi * sphi + sth * spsi * cphi],
        [-sth, cth * sphi, cth * cphi],
    ])


def euler_rate_matrix(phi: float, theta: float) -> np.ndarray:
    """T(Theta) with (phi', theta', psi') = T (p, q, r); singular at theta = +-pi/2."""
    cphi, sphi = np.cos(phi), np.sin(phi)
    cth, tth = np.cos(theta), np.tan(theta)
    return np.array([
        [1.0, sphi * tth, cphi * tth],
        [0.0, cphi, -sphi],
        [0.0, sphi / cth, cphi / cth],
    ])


def eta_dot(eta: np.ndarray, nu: np.ndarray) -> np.ndarray:
    """Pose rate eta' = J(eta) nu (6,) [m/s, rad/s]."""
    R = rotation_zyx(eta[3], eta[4], eta[5])
    T = euler_rate_matrix(eta[3], eta[4])
    return np.concatenate([R @ nu[:3], T @ nu[3:]])


def skew(a) -> np.ndarray:
    """Skew-symmetric matrix S(a) with S(a) b = a x b."""
    return np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])


def wrap_angle(a):
    """Wrap an angle [rad] to (-pi, pi]."""
    return np.pi - np.mod(np.pi - np.asarray(a, dtype=float), 2.0 * np.pi)
