"""``ShipSlave``, the base class of every FMU wrapper: the FMI 2.0 protocol, declared variables,
guarded calls, FMU state (the only module in fmus/common that imports FMI).

A wrapper subclasses :class:`ShipSlave`, declares its parameters from the parameter dataclass with
:meth:`ShipSlave.declare_parameters` (one FMU variable per :func:`fmus.common.params.param` field:
name, start = default, ``"doc [unit]"``) and its inputs and outputs with :meth:`ShipSlave.declare`,
builds its physics object in :meth:`ShipSlave.setup_model` from :meth:`ShipSlave.build_parameters`
(the frozen dataclass validates the values and raises ``ParameterError`` naming the field), and
computes outputs in :meth:`ShipSlave.compute_outputs` / :meth:`ShipSlave.advance`.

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
  Gauss-Seidel steps without reporting a false algebraic loop. With feedthrough, an input (or a
  tunable parameter) set at a communication point shows in the outputs read at that point: they are
  recomputed lazily on the first get after the set.
* The FMI 2.0 call rules (:mod:`fmus.common.fmi_rules`) are checked on every call; a forbidden call
  is logged and answered with fmi2Error, never raised into pythonfmu (which would lose the instance).
* The state the model needs to go on can be saved, restored and serialized as plain data
  (:mod:`fmus.common.fmu_state`).
* pythonfmu 0.7.0's ``register_variable`` gives each variable a getter and a setter that are
  closures over the instance, which holds the variables: every instance is then a reference cycle,
  freed at fmi2FreeInstance only when the cyclic garbage collector next runs (an fmpy process kept
  up to 16 freed hulls, 1.55 MB each). :meth:`ShipSlave.declare` binds them through a weak
  reference instead, so the last reference pythonfmu drops frees the instance and its model.
* pythonfmu 0.7.0 inserts the resources folder into ``sys.path`` at every instantiation: the
  duplicates are removed here (one entry per folder stays), so ``sys.path`` does not grow.
"""
from __future__ import annotations

import traceback
import weakref
from typing import Any, Callable, Dict, List, Tuple

from pythonfmu import Fmi2Slave, Fmi2Causality, Fmi2Variability, Fmi2Initial
from pythonfmu.enums import Fmi2Status
from pythonfmu import Real, Integer, Boolean, String
from pythonfmu.default_experiment import DefaultExperiment

from fmus.common import fmi_rules as rules
from fmus.common.fmi_rules import CallRuleError, ErrorSignal
from fmus.common.fmi_access import ValueAccess, dedupe_sys_path
from fmus.common.fmu_state import StateMixin
from fmus.common.params import ParameterError, build, fmu_parameters, parameter_values

#: FMI log category of the message a ParameterError fails a call with (a master maps it to bad input)
PARAMETER_CATEGORY = "logParameterError"

_TYPES = {float: Real, int: Integer, bool: Boolean, str: String}


