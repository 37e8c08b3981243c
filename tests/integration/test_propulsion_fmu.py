"""The built propulsion FMU through fmpy: validation, units, simulate_fmu alone, bad input."""
import math
import zipfile
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from numpy.testing import assert_allclose

fmpy = pytest.importorskip("fmpy")
from fmpy import read_model_description, simulate_fmu  # noqa: E402
from fmpy.fmi2 import FMU2Slave  # noqa: E402
from fmpy.validation import validate_fmu  # noqa: E402

from fmus.propulsion.actuators import Commands, PropulsionModel, PropulsionParams  # noqa: E402
from orchestrator.fmubuild.build import ensure_built  # noqa: E402

INPUTS = ("F_th_cmd", "F_sway_cmd", "f_L_cmd", "delta_cmd", "u", "v", "r")
LOADS = ("X_act", "Y_act", "Z_act", "K_act", "M_act", "N_act")
FLAGS = ("sat_speed", "sat_torque", "sat_stall", "sat_thruster")


@pytest.fixture(scope="module")
def fmu():
    return str(ensure_built("propulsion"))


def test_fmpy_validate_is_clean(fmu):
    assert validate_fmu(fmu) == []


def test_model_description(fmu):
    md = read_model_description(fmu)
    v = {sv.name: sv for sv in md.modelVariables}
    assert md.coSimulation.modelIdentifier == "Propulsion"
    assert all(v[n].causality == "input" for n in INPUTS)
    for n in LOADS + ("n_pr", "T_pr", "F_deliv", "f_L", "f_D", "F_sway", "delta") + FLAGS:
        assert v[n].causality == "output"
    assert all(v[n].type == "Boolean" for n in FLAGS)
    assert v["mode"].type == "String" and v["mode"].start == "closed_loop"
    assert all(sv.description and sv.description.rstrip().endswith("]") for sv in md.modelVariables)
    assert v["T_pr"].unit == "N m" and v["n_pr"].unit == "rad/s"
    root = ET.fromstring(zipfile.ZipFile(fmu).read("modelDescription.xml"))
    unknowns = root.findall("./ModelStructure/Outputs/Unknown")
    index = {sv.get("name"): str(i) for i, sv in enumerate(root.iter("ScalarVariable"), start=1)}
    deps = {next(n for n, i in index.items() if i == u.get("index")): set(u.get("dependencies").split())
            for u in unknowns}                                   # measured at build time
    assert {index["F_th_cmd"], index["u"]} <= deps["X_act"] and deps["Z_act"] == set()
    assert deps["F_sway"] == {index["F_sway_cmd"]}


def test_simulate_fmu_alone_with_default_inputs(fmu):
    res = simulate_fmu(fmu, stop_time=2.0, output_interval=0.5,
                       output=list(LOADS) + ["n_pr", "F_deliv"] + list(FLAGS))
    assert_allclose(res["time"][-1], 2.0)
    for n in LOADS + ("n_pr", "F_deliv"):
        assert np.all(res[n] == 0.0)      # zero commands at rest: no load at all
    assert not any(np.any(res[n]) for n in FLAGS)


def test_simulate_open_loop_matches_physics(fmu):
    start = {"mode": "open_loop", "F_th_cmd": 5e7, "delta_cmd": math.radians(25.0),
             "u": 4.0, "v": -0.5, "r": 0.02}
    res = simulate_fmu(fmu, stop_time=1.0, output_interval=0.5, start_values=start,
                       output=list(LOADS) + ["T_pr", "sat_torque", "sat_stall"])
    ref = PropulsionModel(PropulsionParams(mode="open_loop")).evaluate(
        Commands(5e7, 0.0, 0.0, math.radians(25.0)), 4.0, -0.5, 0.02)
    for name, val in zip(LOADS, ref.tau):
        assert_allclose(res[name], val, rtol=1e-14)     # same code, same floats
    assert np.all(res["sat_torque"]) and np.all(res["sat_stall"])


def _errors(fmu, start_values, stop_time=1.0):
    """Run simulate_fmu expecting an FMI error; return the logged error messages."""
    from fmpy.fmi1 import FMICallException
    msgs = []
    with pytest.raises(FMICallException):
        simulate_fmu(fmu, stop_time=stop_time, output_interval=0.5, start_values=start_values,
                     debug_logging=True, logger=lambda *a: msgs.append(a))
    return [m[-1].decode() for m in msgs if m[2] >= 3]     # status error / fatal


@pytest.mark.parametrize("name,value", [("D_pr", -1.0), ("n_max", 0.0), ("T_max", -2.0),
                                        ("A_rud", 0.0), ("mode", "autopilot")])
def test_bad_parameter_is_refused_naming_it(fmu, name, value):
    errors = _errors(fmu, {name: value})
    assert any(f"initialization: {name} = " in m for m in errors), errors


def test_nan_command_fails_the_step_naming_it(fmu, tmp_path):
    from fmpy.fmi1 import FMICallException
    md = read_model_description(fmu)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    s = FMU2Slave(guid=md.guid, unzipDirectory=fmpy.extract(fmu, str(tmp_path / "unz")),
                  modelIdentifier="Propulsion", instanceName="propulsion")
    s.instantiate()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    s.setReal([vr["F_th_cmd"], vr["u"]], [2e7, 3.0])
    s.doStep(0.0, 0.05)
    assert s.getReal([vr["F_deliv"]])[0] == 2e7
    s.setReal([vr["f_L_cmd"]], [float("nan")])
    with pytest.raises(FMICallException):
        s.doStep(0.05, 0.05)
    s.freeInstance()


def test_nan_command_message_names_the_input(fmu):
    errors = _errors(fmu, {"f_L_cmd": float("nan")})
    assert any("input f_L_cmd = nan is not finite" in m for m in errors), errors
