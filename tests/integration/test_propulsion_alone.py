"""ssp/propulsion_alone.json: the propulsion FMU alone driven by signals, against the physics.

Every output row at t_k+1 must equal PropulsionModel.evaluate of the signal values at t_k (the
master holds inputs over a step) at the bench's fixed inflow u = 4 m/s; row 0 is the initial
output from the signals at t = 0.
"""
import json
import math
from pathlib import Path

import numpy as np
from numpy.testing import assert_allclose

from fmus.propulsion.actuators import Commands, PropulsionModel, PropulsionParams
from orchestrator.core.results import read_csv
from orchestrator.session.runner import run

REPO = Path(__file__).resolve().parents[2]


def test_propulsion_bench_file_equals_the_model_called_directly(tmp_path):
    res = run(REPO / "ssp" / "propulsion_alone.json", out_dir=tmp_path)
    assert res.status == "ok", res.message
    d = read_csv(res.csv)
    t = d["time"]
    # the signals by hand: the inline thrust table and the CSV sweep (degrees)
    thrust = np.interp(t, [0.0, 50.0, 170.0, 171.0], [0.0, 5e7, 5e7, -5e7])
    delta = np.radians(np.interp(t, [0, 60, 100, 140, 160], [0, 0, -35, 35, 0]))
    model = PropulsionModel(PropulsionParams(mode="open_loop"))
    held = np.r_[0, np.arange(len(t) - 1)]          # row k shows the inputs of t_(k-1)
    expect = [model.evaluate(Commands(thrust[j], 0.0, 0.0, delta[j]), 4.0, 0.0, 0.0) for j in held]
    assert_allclose(d["propulsion.F_deliv"], [e.F_deliv for e in expect], rtol=1e-12, atol=1e-6)
    assert_allclose(d["propulsion.n_pr"], [e.n_pr for e in expect], rtol=1e-12)
    assert_allclose(d["propulsion.N_act"], [e.tau[5] for e in expect], rtol=1e-12, atol=1e-6)
    assert_allclose(d["propulsion.delta"], [e.delta for e in expect], rtol=1e-12, atol=1e-15)
    # the bench covers what it claims: full ahead, the rudder beyond stall both ways, astern
    assert d["propulsion.sat_stall"].any() and d["propulsion.F_deliv"].min() < -3e7
    assert math.isclose(np.degrees(d["propulsion.delta_cmd"]).min(), -35.0, abs_tol=1e-9)
    assert json.loads(res.run_json.read_text())["events"] == []
