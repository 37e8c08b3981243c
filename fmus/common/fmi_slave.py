"""Thin helpers shared by the pythonfmu wrappers (the only module in fmus/common that imports FMI).

A wrapper subclasses :class:`ShipSlave`, declares its variables with :meth:`ShipSlave.declare`,
builds its physics object in :meth:`ShipSlave.setup_model` from the parameter values (the frozen
parameter dataclass validates them and raises ``ParameterError`` naming the field), and computes
outputs in :meth:`ShipSlave.compute_outputs` / :meth:`ShipSlave.advance`.

Protocol every FMU follows (docs/interfaces.md):

* ``exit_initialization_mode`` builds the model from parameters and computes all outputs at the
  start time from the parameters and the inputs set so far, so a master that exits
  initialization in dependency order sees consistent values.
* In initialization mode, outputs read by the master already follow the parameters and inputs
  set so far (FMI 2.0: initial values are computed from what was set). OSP libcosim and Ecos
  propagate initial values this way, before ``exitInitializationMode``. The model is rebuilt
  only when a parameter changed; ``start_state`` (optional hook) re-reads inputs.
* ``do_step(t, h)`` advances internal state from ``t`` to ``t + h`` holding the inputs constant
  (zero-order hold) and leaves the outputs at ``t + h``.
* Non-finite inputs or outputs make ``do_step`` fail with a logged reason (fmi2Error).
* Variable descriptions end in the unit in brackets, e.g. ``"surge velocity [m/s]"``; the build
  turns these into real FMI units.
* ``direct_feedthrough`` (class attribute) tells the build whether outputs depend directly on
  inputs at the same instant; False (e.g. the hull, whose outputs are states) lets a master order
  Gauss-Seidel steps without reporting a false algebraic loop.
"""
from __future__ import annotations

import math
import traceback
from operator import attrgetter
from typing import Any, Callable, Dict, List, Sequence, Tuple

from pythonfmu import Fmi2Slave, Fmi2Causality, Fmi2Variability, Fmi2Initial
from pythonfmu.enums import Fmi2Status
from pythonfmu import Real, Integer, Boolean, String
from pythonfmu.default_experiment import DefaultExperiment

_TYPES = {float: Real, int: Integer, bool: Boolean, str: String}


