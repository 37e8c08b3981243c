"""Four-quadrant open-water data of the Wageningen B4-70 propeller, P/D = 1.0 (paper eq 16).

The thrust and torque coefficients are the 21-term Fourier series in the hydrodynamic pitch
angle beta (docs/propulsion.md section 1; coefficients from NTNU-MCS/MarPowSim
``thrusterInit.m``, after Smogeli 2006, originally Roddy, Hess & Faller 2006 / van Lammeren 1969):

    C_T*(beta) = sum_k A_T(k) cos(k beta) + B_T(k) sin(k beta),   k = 0..20
    C_Q*(beta) = sum_k A_Q(k) cos(k beta) + B_Q(k) sin(k beta)

with ``beta = atan2(V_a, 0.7 omega R)`` [rad] (omega the shaft speed [rad/s]) and
``C_T* = T / (0.5 rho V_r^2 (pi/4) D^2)``, ``C_Q* = Q / (0.5 rho V_r^2 (pi/4) D^3)``.
Quadrants: Q1 0..90 deg (ahead), Q2 90..180 deg (V_a > 0, astern rotation),
Q3 -180..-90 deg (astern), Q4 -90..0 deg (V_a < 0, ahead rotation).

Each series is evaluated as Re(P(z)) with z = exp(i beta) and complex coefficients
c_k = A(k) - i B(k), by Horner's rule (one complex product per term, both series in one loop),
which is about 5x faster per scalar call than numpy on 21-element arrays.
No FMI imports.
"""
from __future__ import annotations

import cmath

import numpy as np

# k, A_T, B_T, A_Q, B_Q   (MarPowSim thrusterInit.m, B4-70, P/D = 1.0)
_TABLE = np.array([
    [0, 2.5350E-02, 0.0000E+00, 2.4645E-03, 0.0000E+00],
    [1, 1.7820E-01, -7.4777E-01, 2.6718E-02, -1.1081E-01],
    [2, 1.4674E-02, -1.3822E-02, 1.6056E-03, 1.5909E-04],
    [3, 2.8054E-02, 1.0077E-01, 6.5822E-03, 1.6455E-02],
    [4, -1.6328E-02, -1.1318E-02, -2.2497E-03, -2.0601E-03],
    [5, -5.3041E-02, 4.7186E-02, -7.8062E-03, 8.5343E-03],
    [6, 6.0605E-04, 1.0666E-02, 2.4126E-04, 8.7856E-04],
    [7, 3.6823E-02, -9.0239E-03, 6.1475E-03, -3.1327E-03],
    [8, -2.5429E-03, -7.8452E-03, -1.6065E-03, -9.6650E-04],
    [9, -1.7680E-02, 2.3941E-02, -3.3291E-03, 4.3190E-03],
    [10, 2.7331E-03, 8.0787E-03, 1.2311E-03, 1.2453E-03],
    [11, 2.1436E-02, -1.4942E-04, 3.1123E-03, 9.5986E-05],
    [12, -2.4782E-03, -3.1925E-03, -1.2559E-03, -7.9986E-04],
    [13, 1.2317E-03, 9.2620E-03, 1.3948E-03, 1.5073E-03],
    [14, 5.0980E-03, 1.5527E-03, 8.8397E-04, 2.4595E-04],
    [15, 7.8076E-03, -6.5683E-03, 5.0358E-05, -1.6918E-03],
    [16, -3.7816E-03, -6.1655E-04, -7.9990E-04, 5.1603E-04],
    [17, 3.5353E-03, 5.1033E-03, 1.3345E-03, 1.1504E-03],
    [18, 5.3014E-03, -6.0263E-04, 1.1928E-03, -4.7976E-04],
    [19, 2.1940E-03, -8.2244E-03, -1.3556E-04, -1.4566E-03],
    [20, -2.8306E-03, -6.3789E-04, -7.0825E-04, 2.3280E-04],
])
A_T, B_T, A_Q, B_Q = (_TABLE[:, j].copy() for j in range(1, 5))
N_HARMONICS = len(A_T) - 1

# Horner coefficients, highest power first: Re(sum c_k z^k) = sum A cos + B sin
_CT_DESC = [complex(a, -b) for a, b in zip(A_T[::-1], B_T[::-1])]
_CQ_DESC = [complex(a, -b) for a, b in zip(A_Q[::-1], B_Q[::-1])]
_PAIRS = list(zip(_CT_DESC, _CQ_DESC))


def ct_cq(beta: float) -> tuple[float, float]:
    """(C_T*, C_Q*) [-] at the hydrodynamic pitch angle ``beta`` [rad] (scalar, fast)."""
    z = cmath.exp(1j * beta)
    pt = 0j
    pq = 0j
    for ct, cq in _PAIRS:
        pt = pt * z + ct
        pq = pq * z + cq
    return pt.real, pq.real


# derivative series: d/dbeta Re(sum c_k z^k) = Re(sum (i k c_k) z^k), same Horner loop
_CT_D = list(zip(_CT_DESC, [1j * k * c for k, c in zip(range(N_HARMONICS, -1, -1), _CT_DESC)]))
_CQ_D = list(zip(_CQ_DESC, [1j * k * c for k, c in zip(range(N_HARMONICS, -1, -1), _CQ_DESC)]))


def _series_deriv(beta: float, pairs) -> tuple[float, float]:
    z = cmath.exp(1j * beta)
    p = dp = 0j
    for c, dc in pairs:
        p = p * z + c
        dp = dp * z + dc
    return p.real, dp.real


def ct_deriv(beta: float) -> tuple[float, float]:
    """(C_T*, dC_T*/dbeta [1/rad]) at ``beta`` [rad] (scalar)."""
    return _series_deriv(beta, _CT_D)


def cq_deriv(beta: float) -> tuple[float, float]:
    """(C_Q*, dC_Q*/dbeta [1/rad]) at ``beta`` [rad] (scalar)."""
    return _series_deriv(beta, _CQ_D)


def ct_cq_array(beta) -> tuple[np.ndarray, np.ndarray]:
    """Vectorized (C_T*, C_Q*) [-] for an array of ``beta`` [rad]."""
    b = np.asarray(beta, dtype=float)[..., None]
    k = np.arange(N_HARMONICS + 1)
    c, s = np.cos(k * b), np.sin(k * b)
    return c @ A_T + s @ B_T, c @ A_Q + s @ B_Q


def kt_kq_from_star(ct_star: float, cq_star: float, J: float) -> tuple[float, float]:
    """First-quadrant K_T, K_Q [-] from C_T*, C_Q* at advance ratio J = V_a/(n D), n in rev/s.

    C_T* = 8 K_T / (pi (J^2 + 0.7^2 pi^2)), same for C_Q*: from C_T* = T / (0.5 rho V_r^2 (pi/4) D^2),
    K_T = T / (rho n^2 D^4) and V_r^2 = V_a^2 + (0.7 pi n D)^2 = (J^2 + 0.7^2 pi^2) n^2 D^2.
    """
    f = np.pi * (J * J + 0.49 * np.pi ** 2) / 8.0
    return ct_star * f, cq_star * f
