"""The controller FMU closing the loop on the built hull/environment/propulsion FMUs (orchestrator).

Paper section 4, Figures 8-11 (3-DOF plant) and 12-15 (6-DOF): from (1 m, 9 m, 0) the ship
converges within about 2 s, and the sway and yaw errors then stay within the boundary layers.
Our numbers (docs/controller.md): layers entered at 0.95 s (surge) and 2.45 s (sway; the rudder
stalls at low speed), |s_i| < 0.75 Phi_i afterwards.
"""
import numpy as np
import pytest

from orchestrator.results import read_csv
from orchestrator.runner import run

PHI = np.array([0.1, 0.1, 0.01])


def _run(wiring, tmp_path, formulation):
    res = run(f"ssp/{wiring}", out_dir=tmp_path, overrides={"controller.formulation": formulation})
    assert res.status == "ok", res.message
    return read_csv(res.csv)


def _check_tracking(d, t_conv=3.0):
    t = d["time"]
    after = t >= t_conv
    s = np.column_stack([d[f"controller.s_{i}"] for i in (1, 2, 3)])
    # inside the boundary layers after convergence (paper: steady errors from the layers only)
    assert np.all(np.abs(s[after]) <= PHI), np.abs(s[after]).max(axis=0) / PHI
    # position error within the paper's 0.1 m after convergence, below Phi/lambda = 0.05 m once
    # e has decayed with lambda = 2/s from there; heading error below Phi_3 = 0.01 rad throughout
    e = np.hypot(d["controller.e_x"], d["controller.e_y"])
    assert e[after].max() < 0.1
    assert e[t >= t_conv + 2.0].max() < 0.05
    assert np.abs(d["controller.e_psi"]).max() < 0.01
    # the controller's errors are the hull's NED errors
    np.testing.assert_allclose(d["controller.e_x"], d["hull.x"] - d["controller.x_d"], atol=1e-9)
    assert d["controller.x_d"][-1] == pytest.approx(250.0)


@pytest.mark.parametrize("formulation", ["ned", "paper"])
def test_track_3dof_converges_and_stays_in_layers(tmp_path, formulation):
    _check_tracking(_run("track_3dof.json", tmp_path, formulation))


@pytest.mark.slow
def test_track_6dof_ned_tracks_within_layers(tmp_path):
    _check_tracking(_run("track.json", tmp_path, "ned"))
