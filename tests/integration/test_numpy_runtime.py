"""The built FMUs run on the standard library and numpy alone: no scipy, no matplotlib at run time.

Each FMU is loaded through fmpy in a fresh interpreter (nothing imported before but fmpy), then
instantiated, initialized with its default parameters (hull and environment: Hs = 5 m, which loads
the hydrodynamic database and its PCHIP tables; 6-DOF hull; closed-loop propulsion; sliding-mode
controller), stepped and terminated. The child reports the modules present after importing fmpy
and after running the FMU. fmpy 0.3.32 itself imports neither scipy nor matplotlib (its plotting
imports matplotlib inside the function), which the first assertion checks, so the second one is
about what the FMU brought in.
"""
import json
import math
import subprocess
import sys

import pytest

build = pytest.importorskip("orchestrator.fmubuild.build")

FORBIDDEN = ("scipy", "matplotlib")

CHILD = r"""
import json, sys
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
before = sorted(sys.modules)
path = sys.argv[1]
md = read_model_description(path)
s = FMU2Slave(guid=md.guid, unzipDirectory=extract(path), modelIdentifier=md.coSimulation.modelIdentifier,
              instanceName="x")
s.instantiate(); s.setupExperiment(startTime=0.0); s.enterInitializationMode(); s.exitInitializationMode()
out = [v.valueReference for v in md.modelVariables if v.causality == "output" and v.type == "Real"]
for k in range(5):
    s.doStep(k * 0.05, 0.05)
values = s.getReal(out)
s.terminate(); s.freeInstance()
carried = [m for m in sys.modules if m.startswith("fmus_") and "." not in m]
print(json.dumps({"before": before, "after": sorted(sys.modules), "fmus": [sys.modules[m].__file__ for m in carried],
                  "values": values}))
"""


def _top(names):
    return sorted({n.split(".")[0] for n in names if n.split(".")[0] in FORBIDDEN})


@pytest.mark.parametrize("name", build.available())
def test_running_an_fmu_imports_neither_scipy_nor_matplotlib(name, tmp_path):
    fmu = build.ensure_built(name)
    r = subprocess.run([sys.executable, "-c", CHILD, str(fmu)], capture_output=True, text=True,
                       timeout=300, cwd=tmp_path)
    assert r.returncode == 0, r.stderr[-2000:]
    report = json.loads(r.stdout.strip().splitlines()[-1])
    assert _top(report["before"]) == []                      # fmpy alone brings none of them
    assert _top(report["after"]) == [], f"{name}: {_top(report['after'])}"
    assert "numpy" in report["after"]
    assert len(report["fmus"]) == 1 and "/resources/fmus_" in report["fmus"][0]    # the FMU's own code ran
    assert "fmus" not in report["after"]                     # not the project's package
    assert len(report["values"]) > 0 and all(map(math.isfinite, report["values"]))
