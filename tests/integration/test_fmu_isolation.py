"""Each FMU runs the code it carries (all pythonfmu FMUs of a process share one sys.modules)."""
import json
import shutil
import subprocess
import sys
from pathlib import Path


from orchestrator.fmubuild import build

REPO = Path(__file__).resolve().parents[2]

GAIN_SCRIPT = '''
from fmus.common.fmi_slave import ShipSlave
from fmus.common.gain import GAIN


class Gain(ShipSlave):
    """y = GAIN u at every communication point [-]."""

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.declare("u", "input", 0.0, "input [-]")
        self.declare("y", "output", 0.0, "output [-]")

    def setup_model(self):
        self.model = GAIN

    def compute_outputs(self, t):
        self.y = self.model * self.u

    def advance(self, t, h):
        pass
'''

CHILD = r'''
import json, shutil, sys
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
import fmus                                   # the host has the project's own package imported
slaves, dirs = [], []
for k, path in enumerate(sys.argv[2:]):
    md = read_model_description(path)
    d = extract(path)
    s = FMU2Slave(guid=md.guid, unzipDirectory=d, modelIdentifier=md.coSimulation.modelIdentifier,
                  instanceName=f"i{k}")
    s.instantiate()
    vr = {v.name: v.valueReference for v in md.modelVariables}
    slaves.append((s, vr)); dirs.append(d)
if sys.argv[1] == "delete-first":
    shutil.rmtree(dirs[0])
out = []
for s, vr in slaves[1 if sys.argv[1] == "delete-first" else 0:]:
    s.setupExperiment(startTime=0.0); s.enterInitializationMode()
    if "u" in vr:
        s.setReal([vr["u"]], [1.0])
    s.exitInitializationMode()
    s.doStep(0.0, 0.05)
    out.append(s.getReal([vr["y"]])[0] if "y" in vr else s.getReal([vr["F_th_cmd"]])[0])
print(json.dumps({"out": out, "carried": sorted(m for m in sys.modules if m.startswith("fmus_") and "." not in m)}))
'''


def _gain_fmu(tmp: Path, gain: float) -> Path:
    pkg = tmp / f"src{gain:g}" / "fmus"
    shutil.copytree(REPO / "fmus" / "common", pkg / "common", ignore=shutil.ignore_patterns("__pycache__"))
    (pkg / "__init__.py").write_text("")
    (pkg / "common" / "gain.py").write_text(f"GAIN = {gain!r}\n")
    script = tmp / f"src{gain:g}" / "gain_fmu.py"
    script.write_text(GAIN_SCRIPT)
    return build.build_script(script, tmp / f"out{gain:g}", package_dir=pkg)


def _child(mode, *fmus):
    r = subprocess.run([sys.executable, "-c", CHILD, mode, *map(str, fmus)], capture_output=True,
                       text=True, timeout=300, cwd=REPO)
    assert r.returncode == 0, r.stderr[-3000:]
    return json.loads(r.stdout.strip().splitlines()[-1])


def test_two_builds_of_different_sources_each_run_their_own_code(tmp_path):
    a, b = _gain_fmu(tmp_path, 1.0), _gain_fmu(tmp_path, 2.0)
    report = _child("keep", a, b)
    assert report["out"] == [1.0, 2.0]               # same module names in the sources, two packages
    assert len(report["carried"]) == 2


def test_deleting_one_unzip_folder_leaves_the_others_working():
    fmus = [build.ensure_built(n) for n in ("controller", "propulsion", "controller")]
    report = _child("delete-first", *fmus)
    assert len(report["out"]) == 2 and all(v == v for v in report["out"])
