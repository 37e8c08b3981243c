"""Fixture systems for the SSP/libcosim tests: the two-mass spring FMUs of ``tests/fixtures/``.

``two_mass_wiring(folder)`` builds the fixture FMUs into ``folder/fmus/`` and writes
``folder/two_mass.json`` (Jacobi, a shared parameter set, a linear transformation, String and
Real parameters). With ``init_aware=True`` the FMUs are built from a copy of the fixture scripts
with :data:`INIT_AWARE_PATCH` appended: outputs read in initialization mode are computed from the
parameters and inputs set so far (FMI 2.0 semantics: an FMU in initialization mode returns the
values it would compute, not start values). libcosim propagates initial values by reading
outputs in initialization mode, our master by exiting initialization in dependency order; only
with this behaviour do both start the first step from the same inputs (see docs/fmi-tools.md).
"""
from __future__ import annotations

import json
from pathlib import Path
from typing import Dict

REPO = Path(__file__).resolve().parents[1]
FIXTURES = REPO / "tests" / "fixtures"

#: appended to a ShipSlave-based main script: lazy output computation in initialization mode
INIT_AWARE_PATCH = '''

def _make_init_aware(cls):
    """Outputs read in initialization mode are computed from the current parameters/inputs."""
    base_enter, base_exit = cls.enter_initialization_mode, cls.exit_initialization_mode

    def enter_initialization_mode(self):
        base_enter(self)
        self._init_mode, self._init_dirty = True, True

    def exit_initialization_mode(self):
        self._init_mode = False
        return base_exit(self)

    def refresh(self):
        if getattr(self, "_init_mode", False) and self._init_dirty:
            self._init_dirty = False
            try:
                self.setup_model()
                self.compute_outputs(self._t0)
            except Exception:  # parameters not complete yet: keep the start values
                pass

    def wrap_get(name):
        base = getattr(cls, name)
        def get(self, vrs):
            refresh(self)
            return base(self, vrs)
        setattr(cls, name, get)

    def wrap_set(name):
        base = getattr(cls, name)
        def set_(self, vrs, values):
            base(self, vrs, values)
            self._init_dirty = True
        setattr(cls, name, set_)

    cls.enter_initialization_mode = enter_initialization_mode
    cls.exit_initialization_mode = exit_initialization_mode
    for t in ("real", "integer", "boolean"):
        wrap_get(f"get_{t}")
        wrap_set(f"set_{t}")
    wrap_set("set_string")
    return cls


from fmus.common.fmi_slave import ShipSlave as _ShipSlave
for _c in [c for c in list(globals().values()) if isinstance(c, type) and issubclass(c, _ShipSlave)
           and c is not _ShipSlave and c.__module__ == __name__]:
    _make_init_aware(_c)
'''

FIXTURE_NAMES = ("mass_a", "mass_b")


def build_init_aware(script: Path, out_dir: Path) -> Path:
    """Build a copy of the ShipSlave main ``script`` with :data:`INIT_AWARE_PATCH` appended."""
    from .build import build_script
    src_dir = Path(out_dir) / "src"
    src_dir.mkdir(parents=True, exist_ok=True)
    patched = src_dir / Path(script).name
    patched.write_text(Path(script).read_text() + INIT_AWARE_PATCH)
    return build_script(patched, Path(out_dir))


def build_fixture(name: str, out_dir: Path, init_aware: bool = False) -> Path:
    """Build ``tests/fixtures/<name>_fmu.py`` (optionally init-aware) into ``out_dir``."""
    from .build import build_script
    script = FIXTURES / f"{name}_fmu.py"
    return build_init_aware(script, out_dir) if init_aware else build_script(script, Path(out_dir))


def init_aware_wiring(wiring, folder) -> Path:
    """A copy of a wiring file whose built-name FMUs are init-aware builds in ``folder/fmus``."""
    from .build import fmu_script
    wiring, folder = Path(wiring), Path(folder)
    doc = json.loads(wiring.read_text())
    for spec in doc["components"].values():
        if not spec["fmu"].endswith(".fmu"):
            spec["fmu"] = str(build_init_aware(fmu_script(spec["fmu"]), folder / "fmus"))
        else:
            spec["fmu"] = str((wiring.parent / spec["fmu"]).resolve())
    out = folder / wiring.name
    out.write_text(json.dumps(doc, indent=2))
    return out


def two_mass_doc(stop: float = 5.0, step: float = 0.01) -> Dict:
    return {
        "name": "two_mass",
        "experiment": {"start": 0.0, "stop": stop, "step": step, "algorithm": "jacobi"},
        "parameter_sets": {"springs": {"k1": 2.0}},
        "components": {
            "a": {"fmu": "fmus/mass_a.fmu", "parameter_sets": ["springs"],
                  "parameters": {"x1_init": 1.0, "m1": 1.5}},
            "b": {"fmu": "fmus/mass_b.fmu",
                  "parameters": {"kc": 3.0, "x2_init": -0.5, "fail_mode": "discard"}},
        },
        "connections": [{"from": "a.x1", "to": "b.x1"},
                        {"from": "b.F_c", "to": "a.F_c", "factor": 0.5, "offset": 0.1}],
    }


def two_mass_wiring(folder, init_aware: bool = True, stop: float = 5.0, step: float = 0.01) -> Path:
    """Write ``folder/two_mass.json`` with its fixture FMUs in ``folder/fmus/``; returns the path."""
    folder = Path(folder)
    for name in FIXTURE_NAMES:
        build_fixture(name, folder / "fmus", init_aware=init_aware)
    path = folder / "two_mass.json"
    path.write_text(json.dumps(two_mass_doc(stop, step), indent=2))
    return path
