"""Current loads (fmus/environment/current.py): OCIMF form with the public substitute.

Hand references: q = 0.5 rho V^2 L T with rho 1025, L 100 m, T 4.8 m (q = 246 000 N at 1 m/s);
C_Xc0 = 0.014, C_Yc90 = 0.644, C_Nc_munk = 0.20 (docs/environment.md).
"""
import math

import pytest
from numpy.testing import assert_allclose

from fmus.common.params import ParameterError
from fmus.environment.current import CurrentModel, CurrentParams, current_coefficients
from fmus.environment.flow import relative_flow

Q1 = 0.5 * 1025.0 * 100.0 * 4.8    # [N] at 1 m/s


def test_beam_current_pushes_ship_downstream():
    # current flowing towards east (from port for a ship heading north): pushed to starboard
    X, Y, N = CurrentModel(CurrentParams(V_current=1.0, beta_current=math.pi / 2)).loads(0.0, 0.0, 0.0)
    assert_allclose(Y, Q1 * 0.644, rtol=1e-12)
    assert_allclose((X, N), (0.0, 0.0), atol=1e-6)
    # the same current seen by a ship heading south: from starboard, pushed to port (Y < 0)
    X, Y, N = CurrentModel(CurrentParams(V_current=1.0, beta_current=math.pi / 2)).loads(math.pi, 0.0, 0.0)
    assert_allclose(Y, -Q1 * 0.644, rtol=1e-12)


def test_head_and_following_current_friction():
    m = CurrentModel(CurrentParams(V_current=1.0, beta_current=math.pi))   # head current
    X, Y, N = m.loads(0.0, 0.0, 0.0)
    assert_allclose(X, -Q1 * 0.014, rtol=1e-12)
    assert_allclose((Y, N), (0.0, 0.0), atol=1e-9)
    # paper: 1 m/s following, ship at 2.5 m/s: relative flow 1.5 m/s from ahead
    X, _, _ = CurrentModel(CurrentParams()).loads(0.0, 2.5, 0.0)
    assert_allclose(X, -Q1 * 0.014 * 1.5**2, rtol=1e-12)


def test_munk_moment_is_destabilizing():
    # no current; ship moving ahead at 2 m/s drifting to starboard at 0.2 m/s: bow to port (N < 0)
    X, Y, N = CurrentModel(CurrentParams(V_current=0.0)).loads(0.0, 2.0, 0.2)
    assert_allclose(N, -Q1 * 100.0 * 0.20 * 2.0 * 0.2, rtol=1e-12)
    assert N < 0
    assert_allclose(Y, -Q1 * 0.644 * 0.2**2, rtol=1e-12)   # sway drag opposes the drift
    assert_allclose(X, -Q1 * 0.014 * 2.0**2, rtol=1e-12)


def test_coefficient_form_equals_component_form():
    p = CurrentParams(V_current=0.8, beta_current=0.3)
    m = CurrentModel(p)
    for psi, u, v in [(0.0, 0.0, 0.0), (0.4, 1.3, -0.2), (2.1, -0.6, 0.5), (-2.9, 3.0, 0.1)]:
        V, gamma, _, _ = relative_flow(p.V_current, p.beta_current, psi, u, v)
        cx, cy, cn = current_coefficients(gamma, p)
        q = 0.5 * p.rho * V**2 * p.L * p.T
        assert_allclose(m.loads(psi, u, v), (q * cx, q * cy, q * p.L * cn), rtol=1e-12, atol=1e-6)


def test_coefficient_shapes():
    p = CurrentParams()
    g45 = math.radians(45)
    assert_allclose(current_coefficients(0.0, p), (-0.014, 0.0, 0.0), atol=1e-15)
    assert_allclose(current_coefficients(math.pi / 2, p), (0.0, -0.644, 0.0), atol=1e-15)
    assert_allclose(current_coefficients(g45, p), (-0.007, -0.322, -0.10), rtol=1e-12)


def test_no_load_when_moving_with_the_current():
    p = CurrentParams(V_current=1.0, beta_current=0.7)
    psi = -0.4
    u, v = math.cos(0.7 - psi), math.sin(0.7 - psi)
    assert_allclose(CurrentModel(p).loads(psi, u, v), (0.0, 0.0, 0.0), atol=1e-20)


def test_mirror_symmetry_port_starboard():
    m = CurrentModel(CurrentParams(V_current=1.0, beta_current=0.0))
    for psi in (0.3, 1.2, 2.5):
        Xs, Ys, Ns = m.loads(psi, 1.5, 0.0)
        Xp, Yp, Np = m.loads(-psi, 1.5, 0.0)
        assert_allclose((Xp, Yp, Np), (Xs, -Ys, -Ns), rtol=1e-12, atol=1e-9)


def test_munk_default_matches_low_frequency_added_mass():
    # docs/hydrodb.md: A22(0) ~ 5.87e6 kg, A11(0) ~ 0.94e6 kg (Capytaine, 3 digits)
    c = (5.87e6 - 0.94e6) / (Q1 * 100.0)
    assert_allclose(CurrentParams().C_Nc_munk, c, rtol=0.01)


@pytest.mark.parametrize("field, value", [
    ("V_current", -0.1), ("beta_current", float("nan")), ("C_Xc0", -0.01), ("C_Yc90", -1.0),
    ("T", 0.0), ("L", -1.0), ("C_Nc_munk", float("inf")),
])
def test_bad_current_parameters(field, value):
    with pytest.raises(ParameterError) as err:
        CurrentParams(**{field: value})
    assert err.value.field == field
