"""``python -m orchestrator bench``: per-step cost of the master vs the bare FMI calls it makes.

Two trivial fixture FMUs (``tests/fixtures/trivial_fmu.py``, a unit delay each) are connected in a
ring and stepped by :class:`~orchestrator.master.Master` (Gauss-Seidel and Jacobi). The same
instances are then stepped by a hand loop making exactly the same FMI calls per step (per FMU: one
fmi2SetReal, one fmi2DoStep, one fmi2GetReal, raw ctypes with prebuilt arrays) and by a loop using
fmpy's convenience methods (``setReal``/``doStep``/``getReal``). Results: microseconds per step
(best of several interleaved repeats, since other processes share the cores). The master's overhead is its time minus the bare-calls time.

Other components register benchmarks with :func:`register` or by shipping ``fmus/<name>/bench.py``
with ``run_benchmarks() -> list[(label, value, unit)]``; all are run and printed in one table.
"""
from __future__ import annotations

import importlib
import tempfile
import time
from pathlib import Path
from typing import Callable, List, Tuple

Row = Tuple[str, float, str]
_REGISTRY: List[Callable[[], List[Row]]] = []


def register(fn: Callable[[], List[Row]]) -> Callable[[], List[Row]]:
    """Add a benchmark function returning [(label, value, unit)] (usable as a decorator)."""
    _REGISTRY.append(fn)
    return fn


def _system(fmu: Path, algorithm: str, n: int, h: float):
    from .wiring import system_from_dict
    doc = {"name": "bench", "experiment": {"start": 0.0, "stop": n * h, "step": h, "algorithm": algorithm},
           "components": {"t1": {"fmu": str(fmu), "parameters": {"y0": 1.0}}, "t2": {"fmu": str(fmu)}},
           "connections": [{"from": "t1.y", "to": "t2.u"}, {"from": "t2.y", "to": "t1.u"}]}
    return system_from_dict(doc, fmu.parent, "bench")


def _interleaved(loops, n: int, repeats: int) -> List[float]:
    """Best time per step [us] of each loop, the loops' repeats interleaved so that they all
    see the same machine load (other processes share the 2 cores)."""
    best = [float("inf")] * len(loops)
    for _ in range(repeats):
        for i, loop in enumerate(loops):
            t0 = time.perf_counter()
            loop(n)
            best[i] = min(best[i], (time.perf_counter() - t0) / n * 1e6)
    return best


def _master_loop(master, clock):
    def loop(n):
        k = clock["k"]
        for j in range(k, k + n):
            master.step(j)
        clock["k"] = k + n
    return loop


def _bare_loop(master, clock):
    """The master's FMI calls for one step, raw: SetReal, DoStep, GetReal per FMU."""
    calls = []
    for inst in master.ordered:
        s, g = inst.sets[0], inst.gets[0]
        calls.append((s.func, g.func, inst.fmu._functions["fmi2DoStep"], inst.fmu.component, s, g))
    h = master.exp.step

    def loop(n):
        k = clock["k"]
        for j in range(k, k + n):
            t = j * h
            for set_f, get_f, do_f, comp, s, g in calls:
                set_f(comp, s.vr, 1, s.ptr)
                do_f(comp, t, h, 1)
                get_f(comp, g.vr, 1, g.ptr)
        clock["k"] = k + n
    return loop


def _fmpy_loop(master, clock):
    fmus = [(i.fmu, i.sets[0].vr[0], i.gets[0].vr[0]) for i in master.ordered]
    h = master.exp.step

    def loop(n):
        k = clock["k"]
        y = [0.0]
        for j in range(k, k + n):
            for fmu, vin, vout in fmus:
                fmu.setReal([vin], y)
                fmu.doStep(j * h, h)
                y = fmu.getReal([vout])
        clock["k"] = k + n
    return loop


def master_benchmarks(n: int = 20000, repeats: int = 5) -> List[Row]:
    """Master (GS, Jacobi), bare raw calls and fmpy convenience loop on the same two FMUs."""
    from .build import REPO, build_script
    from .master import Master
    with tempfile.TemporaryDirectory(prefix="orch_bench_") as tmp:
        fmu = build_script(REPO / "tests" / "fixtures" / "trivial_fmu.py", Path(tmp))
        total = 4 * repeats * n + 10
        with Master(_system(fmu, "gauss-seidel", total, 1e-3)) as gs, \
                Master(_system(fmu, "jacobi", total, 1e-3)) as jac:
            gs.initialize()
            jac.initialize()
            c_gs, c_jac = {"k": 0}, {"k": 0}
            loops = [_master_loop(gs, c_gs), _master_loop(jac, c_jac), _bare_loop(gs, c_gs),
                     _fmpy_loop(gs, c_gs)]
            t = _interleaved(loops, n, repeats)
    return [("master step, 2 trivial FMUs (gauss-seidel)", t[0], "us/step"),
            ("master step, 2 trivial FMUs (jacobi)", t[1], "us/step"),
            ("bare FMI calls of one step (2 x set+doStep+get, raw ctypes)", t[2], "us/step"),
            ("hand-written fmpy loop (setReal/doStep/getReal)", t[3], "us/step"),
            ("master overhead over the bare calls (gauss-seidel)", t[0] - t[2], "us/step")]


def _discovered() -> List[Callable[[], List[Row]]]:
    from .build import FMUS_DIR
    found = []
    for p in sorted(FMUS_DIR.glob("*/bench.py")):
        mod = importlib.import_module(f"fmus.{p.parent.name}.bench")
        if hasattr(mod, "run_benchmarks"):
            found.append(mod.run_benchmarks)
    return found


def run_all(quick: bool = False) -> List[Row]:
    n = 2000 if quick else 20000
    rows = master_benchmarks(n=n, repeats=3 if quick else 5)
    for fn in _REGISTRY + _discovered():
        try:
            rows.extend(fn())
        except Exception as exc:  # noqa: BLE001 - one broken benchmark must not hide the others
            rows.append((f"{fn.__module__}.{fn.__name__} FAILED: {exc}", float("nan"), ""))
    return rows


def add_arguments(p) -> None:
    p.add_argument("--quick", action="store_true", help="fewer steps (a smoke test)")


def main(args) -> int:
    rows = run_all(quick=getattr(args, "quick", False))
    width = max(len(r[0]) for r in rows)
    for label, value, unit in rows:
        print(f"{label.ljust(width)}  {value:10.2f} {unit}")
    return 0
