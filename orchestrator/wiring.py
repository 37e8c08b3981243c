"""Load a JSON wiring file into a validated :class:`~orchestrator.system.System`.

Steps (each failure is a :class:`~orchestrator.errors.BadInput` whose message starts with the
file and the entry): parse JSON (NaN/Infinity rejected), validate against
``ssp/wiring.schema.json``, check the experiment, resolve each component's FMU (a built name via
:func:`orchestrator.build.ensure_built`, which builds missing or stale FMUs, or a ``.fmu`` path
relative to the wiring file), read its modelDescription, then check parameters, connections and
record patterns against the FMU variables (:mod:`orchestrator.wiring_checks`) and the connection
graph for algebraic loops (:mod:`orchestrator.graph`). Format: ssp/README.md.
"""
from __future__ import annotations

import hashlib
import json
import math
from pathlib import Path
from typing import Any, Dict, Optional

from .errors import BadInput
from .model import read_model
from .system import ALGORITHMS, Component, Experiment, System
from . import wiring_checks as checks

SCHEMA_PATH = Path(__file__).resolve().parents[1] / "ssp" / "wiring.schema.json"
_SCHEMA: Optional[dict] = None


def _schema() -> dict:
    global _SCHEMA
    if _SCHEMA is None:
        _SCHEMA = json.loads(SCHEMA_PATH.read_text())
    return _SCHEMA


def _reject_constant(name: str):
    raise ValueError(f"{name} is not valid JSON")


def _finite_float(text: str) -> float:
    value = float(text)
    if not math.isfinite(value):
        raise ValueError(f"number {text} overflows a double")
    return value


def parse_json(text: str, where: str) -> Any:
    """JSON with NaN, Infinity and overflowing numbers rejected."""
    try:
        return json.loads(text, parse_constant=_reject_constant, parse_float=_finite_float)
    except json.JSONDecodeError as exc:
        raise BadInput(f"{where}: invalid JSON: {exc.msg} at line {exc.lineno} column {exc.colno}") from None
    except ValueError as exc:
        raise BadInput(f"{where}: invalid JSON: {exc}") from None


def validate_schema(doc: Any, where: str, schema: Optional[dict] = None) -> None:
    """Check ``doc`` against ``schema`` (default: the wiring schema); the best-matching error as
    one BadInput line ``<where>: <path>: <message>``."""
    import jsonschema
    validator = jsonschema.Draft202012Validator(_schema() if schema is None else schema)
    error = jsonschema.exceptions.best_match(validator.iter_errors(doc))
    if error is not None:
        loc = "".join(f"[{p}]" if isinstance(p, int) else f".{p}" for p in error.absolute_path)
        raise BadInput(f"{where}: {loc.lstrip('.') or '(top level)'}: {error.message}")


def check_experiment(exp: Experiment, where: str) -> Experiment:
    """Finite start/stop/step, step > 0, stop > start, a known algorithm."""
    for key in ("start", "stop", "step"):
        value = getattr(exp, key)
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise BadInput(f"{where}: experiment.{key} = {value!r} must be a finite number")
    if exp.step <= 0:
        raise BadInput(f"{where}: experiment.step = {exp.step!r} must be > 0")
    if exp.stop <= exp.start:
        raise BadInput(f"{where}: experiment.stop = {exp.stop!r} must be > start = {exp.start!r}")
    if exp.algorithm not in ALGORITHMS:
        raise BadInput(f"{where}: experiment.algorithm = {exp.algorithm!r} must be one of {', '.join(ALGORITHMS)}")
    return Experiment(float(exp.start), float(exp.stop), float(exp.step), exp.algorithm)


def resolve_fmu(ref: str, base: Path, where: str) -> Path:
    """A ``.fmu`` path relative to ``base`` (must exist) or a built name (built if needed)."""
    if ref.endswith(".fmu"):
        path = (base / ref).resolve()
        if not path.is_file():
            raise BadInput(f"{where}: FMU file not found: {path}")
        return path
    from .build import ensure_built
    try:
        return ensure_built(ref)
    except BadInput as exc:
        raise BadInput(f"{where}: {exc}") from None


def load_wiring(path) -> System:
    """Read, validate and resolve the wiring file at ``path`` (see module docstring).

    An SSP system (``.ssp`` archive, ``.ssd`` file or a folder holding one) is read by
    :func:`orchestrator.ssp_import.load_ssp`, which applies the same checks.
    """
    path = Path(path)
    where = str(path)
    if path.suffix.lower() in (".ssp", ".ssd") or path.is_dir():
        from .ssp_import import load_ssp
        return load_ssp(path)
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise BadInput(f"{where}: cannot read wiring file: {exc.strerror}") from None
    doc = parse_json(raw.decode("utf-8", errors="replace"), where)
    return system_from_dict(doc, path.resolve().parent, where, hashlib.sha256(raw).hexdigest(), path)


def system_from_dict(doc: Dict[str, Any], base: Path, where: str = "<wiring>",
                     sha256: str = "", path: Optional[Path] = None) -> System:
    """Validate a wiring document already parsed from JSON (``base``: folder for .fmu paths)."""
    validate_schema(doc, where)
    exp = check_experiment(Experiment(**doc.get("experiment", {})), where)
    sets = doc.get("parameter_sets", {})
    components = {}
    for inst, spec in doc["components"].items():
        entry = f"{where}: components.{inst}"
        model = read_model(resolve_fmu(spec["fmu"], base, f"{entry}.fmu"))
        params = checks.component_parameters(inst, spec, sets, model, where)
        components[inst] = Component(inst, spec["fmu"], model.path, model, params,
                                     tuple(spec.get("parameter_sets", ())))
    conns = checks.connections(doc.get("connections", []), components, where)
    record = checks.record(doc.get("record"), components, where)
    system = System(doc["name"], path, sha256, exp, components, tuple(conns), tuple(record),
                    {k: dict(v) for k, v in sets.items()})
    from .graph import plan
    plan(system, where)  # raises BadInput on an algebraic loop
    return system
