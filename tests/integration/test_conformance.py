"""Conformance of every built FMU: what other FMI tools rely on (docs/fmi-tools.md).

Per FMU: ``fmpy validate`` reports no problem; outputs are ``initial="calculated"`` and listed in
``InitialUnknowns``, and read right after initialization they are what the FMU computed; non-Real variables
are not continuous; every variable has a description, Real descriptions end in ``[unit]`` and the
unit is declared in ``UnitDefinitions`` with an SI ``BaseUnit``; a default experiment is declared;
the FMU runs alone through ``fmpy.simulate_fmu`` with its default inputs over its default
experiment, communication step = the default step, and every Real output stays finite.
"""
from pathlib import Path

import numpy as np
import pytest

from orchestrator.fmubuild.build import ensure_built
from orchestrator.core.units import unit_of

REPO = Path(__file__).resolve().parents[2]
NAMES = ("hull", "environment", "propulsion", "controller")


@pytest.fixture(scope="module", params=NAMES)
def fmu(request):
    name = request.param
    if not (REPO / "fmus" / name / f"{name}_fmu.py").is_file():
        pytest.skip(f"fmus/{name}/{name}_fmu.py does not exist yet")
    return ensure_built(name)


@pytest.fixture(scope="module")
def md(fmu):
    from fmpy import read_model_description
    return read_model_description(str(fmu), validate=False)


def test_fmpy_validate_is_clean(fmu):
    from fmpy.validation import validate_fmu
    assert validate_fmu(str(fmu)) == []


def test_outputs_are_calculated_and_listed_as_initial_unknowns(md):
    outputs = [v for v in md.modelVariables if v.causality == "output"]
    assert [v.name for v in outputs if v.initial != "calculated" or v.start is not None] == []
    assert sorted(u.variable.name for u in md.initialUnknowns) == sorted(v.name for v in outputs)
    knowns = {"input", "parameter"}
    for u in md.initialUnknowns:                     # dependencies: inputs and exact parameters only
        assert all(d.causality in knowns for d in u.dependencies), u.variable.name


def test_outputs_after_initialization_are_what_the_declaration_says(fmu, md):
    """Every output read right after exitInitializationMode: computed (not the old start 0) where
    the FMU computes it, and consistent with its declared initial value where one is declared."""
    from fmpy import extract
    from fmpy.fmi2 import FMU2Slave
    s = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(fmu)),
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName="init")
    s.instantiate()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    in_init = {v.name: s.getReal([v.valueReference])[0] for v in md.modelVariables
               if v.causality == "output" and v.type == "Real"}
    s.exitInitializationMode()
    after = {v.name: s.getReal([v.valueReference])[0] for v in md.modelVariables
             if v.causality == "output" and v.type == "Real"}
    s.terminate()
    s.freeInstance()
    assert after == in_init                          # what a tool reads in initialization mode holds
    assert all(np.isfinite(list(after.values())))
    declared = {v.name: float(v.start) for v in md.modelVariables
                if v.causality == "output" and v.type == "Real" and v.initial == "exact"}
    assert {n: after[n] for n in declared} == declared


def test_non_real_variables_are_not_continuous(md):
    bad = [(v.name, v.type, v.variability) for v in md.modelVariables
           if v.type != "Real" and v.variability == "continuous"]
    assert bad == []


def test_every_variable_has_a_description(md):
    assert [v.name for v in md.modelVariables if not (v.description or "").strip()] == []


def test_real_variables_carry_declared_si_units(md):
    declared = {u.name: u for u in md.unitDefinitions}
    no_bracket = [v.name for v in md.modelVariables if v.type == "Real" and
                  not (v.description or "").rstrip().endswith("]")]
    assert no_bracket == [], "Real variable descriptions must end in [unit]"
    for v in md.modelVariables:
        if v.type != "Real":
            continue
        unit = unit_of(v.description)
        assert v.unit == unit, f"{v.name}: unit attribute {v.unit!r}, description says {unit!r}"
        if unit is not None:
            assert unit in declared, f"{v.name}: unit {unit!r} not in UnitDefinitions"
            assert declared[unit].baseUnit is not None, f"unit {unit!r} has no SI BaseUnit"


def test_default_experiment_is_declared(md):
    de = md.defaultExperiment
    assert de is not None
    start, stop, step = float(de.startTime), float(de.stopTime), float(de.stepSize)
    assert stop > start and 0 < step <= stop - start


def test_runs_alone_in_fmpy_simulate_fmu(fmu, md):
    from fmpy import simulate_fmu
    de = md.defaultExperiment
    start, stop, step = float(de.startTime), float(de.stopTime), float(de.stepSize)
    result = simulate_fmu(str(fmu), start_time=start, stop_time=stop, output_interval=step)
    n = int(round((stop - start) / step))
    assert len(result) == n + 1
    np.testing.assert_allclose(result["time"], start + step * np.arange(n + 1), rtol=0, atol=1e-9 * stop)
    outputs = [v.name for v in md.modelVariables if v.causality == "output" and v.type == "Real"]
    assert outputs and set(outputs) <= set(result.dtype.names)
    bad = [name for name in outputs if not np.all(np.isfinite(result[name]))]
    assert bad == []


def test_model_has_a_description_and_an_author(md):
    assert md.description and len(md.description) > 20 and md.author


def test_angles_display_in_degrees(md):
    angles = [v for v in md.modelVariables if v.type == "Real" and v.unit in ("rad", "rad/s")]
    assert angles and all(v.displayUnit == {"rad": "deg", "rad/s": "deg/s"}[v.unit] for v in angles)
    defs = {u.name: {d.name: d.factor for d in u.displayUnits} for u in md.unitDefinitions}
    assert abs(defs["rad"]["deg"] - 180 / np.pi) < 1e-12


def test_one_unit_spelling(md):
    """Products with a space, powers with ^ (``N m``, ``kg m^2``, ``m/s^2``): no ``.`` or bare digits."""
    import re
    bad = [(v.name, v.unit) for v in md.modelVariables if v.unit and
           (re.search(r"[A-Za-z]\.[A-Za-z]", v.unit) or re.search(r"[A-Za-z]\d", v.unit))]
    assert bad == []
