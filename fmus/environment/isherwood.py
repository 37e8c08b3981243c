"""Isherwood (1972) wind-load regression coefficients C_X, C_Y, C_N (table of 10-degree rows).

Source of the numbers: Fossen's MSS toolbox, ``LIBRARY/environment/isherwood72.m``, which
cites R. M. Isherwood (1972), "Wind Resistance of
Merchant Ships", RINA Trans. 115, 327-338 (the paper's "Isherwood (1973)"). With the ship's
wind geometry (L_oa, B, A_L, A_T, A_SS, S, C, M)::

    C_X = -(A0 + A1 2A_L/L^2 + A2 2A_T/B^2 + A3 L/B + A4 S/L + A5 C/L + A6 M)
    C_Y =   B0 + B1 2A_L/L^2 + B2 2A_T/B^2 + B3 L/B + B4 S/L + B5 C/L + B6 A_SS/A_L
    C_N =   C0 + C1 2A_L/L^2 + C2 2A_T/B^2 + C3 L/B + C4 S/L + C5 C/L

at |gamma| = 0, 10, ..., 180 deg (0 = wind from ahead), linear in between. The minus sign on
C_X is MSS's (after Blendermann 1994): head wind gives a negative (astern) surge force. The
table values of C_Y and C_N are magnitudes for one side; :mod:`fmus.environment.wind` applies the
side (sign) convention. No FMI imports.
"""
from __future__ import annotations

import math

import numpy as np

#: rows at 0, 10, ..., 180 deg; columns A0..A6 (C_X)
_A = np.array([
    (2.152, -5, 0.243, -0.164, 0, 0, 0),  # 0
    (1.714, -3.33, 0.145, -0.121, 0, 0, 0),  # 10
    (1.818, -3.97, 0.211, -0.143, 0, 0, 0.033),  # 20
    (1.965, -4.81, 0.243, -0.154, 0, 0, 0.041),  # 30
    (2.333, -5.99, 0.247, -0.19, 0, 0, 0.042),  # 40
    (1.726, -6.54, 0.189, -0.173, 0.348, 0, 0.048),  # 50
    (0.913, -4.68, 0, -0.104, 0.482, 0, 0.052),  # 60
    (0.457, -2.88, 0, -0.068, 0.346, 0, 0.043),  # 70
    (0.341, -0.91, 0, -0.031, 0, 0, 0.032),  # 80
    (0.355, 0, 0, 0, -0.247, 0, 0.018),  # 90
    (0.601, 0, 0, 0, -0.372, 0, -0.02),  # 100
    (0.651, 1.29, 0, 0, -0.582, 0, -0.031),  # 110
    (0.564, 2.54, 0, 0, -0.748, 0, -0.024),  # 120
    (-0.142, 3.58, 0, 0.047, -0.7, 0, -0.028),  # 130
    (-0.677, 3.64, 0, 0.069, -0.529, 0, -0.032),  # 140
    (-0.723, 3.14, 0, 0.064, -0.475, 0, -0.032),  # 150
    (-2.148, 2.56, 0, 0.081, 0, 1.27, -0.027),  # 160
    (-2.707, 3.97, -0.175, 0.126, 0, 1.81, 0),  # 170
    (-2.529, 3.76, -0.174, 0.128, 0, 1.55, 0),  # 180
])

