"""Events of a run: when a trigger fires at a communication point, an action applies (ssp/README.md).

Semantics (docs/orchestrator.md, "Signals and events"): events are evaluated at every
communication point t_k = t0 + k h before the step from t_k, in file order, on the values the
master holds at t_k (the outputs read after the previous step: the row of ``results.csv`` at t_k).
An event fires at most once: at the first point at which (a) the event named by ``after`` has
fired (at this point or before), (b) ``t_k >= at`` (to 1e-9 relative) and (c) the ``when``
condition holds, for those of (a)-(c) it has. Its actions apply to the step from t_k on:

* ``set`` an input that nothing feeds, or a tunable parameter, to a value (FMI set call);
* ``override`` an input fed by a connection or a signal: the value replaces the transferred
  one until a ``clear`` of that input restores the transfer;
* with ``duration`` > 0, ``set`` and ``override`` of a Real ramp linearly from the value in
  use at t_k (read back from the FMU) to the target, reached at t_k + duration.

No FMI imports: the master passes its instances and buffer to :class:`Driver`.
"""
from __future__ import annotations

import operator
from dataclasses import dataclass
from typing import Any, Callable, Dict, List, Optional, Tuple

OPS: Dict[str, Callable[[float, float], bool]] = {
    ">=": operator.ge, ">": operator.gt, "<=": operator.le, "<": operator.lt}
ACTIONS = ("set", "override", "clear")


@dataclass(frozen=True)
class Condition:
    inst: str
    var: str
    op: str                       # one of OPS
    value: float                  # SI (a ``_deg`` variable's threshold converted to radians)
    text: str                     # as written, for messages and run.json

    def holds(self, x: float) -> bool:
        return OPS[self.op](x, self.value)


@dataclass(frozen=True)
class Action:
    kind: str                     # set | override | clear
    inst: str
    var: str
    value: Any = None             # typed value (None for clear)
    duration: float = 0.0         # ramp duration [s]; 0: at once


@dataclass(frozen=True)
class Event:
    name: str
    actions: Tuple[Action, ...]
    at: Optional[float] = None    # [s]
    when: Optional[Condition] = None
    after: Optional[str] = None   # name of an event listed before this one


@dataclass
class _Ramp:
    apply: Callable[[float], None]
    v0: float
    v1: float
    t0: float
    duration: float

    def value(self, t: float) -> Tuple[float, bool]:
        f = (t - self.t0) / self.duration
        return (self.v1, True) if f >= 1.0 - 1e-12 else (self.v0 + (self.v1 - self.v0) * f, False)


class Driver:
    """Applies signals and events in a master (see the module docstring).

    ``master`` provides ``instances``, ``buf``, ``slot`` ((inst, var) -> buffer slot of a read
    value), ``route`` ((inst, var) -> (Transfer, index, slot, factor, offset) of a fed input),
    ``const_slot`` ((inst, var) -> buffer slot holding an override value), ``sig_slots``,
    ``sampler`` and ``_guard(inst, t, what, call)``.
    """

    def __init__(self, system, master):
        self.m = master
        self.events = list(system.events)
        self.pending = list(self.events)
        self.fired: Dict[str, Tuple[float, int]] = {}
        self.ramps: Dict[Tuple[str, str], _Ramp] = {}
        self.h = system.experiment.step

    # ---- per communication point ---------------------------------------------------------------
    def fill_signals(self, k: int) -> None:
        m = self.m
        if len(m.sig_slots):
            m.buf[m.sig_slots] = m.sampler.row(k)

    def before_step(self, k: int, t: float) -> None:
        if self.pending:
            self._fire(k, t)
        if self.ramps:
            for key, ramp in list(self.ramps.items()):
                value, done = ramp.value(t)
                ramp.apply(value)
                if done:
                    del self.ramps[key]
        self.fill_signals(k)

    def _fire(self, k: int, t: float) -> None:
        buf, slot = self.m.buf, self.m.slot
        still = []
        for ev in self.pending:
            ready = ((ev.after is None or ev.after in self.fired)
                     and (ev.at is None or t >= ev.at - 1e-9 * max(1.0, abs(ev.at)))
                     and (ev.when is None or ev.when.holds(buf[slot[(ev.when.inst, ev.when.var)]])))
            if not ready:
                still.append(ev)
                continue
            self.fired[ev.name] = (t, k)
            for action in ev.actions:
                self._apply(ev, action, t)
        self.pending = still

    # ---- actions ---------------------------------------------------------------------------------
    def _apply(self, ev: Event, a: Action, t: float) -> None:
        key = (a.inst, a.var)
        self.ramps.pop(key, None)
        inst = self.m.instances[a.inst]
        var = inst.model.variables[a.var]
        if a.kind == "clear":
            tr, i, s, f, o = self.m.route[key]
            tr.reroute(i, s, f, o)
            return
        if a.kind == "override":
            cs = self.m.const_slot[key]
            tr, i = self.m.route[key][:2]
            if a.duration > 0:
                self.m.buf[cs] = self._current(inst, var, ev, t)
            tr.reroute(i, cs, 1.0, 0.0)
            apply = lambda v, cs=cs: self.m.buf.__setitem__(cs, v)  # noqa: E731
        else:
            def apply(v, inst=inst, var=var):
                self.m._guard(inst, t, f"event {ev.name}",
                             lambda: getattr(inst.fmu, f"set{var.type}")([var.vr], [v]))
        if a.duration > 0:
            self.ramps[key] = _Ramp(apply, self._current(inst, var, ev, t), float(a.value), t, a.duration)
        else:
            apply(a.value if var.type != "Real" else float(a.value))

    def _current(self, inst, var, ev: Event, t: float) -> float:
        """The value of a Real input or parameter as the FMU holds it (the one of the last step)."""
        out: List[float] = []
        self.m._guard(inst, t, f"event {ev.name}", lambda: out.extend(inst.fmu.getReal([var.vr])))
        return float(out[0])

    # ---- record ----------------------------------------------------------------------------------
    def record(self) -> List[Dict[str, Any]]:
        """run.json ``events``: every event with the time and step it fired (None: never)."""
        rows = []
        for ev in self.events:
            t, k = self.fired.get(ev.name, (None, None))
            rows.append({"name": ev.name, "time": t, "step": k,
                         "trigger": {"at": ev.at, "when": ev.when.text if ev.when else None,
                                     "after": ev.after},
                         "actions": [{"kind": a.kind, "target": f"{a.inst}.{a.var}", "value": a.value,
                                      "duration": a.duration} for a in ev.actions]})
        return rows
