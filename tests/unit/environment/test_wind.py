"""Isherwood wind loads (fmus/environment/isherwood.py, wind.py, flow.py).

References: the barge coefficients of docs/environment.md (computed there from MSS's
table, 3 decimals) and hand calculations of 0.5 rho_air V^2 A C.
"""
import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from fmus.common.params import ParameterError
from fmus.common.vessel import RHO_AIR
from fmus.environment.flow import relative_flow
from fmus.environment.isherwood import isherwood_table
from fmus.environment.wind import WindModel, WindParams

# docs/environment.md, barge (A_L 160, A_T 32, A_SS 0, S 103.2, C 50, M 0, L 100, B 20):
# gamma_deg: (C_X, C_Y, C_N), MSS sign convention (table side)
BARGE = {0: (-1.211, 0.0, 0.0), 30: (-1.080, 0.239, 0.044), 60: (-0.741, 0.587, -0.008),
         90: (-0.100, 0.581, 0.009), 120: (0.127, 0.477, -0.047), 150: (0.793, 0.251, -0.063),
         180: (1.022, 0.0, 0.0)}


def test_barge_table_matches_physics_data():
    cx, cy, cn = isherwood_table(100.0, 20.0, 160.0, 32.0, 0.0, 103.2, 50.0, 0)
    for deg, ref in BARGE.items():
        i = deg // 10
        # the reference is printed to 3 decimals: half a unit of the last digit
        assert_allclose((cx[i], cy[i], cn[i]), ref, rtol=0, atol=5e-4 + 1e-12, err_msg=f"{deg} deg")


def test_masts_and_superstructure_terms():
    base = isherwood_table(100.0, 20.0, 160.0, 32.0, 0.0, 103.2, 50.0, 0)
    more = isherwood_table(100.0, 20.0, 160.0, 32.0, 40.0, 103.2, 50.0, 2)
    # row 120 deg: A6 = -0.024 per mast group (C_X = -(... + A6 M)), B6 = 0.34 on A_SS/A_L
    assert_allclose(more[0][12] - base[0][12], 2 * 0.024, atol=1e-12)
    assert_allclose(more[1][12] - base[1][12], 0.34 * 40.0 / 160.0, atol=1e-12)


def test_signed_coefficients_fold_and_side():
    m = WindModel(WindParams())
    for deg in (30, 60, 90, 120, 150):
        g = math.radians(deg)
        cx_s, cy_s, cn_s = m.coefficients(g)     # wind from starboard
        cx_p, cy_p, cn_p = m.coefficients(-g)    # wind from port (mirror)
        ref = BARGE[deg]
        assert_allclose((cx_s, cy_s, cn_s), (ref[0], -ref[1], -ref[2]), atol=5e-4 + 1e-12)
        assert_allclose((cx_p, cy_p, cn_p), (cx_s, -cy_s, -cn_s), rtol=0, atol=1e-15)


def test_linear_interpolation_between_rows():
    m = WindModel(WindParams())
    lo, hi = np.array(m.coefficients(math.radians(-40))), np.array(m.coefficients(math.radians(-50)))
    assert_allclose(m.coefficients(math.radians(-45)), 0.5 * (lo + hi), rtol=1e-12)


def test_relative_angle_convention():
    # ship heading north at rest; wind blowing towards south = from ahead: gamma 0
    assert_allclose(relative_flow(10.0, math.pi, 0.0, 0.0, 0.0)[:2], (10.0, 0.0), atol=1e-12)
    # wind blowing towards west = from the east = from starboard: gamma +90 deg
    assert_allclose(relative_flow(10.0, -math.pi / 2, 0.0, 0.0, 0.0)[:2], (10.0, math.pi / 2), atol=1e-12)
    # following wind: from astern, gamma = +pi (never -pi)
    assert relative_flow(10.0, 0.0, 0.0, 0.0, 0.0)[1] == math.pi
    # calm air, ship at 4 m/s ahead: a 4 m/s head wind
    assert_allclose(relative_flow(0.0, 0.0, 0.3, 4.0, 0.0)[:2], (4.0, 0.0), atol=1e-12)


def q(V):
    return 0.5 * RHO_AIR * V**2


def test_head_wind_hand_calculation():
    X, Y, N = WindModel(WindParams(V_wind=30.0, beta_wind=math.pi)).loads(0.0, 0.0, 0.0)
    assert_allclose(X, q(30.0) * 32.0 * BARGE[0][0], rtol=5e-4)   # -21.4 kN, astern
    assert X < 0
    assert_allclose((Y, N), (0.0, 0.0), atol=1e-9)


def test_beam_wind_from_starboard_pushes_to_port():
    X, Y, N = WindModel(WindParams(V_wind=30.0, beta_wind=-math.pi / 2)).loads(0.0, 0.0, 0.0)
    assert Y < 0
    assert_allclose(Y, -q(30.0) * 160.0 * 0.581, rtol=1e-3)   # 3-digit reference
    assert_allclose(X, q(30.0) * 32.0 * -0.100, rtol=5e-3)
    assert_allclose(N, -q(30.0) * 160.0 * 100.0 * 0.009, rtol=0.06)  # 0.009: 1 significant digit


def test_wind_on_starboard_bow_turns_bow_to_port():
    # ship heading east (psi = pi/2); wind from 30 deg on the starboard bow (from 120 deg):
    # the wind comes from heading psi + 30 deg and blows towards psi + 30 deg + 180 deg
    psi = math.pi / 2
    X, Y, N = WindModel(WindParams(V_wind=20.0, beta_wind=psi + math.radians(210))).loads(psi, 0.0, 0.0)
    assert_allclose((X, Y, N), (q(20) * 32 * -1.080, -q(20) * 160 * 0.239, -q(20) * 160 * 100 * 0.044),
                    rtol=0.012)   # 3-digit references (0.044: 1.1 %)
    assert N < 0


def test_following_wind_pushes_ahead():
    X, _, _ = WindModel(WindParams()).loads(0.0, 2.5, 0.0)       # paper: 30 m/s following
    assert_allclose(X, q(27.5) * 32.0 * BARGE[180][0], rtol=5e-4)
    assert X > 0


def test_no_load_when_moving_with_the_wind():
    p = WindParams(V_wind=12.0, beta_wind=0.4)
    psi = 1.1
    u, v = 12.0 * math.cos(0.4 - psi), 12.0 * math.sin(0.4 - psi)
    assert_allclose(WindModel(p).loads(psi, u, v), (0.0, 0.0, 0.0), atol=1e-20)


def test_mirror_symmetry_port_starboard():
    m = WindModel(WindParams(V_wind=15.0, beta_wind=0.0))
    for psi in (0.2, 0.9, 1.7, 2.6):
        Xs, Ys, Ns = m.loads(psi, 1.0, 0.0)
        Xp, Yp, Np = m.loads(-psi, 1.0, 0.0)
        assert_allclose((Xp, Yp, Np), (Xs, -Ys, -Ns), rtol=1e-12, atol=1e-9)


@pytest.mark.parametrize("field, value", [
    ("V_wind", -1.0), ("beta_wind", float("nan")), ("A_L", 0.0), ("A_T", -1.0), ("A_SS", 200.0),
    ("L_oa", 0.0), ("B_oa", -2.0), ("n_masts", -1), ("n_masts", 1.5), ("C_centroid", 120.0),
])
def test_bad_wind_parameters(field, value):
    with pytest.raises(ParameterError) as err:
        WindParams(**{field: value})
    assert err.value.field == field