class ShipSlave(StateMixin, ValueAccess, Fmi2Slave):
    """Base class of the project's FMUs: declarative variables, validated setup, guarded steps."""

    direct_feedthrough: bool = True
    log_categories = {**Fmi2Slave.log_categories,
                      PARAMETER_CATEGORY: "A parameter value out of its allowed range (fmi2Error)."}
    #: parameters declared ``tunable`` (may change after initialization; :meth:`retune` applies them)
    TUNABLE: frozenset = frozenset()
    #: FMU default experiment (start, stop, step) used by fmpy.simulate_fmu and other tools.
    default_experiment = DefaultExperiment(start_time=0.0, stop_time=10.0, step_size=0.05)

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self._inputs: List[str] = []
        self._outputs: List[str] = []
        self._parameters: List[str] = []
        self._tunable: set = set()
        self.model = None
        self.time = 0.0
        self._t0 = 0.0
        self._step_index = 0
        self._state = rules.INSTANTIATED
        self._in_init = False
        self._dirty_params = True
        self._dirty_inputs = True
        self._stale_outputs = False
        self._parameter_vrs: set = set()
        self._by_type: Dict[type, set] = {Real: set(), Integer: set(), Boolean: set(), String: set()}
        self._real_attr: Dict[int, str] = {}          # vr -> attribute of a declared Real
        self._real_getters: Dict[Tuple[int, ...], Callable] = {}
        self._real_setters: Dict[Tuple[int, ...], Any] = {}
        self._real_in: List[str] = []
        self._real_out: List[str] = []
        self._signal = None
        #: values to try of each non-float parameter (measured dependencies must hold for all)
        self.parameter_domains: Dict[str, tuple] = {}
        self.parameter_classes: List[type] = []      # the dataclasses declared (FMU states check them)
        if not self.author:
            self.author = "shipfmu contributors"
        if not self.description:       # the model description's description: the class docstring
            self.description = " ".join((type(self).__doc__ or type(self).__name__).split())
        self.last_failure = None    # the exception of the last failed call, if any
        self._register_state()
        dedupe_sys_path(self.resources)

    # ---- declaration -------------------------------------------------------------------------
    def declare(self, name: str, causality: str, start: Any, description: str, tunable: bool = False) -> None:
        """Declare one scalar variable stored as attribute ``name``.

        ``causality`` is ``"input"``, ``"output"`` or ``"parameter"`` (``tunable`` parameters may
        be changed after initialization; :meth:`retune` applies them); the FMI type follows
        ``type(start)`` (float -> Real, int -> Integer, bool -> Boolean, str -> String).
        """
        kind = bool if isinstance(start, bool) else type(start)
        cls = _TYPES[kind]
        tunable = tunable or name in self.TUNABLE
        setattr(self, name, start)
        kw: Dict[str, Any] = {"description": description}
        if causality == "parameter":
            kw.update(causality=Fmi2Causality.parameter,
                      variability=Fmi2Variability.tunable if tunable else Fmi2Variability.fixed)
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
        _bind_weakly(var, self, name)
        self.register_variable(var)
        self._by_type[cls].add(var.value_reference)
        if causality == "parameter":
            self._parameter_vrs.add(var.value_reference)
            if tunable:
                self._tunable.add(name)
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

    def declare_parameters(self, cls) -> None:
        """Declare the FMU parameters of parameter dataclass ``cls`` (:func:`fmus.common.params.param`
        fields: name, start = default, ``"doc [unit]"``; parts flattened)."""
        for name, start, doc in fmu_parameters(cls):
            self.declare(name, "parameter", start, doc)
        self.parameter_domains.update(parameter_values(cls))
        self.parameter_classes.append(cls)

    def build_parameters(self, cls):
        """``cls`` made from the current values of its declared parameters (validated)."""
        return build(cls, lambda name: getattr(self, name))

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

    def retune(self) -> None:
        """Apply tunable parameters changed after initialization (default: rebuild the model,
        right for memoryless models; a model with state must override it)."""
        self.setup_model()

    def compute_outputs(self, t: float) -> None:  # pragma: no cover - abstract
        """Set every output attribute for time ``t`` from the state and current inputs."""
        raise NotImplementedError

    def advance(self, t: float, h: float) -> None:  # pragma: no cover - abstract
        """Advance the internal state from ``t`` to ``t + h`` with the current inputs."""
        raise NotImplementedError

    # ---- FMI callbacks -------------------------------------------------------------------------
    def setup_experiment(self, start_time, stop_time=None, tolerance=None):
        if self._state != rules.INSTANTIATED:
            return self._call_error(f"fmi2SetupExperiment: called in state '{self._state}'")
        self._t0 = float(start_time)
        self.time = self._t0
        self._step_index = 0

    def enter_initialization_mode(self):
        if self._rule(rules.check_transition, "fmi2EnterInitializationMode", self._state):
            self._state = rules.INITIALIZATION
            self._in_init = True

    def _initialize(self) -> None:
        """Build the model if a parameter changed, then the start state and outputs at t0."""
        if self._dirty_params or self.model is None:
            self.setup_model()
            self._built_from = self._parameter_key()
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
        if not self._rule(rules.check_transition, "fmi2ExitInitializationMode", self._state):
            return
        self._in_init = False
        try:
            self._initialize()
            self._check_outputs(self._t0)
        except Exception as exc:  # noqa: BLE001 - reported through the FMI logger
            self._in_init = True
            self._fail(exc, "initialization")
            self._flag()
            return
        self._state = rules.STEPPING

    def terminate(self):
        if self._rule(rules.check_transition, "fmi2Terminate", self._state):
            self._state = rules.TERMINATED

    def do_step(self, current_time: float, step_size: float) -> bool:
        if not self._rule(rules.check_step, self._state, current_time, step_size):
            return False
        try:
            if self._dirty_params:
                self.retune()
                self._built_from = self._parameter_key()
                self._dirty_params = False
            self._check_inputs()
            self.advance(float(current_time), float(step_size))
            self._step_index += 1
            self.time = float(current_time) + float(step_size)
            self.compute_outputs(self.time)
            self._stale_outputs = False
            self._check_outputs(self.time)
        except Exception as exc:  # noqa: BLE001
            self._fail(exc, f"t={current_time:g}")
            return False
        return True

    # ---- guards -------------------------------------------------------------------------------
    def _rule(self, check: Callable, *args) -> bool:
        """Run a rule check; a violation is logged and flagged (fmi2Error). True if allowed."""
        try:
            check(*args)
        except CallRuleError as exc:
            self._call_error(str(exc))
            return False
        return True

    def _flag(self) -> None:
        if self._signal is None:
            self._signal = ErrorSignal()
        self._signal.flag()

    def _call_error(self, message: str) -> None:
        """Log ``message`` at error level and make the current call return fmi2Error."""
        self.log(f"{self.instance_name} ({type(self).__name__}): {message}", Fmi2Status.error)
        self._flag()

    @property
    def error_count(self) -> int:
        """Calls answered with fmi2Error so far (rule violations and failed initializations)."""
        return 0 if self._signal is None else self._signal.count

    def _fail(self, exc: Exception, where: str) -> None:
        self.last_failure = exc
        msg = f"{self.instance_name} ({type(self).__name__}) {where}: {exc}"
        self.log(msg, Fmi2Status.error, PARAMETER_CATEGORY if isinstance(exc, ParameterError) else None)
        self.log(traceback.format_exc(), Fmi2Status.ok, category="logAll")


def _bind_weakly(var, owner, name: str) -> None:
    """Give ``var`` the getter and setter pythonfmu would (attribute ``name`` of ``owner``), through
    a weak reference: pythonfmu's own closures over ``owner`` make it a reference cycle, which only
    the cyclic garbage collector frees, long after fmi2FreeInstance."""
    ref = weakref.ref(owner)
    var.getter = lambda: getattr(ref(), name)
    var.setter = lambda value: setattr(ref(), name, value)
