"""Desired trajectory: closed-form values, continuity, derivatives, parameter checks."""
import math

import numpy as np
import pytest

from fmus.common.params import ParameterError
from fmus.controller.trajectory import TrajectoryParams, along_track, desired

PAR = TrajectoryParams()


def test_paper_reading_x_at_100s_and_peak_speed():
    # X_d(100 s) = U (t_a/2 + t_h + t_d/2) = (10/3)(12.5 + 50 + 12.5) = 250 m exactly
    np.testing.assert_allclose(desired(PAR, 100.0).p, [250.0, 10.0, 0.0], atol=1e-12)
    speeds = [along_track(PAR, t)[1] for t in np.linspace(0, 100, 2001)]
    np.testing.assert_allclose(max(speeds), 10.0 / 3.0, rtol=1e-12)
    assert along_track(PAR, 0.0) == (0.0, 0.0, 0.0)
    assert PAR.length == pytest.approx(250.0, abs=1e-12)


@pytest.mark.parametrize("t_b", [25.0, 75.0, 100.0])
def test_continuity_at_phase_boundaries(t_b):
    eps = 1e-9
    lo, hi = np.array(along_track(PAR, t_b - eps)), np.array(along_track(PAR, t_b + eps))
    # s, s', s'' continuous (raised-cosine ramps): jumps only of order eps times the next derivative
    np.testing.assert_allclose(lo, hi, atol=1e-7)


def test_derivatives_match_finite_differences():
    ts = np.linspace(0.3, 110.0, 400)
    d = 1e-5
    for t in ts:
        s, sd, sdd = along_track(PAR, t)
        sp, sdp, _ = along_track(PAR, t + d)
        sm, sdm, _ = along_track(PAR, t - d)
        # central differences: error O(d^2 s''') ~ 1e-10, plus round-off ~ 1e-16 * 250 / 1e-5
        assert (sp - sm) / (2 * d) == pytest.approx(sd, abs=1e-6)
        assert (sdp - sdm) / (2 * d) == pytest.approx(sdd, abs=1e-6)


def test_holds_end_point_after_the_profile():
    np.testing.assert_allclose(desired(PAR, 150.0).p, desired(PAR, 100.0).p, atol=1e-12)
    np.testing.assert_allclose(desired(PAR, 150.0).p_dot, 0.0, atol=1e-12)


def test_line_direction_rotates_the_track():
    par = TrajectoryParams(x_start=5.0, y_line=-3.0, psi_line=math.pi / 2)
    d = desired(par, 50.0)
    s, sd, _ = along_track(par, 50.0)
    np.testing.assert_allclose(d.p, [5.0, -3.0 + s, math.pi / 2], atol=1e-9)
    np.testing.assert_allclose(d.p_dot, [0.0, sd, 0.0], atol=1e-12)
    np.testing.assert_allclose(d.nu, [sd, 0.0, 0.0], atol=1e-12)


@pytest.mark.parametrize("kw, field", [
    (dict(t_total=90.0), "t_total"),
    (dict(t_accel=-1.0, t_hold=76.0), "t_accel"),
    (dict(t_hold=-5.0), "t_hold"),
    (dict(u_peak=-1.0), "u_peak"),
    (dict(t_total=0.0, t_accel=0.0, t_hold=0.0, t_decel=0.0), "t_total"),
    (dict(y_line=float("nan")), "y_line"),
])
def test_bad_parameters_named(kw, field):
    with pytest.raises(ParameterError) as exc:
        TrajectoryParams(**kw)
    assert exc.value.field == field
    assert field in str(exc.value)