class ShipSlave(Fmi2Slave):
    """Base class of the project's FMUs: declarative variables, validated setup, guarded steps."""

    direct_feedthrough: bool = True
    #: FMU default experiment (start, stop, step) used by fmpy.simulate_fmu and other tools.
    default_experiment = DefaultExperiment(start_time=0.0, stop_time=10.0, step_size=0.05)

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self._inputs: List[str] = []
        self._outputs: List[str] = []
        self._parameters: List[str] = []
        self.model = None
        self.time = 0.0
        self._t0 = 0.0
        self._step_index = 0
        self._in_init = False
        self._dirty_params = True
        self._dirty_inputs = True
        self._parameter_vrs: set = set()
        self._real_attr: Dict[int, str] = {}          # vr -> attribute of a declared Real
        self._real_getters: Dict[Tuple[int, ...], Callable] = {}
        self._real_setters: Dict[Tuple[int, ...], Any] = {}
        self._real_in: List[str] = []
        self._real_out: List[str] = []

    # ---- declaration -------------------------------------------------------------------------
    def declare(self, name: str, causality: str, start: Any, description: str) -> None:
        """Declare one scalar variable stored as attribute ``name``.

        ``causality`` is ``"input"``, ``"output"`` or ``"parameter"``; the FMI type follows
        ``type(start)`` (float -> Real, int -> Integer, bool -> Boolean, str -> String).
        """
        kind = bool if isinstance(start, bool) else type(start)
        cls = _TYPES[kind]
        setattr(self, name, start)
        kw: Dict[str, Any] = {"description": description}
        if causality == "parameter":
            kw.update(causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed)
            self._parameters.append(name)
        elif causality == "input":
            kw.update(causality=Fmi2Causality.input)
            if cls is not Real:
                kw.update(variability=Fmi2Variability.discrete)
            self._inputs.append(name)
        elif causality == "output":
            kw.update(causality=Fmi2Causality.output, initial=Fmi2Initial.exact)
            if cls is not Real:
                kw.update(variability=Fmi2Variability.discrete)
            self._outputs.append(name)
        else:
            raise ValueError(f"unknown causality {causality!r} for {name}")
        var = cls(name, start=start, **kw)
        self.register_variable(var)
        if causality == "parameter":
            self._parameter_vrs.add(var.value_reference)
        if cls is Real:
            self._real_attr[var.value_reference] = name
            if causality == "input":
                self._real_in.append(name)
            elif causality == "output":
                self._real_out.append(name)

    def declare_table(self, causality: str, rows, start: Any = 0.0) -> None:
        """Declare many variables: rows of ``(name, start, description)`` or, with the common
        ``start``, ``(name, description)``."""
        for row in rows:
            name, value, desc = row if len(row) == 3 else (row[0], start, row[1])
            self.declare(name, causality, value, desc)

    def parameter_values(self) -> Dict[str, Any]:
        return {n: getattr(self, n) for n in self._parameters}

    def input_values(self) -> Dict[str, Any]:
        return {n: getattr(self, n) for n in self._inputs}

    # ---- hooks for subclasses ------------------------------------------------------------------
    def setup_model(self) -> None:  # pragma: no cover - abstract
        """Build ``self.model`` from the parameters (raise ParameterError on bad values)."""
        raise NotImplementedError

    def start_state(self) -> None:
        """Optional: (re)initialize state that depends on the inputs at the start time."""

    def compute_outputs(self, t: float) -> None:  # pragma: no cover - abstract
        """Set every output attribute for time ``t`` from the state and current inputs."""
        raise NotImplementedError

    def advance(self, t: float, h: float) -> None:  # pragma: no cover - abstract
        """Advance the internal state from ``t`` to ``t + h`` with the current inputs."""
        raise NotImplementedError

    # ---- FMI callbacks -------------------------------------------------------------------------
    def setup_experiment(self, start_time, stop_time=None, tolerance=None):
        self._t0 = float(start_time)
        self.time = self._t0
        self._step_index = 0

    def enter_initialization_mode(self):
        self._in_init = True

    def _initialize(self) -> None:
        """Build the model if a parameter changed, then the start state and outputs at t0."""
        if self._dirty_params or self.model is None:
            self.setup_model()
            self._dirty_params = False
        self.start_state()
        self._check_inputs()
        self.compute_outputs(self._t0)
        self._dirty_inputs = False

    def _refresh_in_init(self) -> None:
        if self._in_init and (self._dirty_params or self._dirty_inputs):
            try:
                self._initialize()
            except Exception:  # noqa: BLE001 - not all values set yet; exit_initialization_mode reports
                self._dirty_params = True

    def exit_initialization_mode(self):
        self._in_init = False
        try:
            self._initialize()
            self._check_outputs(self._t0)
        except Exception as exc:  # noqa: BLE001 - reported through the FMI logger
            self._fail(exc, "initialization")
            raise

    # ---- value access: outputs follow what was set while in initialization mode ---------------
    def _mark(self, vrs) -> None:
        if any(vr in self._parameter_vrs for vr in vrs):
            self._dirty_params = True
        self._dirty_inputs = True

    def get_real(self, vrs):
        if self._in_init:
            self._refresh_in_init()
        key = tuple(vrs)
        try:
            getter = self._real_getters[key]
        except KeyError:
            names = [self._real_attr.get(vr) for vr in key]
            getter = self._real_getters[key] = _tuple_getter(names) if None not in names else False
        if getter is False:            # not all declared Reals: pythonfmu's checks and errors
            return super().get_real(vrs)
        return [float(v) for v in getter(self)]

    def get_integer(self, vrs):
        self._refresh_in_init()
        return super().get_integer(vrs)

    def get_boolean(self, vrs):
        self._refresh_in_init()
        return super().get_boolean(vrs)

    def set_real(self, vrs, values):
        key = tuple(vrs)
        try:
            plan = self._real_setters[key]
        except KeyError:
            names = [self._real_attr.get(vr) for vr in key]
            plan = (names, any(vr in self._parameter_vrs for vr in key)) if None not in names else False
            self._real_setters[key] = plan
        if plan is False:              # not all declared Reals: pythonfmu's checks and errors
            super().set_real(vrs, values)
            self._mark(vrs)
            return
        names, has_parameter = plan
        for name, value in zip(names, values):
            setattr(self, name, value)
        self._dirty_inputs = True
        if has_parameter:
            self._dirty_params = True

    def set_integer(self, vrs, values):
        super().set_integer(vrs, values)
        self._mark(vrs)

    def set_boolean(self, vrs, values):
        super().set_boolean(vrs, values)
        self._mark(vrs)

    def set_string(self, vrs, values):
        super().set_string(vrs, values)
        self._mark(vrs)

    def do_step(self, current_time: float, step_size: float) -> bool:
        try:
            self._check_inputs()
            self.advance(float(current_time), float(step_size))
            self._step_index += 1
            self.time = float(current_time) + float(step_size)
            self.compute_outputs(self.time)
            self._check_outputs(self.time)
        except Exception as exc:  # noqa: BLE001
            self._fail(exc, f"t={current_time:g}")
            return False
        return True

    # ---- guards -------------------------------------------------------------------------------
    def _check_inputs(self) -> None:
        bad = _first_non_finite(self, self._real_in)
        if bad is not None:
            raise ValueError(f"input {bad} = {getattr(self, bad)!r} is not finite")

    def _check_outputs(self, t: float) -> None:
        bad = _first_non_finite(self, self._real_out)
        if bad is not None:
            raise FloatingPointError(f"output {bad} = {getattr(self, bad)!r} is not finite at t={t:g} "
                                     "(state diverged)")

    def _fail(self, exc: Exception, where: str) -> None:
        msg = f"{self.instance_name} ({type(self).__name__}) {where}: {exc}"
        self.log(msg, Fmi2Status.error)
        self.log(traceback.format_exc(), Fmi2Status.ok, category="logAll")


def _tuple_getter(names: Sequence[str]) -> Callable:
    """``obj -> tuple`` of the attributes ``names`` (attrgetter returns a scalar for one name)."""
    if len(names) == 1:
        name = names[0]
        return lambda obj: (getattr(obj, name),)
    return attrgetter(*names) if names else (lambda obj: ())


def _first_non_finite(obj, names: Sequence[str]):
    """The first of ``names`` whose value is NaN or infinite, or None. The sum of finite floats
    is finite (short of overflow past 1e308, which is a divergence too), so the common case
    costs one C-level getter and one sum."""
    if not names:
        return None
    values = (getattr(obj, names[0]),) if len(names) == 1 else attrgetter(*names)(obj)
    if math.isfinite(sum(values)):
        return None
    for n, v in zip(names, values):
        if not math.isfinite(v):
            return n
    return names[0]
