"""forkhost.py KIND FMU_DIR: what a Python host that forks does to an FMU (fmpy, multiprocessing
with the fork start method). tests/integration/test_hostile_hosts.py runs it in a fresh process.

The parent instantiates the controller and steps it 5 times; then two children are forked:
``fresh`` instantiates the FMU anew and steps it 10 times, ``inherited`` steps the parent's
instance once. Then the parent steps 5 more times. Printed as one JSON object: each child's
outcome and value, the parent's final F_th_cmd and that of a reference instance that was never
forked around (the same 10 steps), and the child processes left running."""
import json
import multiprocessing as mp
import sys
from collections import deque

from fmpy import read_model_description
from fmpy.fmi2 import FMU2Slave

from orchestrator.core.instance import _callbacks    # the master's logger: messages into a deque

KIND, DIR = sys.argv[1], sys.argv[2]
H = 0.05
SETS = {"x": 1.0, "y": 2.0, "psi": 0.1, "u": 3.0}
LOG = deque(maxlen=50)                              # (status, category, text) of every instance
MD = read_model_description(DIR)
VR = {v.name: v.valueReference for v in MD.modelVariables}


def start(name):
    s = FMU2Slave(guid=MD.guid, unzipDirectory=DIR, modelIdentifier=MD.coSimulation.modelIdentifier,
                  instanceName=name)
    s.instantiate(callbacks=_callbacks(LOG))
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.setReal([VR[k] for k in SETS], list(SETS.values()))
    s.exitInitializationMode()
    return s


def steps(s, k0, n):
    for k in range(k0, k0 + n):
        s.doStep(k * H, H)
    return s.getReal([VR["F_th_cmd"]])[0]


def fresh(q):
    try:
        s = start("child")
        q.put(("ok", steps(s, 0, 10)))
        s.terminate()
        s.freeInstance()
    except Exception as exc:                       # fmpy raises on fmi2Error
        q.put(("error", str(exc)))


def inherited(q, parent):
    try:
        q.put(("ok", steps(parent, 5, 1)))
    except Exception as exc:
        q.put(("error", str(exc), [text for _, _, text in LOG]))


def child(target, *args):
    q = mp.get_context("fork").Queue()
    p = mp.get_context("fork").Process(target=target, args=(q, *args))
    p.start()
    p.join(120)
    alive = p.is_alive()
    if alive:
        p.kill()
    return {"outcome": q.get(timeout=5) if not alive else ("hung", None), "exitcode": p.exitcode}


def main():
    parent = start("parent")
    steps(parent, 0, 5)
    out = {"fresh": child(fresh), "inherited": child(inherited, parent)}
    out["parent"] = steps(parent, 5, 5)
    ref = start("reference")
    out["reference"] = steps(ref, 0, 10)
    out["children_alive"] = len(mp.active_children())
    for s in (parent, ref):
        s.terminate()
        s.freeInstance()
    print(json.dumps(out))


if __name__ == "__main__":
    main()