#: rows at 0, 10, ..., 180 deg; columns B0..B6 (C_Y)
_B = np.array([
    (0, 0, 0, 0, 0, 0, 0),  # 0
    (0.096, 0.22, 0, 0, 0, 0, 0),  # 10
    (0.176, 0.71, 0, 0, 0, 0, 0),  # 20
    (0.225, 1.38, 0, 0.023, 0, -0.29, 0),  # 30
    (0.329, 1.82, 0, 0.043, 0, -0.59, 0),  # 40
    (1.164, 1.26, 0.121, 0, -0.242, -0.95, 0),  # 50
    (1.163, 0.96, 0.101, 0, -0.177, -0.88, 0),  # 60
    (0.916, 0.53, 0.069, 0, 0, -0.65, 0),  # 70
    (0.844, 0.55, 0.082, 0, 0, -0.54, 0),  # 80
    (0.889, 0, 0.138, 0, 0, -0.66, 0),  # 90
    (0.799, 0, 0.155, 0, 0, -0.55, 0),  # 100
    (0.797, 0, 0.151, 0, 0, -0.55, 0),  # 110
    (0.996, 0, 0.184, 0, -0.212, -0.66, 0.34),  # 120
    (1.014, 0, 0.191, 0, -0.28, -0.69, 0.44),  # 130
    (0.784, 0, 0.166, 0, -0.209, -0.53, 0.38),  # 140
    (0.536, 0, 0.176, -0.029, -0.163, 0, 0.27),  # 150
    (0.251, 0, 0.106, -0.022, 0, 0, 0),  # 160
    (0.125, 0, 0.046, -0.012, 0, 0, 0),  # 170
    (0, 0, 0, 0, 0, 0, 0),  # 180
])

#: rows at 0, 10, ..., 180 deg; columns C0..C5 (C_N)
_C = np.array([
    (0, 0, 0, 0, 0, 0),  # 0
    (0.0596, 0.061, 0, 0, 0, -0.074),  # 10
    (0.1106, 0.204, 0, 0, 0, -0.17),  # 20
    (0.2258, 0.245, 0, 0, 0, -0.38),  # 30
    (0.2017, 0.457, 0, 0.0067, 0, -0.472),  # 40
    (0.1759, 0.573, 0, 0.0118, 0, -0.523),  # 50
    (0.1925, 0.48, 0, 0.0115, 0, -0.546),  # 60
    (0.2133, 0.315, 0, 0.0081, 0, -0.526),  # 70
    (0.1827, 0.254, 0, 0.0053, 0, -0.443),  # 80
    (0.2627, 0, 0, 0, 0, -0.508),  # 90
    (0.2102, 0, -0.0195, 0, 0.0335, -0.492),  # 100
    (0.1567, 0, -0.0258, 0, 0.0497, -0.457),  # 110
    (0.0801, 0, -0.0311, 0, 0.074, -0.396),  # 120
    (-0.0189, 0, -0.0488, 0.0101, 0.1128, -0.42),  # 130
    (0.0256, 0, -0.0422, 0.01, 0.0889, -0.463),  # 140
    (0.0552, 0, -0.0381, 0.0109, 0.0689, -0.476),  # 150
    (0.0881, 0, -0.0306, 0.0091, 0.0366, -0.415),  # 160
    (0.0851, 0, -0.0122, 0.0025, 0, -0.22),  # 170
    (0, 0, 0, 0, 0, 0),  # 180
])

ANGLE_STEP = math.radians(10.0)   #: spacing of the table rows [rad]


def isherwood_table(L, B, A_L, A_T, A_SS, S, C, M):
    """Coefficient tables (C_X, C_Y, C_N), each (19,), at |gamma| = 0..180 deg [-].

    L, B [m]: length overall and beam; A_L, A_T, A_SS [m^2]: lateral, transverse and
    superstructure-lateral projected areas; S [m]: perimeter of the lateral projection without
    the waterline; C [m]: bow to centroid of A_L; M [-]: number of mast groups.
    """
    terms = np.array([1.0, 2.0 * A_L / L**2, 2.0 * A_T / B**2, L / B, S / L, C / L])
    cx = -(_A[:, :6] @ terms + _A[:, 6] * M)
    cy = _B[:, :6] @ terms + _B[:, 6] * (A_SS / A_L)
    cn = _C @ terms
    return cx, cy, cn


def interpolate_row(table, abs_gamma: float) -> float:
    """Linear interpolation of a (19,) table at ``abs_gamma`` in [0, pi] [rad] (scalar, fast)."""
    pos = abs_gamma / ANGLE_STEP
    i = min(int(pos), 17)
    f = pos - i
    return float(table[i] + f * (table[i + 1] - table[i]))
