"""The binary of a whole-system FMU (``export-fmu``): a small C shim in front of the toolbox runtime.

fmu-manipulation-toolbox 2.0 puts its container runtime in the container FMU as
``binaries/linux64/<modelIdentifier>.so``. :func:`install` renames it ``container_runtime.so``
and puts the shim (``container_c/``, C99 with libdl, compiled here with the system C compiler)
in its place. The shim loads the runtime beside it and forwards every FMI 2.0 call, except
that it (design: ``container_c/shim.c``; measurements: docs/fmi-tools.md section 7)

* refuses with fmi2Error, the reason logged, a ``fmi2DoStep`` that does not start at the
  container's time or does not end on its grid ``t0 + k * step`` (``step`` read from
  ``resources/container.txt``), where the runtime answered fmi2OK with outputs of another time;
* keeps the host's tolerance from the runtime, which would use it as its time tolerance;
* gives the host's logger every message with ``#`` escaped as ``##`` (FMI 2.0 reserves ``#``
  for variable references), the runtime's start-up banners ("Solver configure....", logged at
  fmi2Error on every instantiation) at fmi2OK, and each message the category of its status.

Steps that are multiples of the inner step reach the runtime unchanged: the container computes
what it computed without the shim, to the last bit. The Windows binary (``binaries/win64``) is
the toolbox's runtime as it is (no shim is built for it). Compiled once per source hash into
``<build>/container-shim/``.
"""
from __future__ import annotations

import hashlib
import shutil
import subprocess
from pathlib import Path

from orchestrator.core.errors import BadInput
from orchestrator.core.paths import build_root
from orchestrator.fmubuild.loader import SOURCE_DIR as LOADER_DIR, compiler

SOURCE_DIR = Path(__file__).resolve().parent / "container_c"
SHIM_C = ("shim.c", "shim_fwd.c", "shim_log.c", "shim_step.c")
SHARED_C = ("uri.c", "logtext.c")                    # from loader_c/
SOURCES = tuple(SOURCE_DIR / f for f in (*SHIM_C, "shim.h")) + tuple(
    LOADER_DIR / f for f in (*SHARED_C, "uri.h", "logtext.h", "fmi2_min.h"))
CFLAGS = ("-std=c99", "-O2", "-Wall", "-Wextra", "-fPIC", "-fvisibility=hidden", "-shared")
RUNTIME_NAME = "container_runtime.so"                # must match RUNTIME_LIB in container_c/shim.h
OUT_DIR = build_root() / "container-shim"


def source_hash() -> str:
    """12 hex digits over the shim's sources and flags."""
    h = hashlib.sha256(" ".join(CFLAGS).encode())
    for src in SOURCES:
        h.update(src.name.encode() + b"\0" + src.read_bytes())
    return h.hexdigest()[:12]


def shim_library(out_dir: Path = OUT_DIR) -> Path:
    """``out_dir/shim-<hash>.so``, compiled if missing; BadInput (one line) without a compiler."""
    cc = compiler()
    if cc is None:
        raise BadInput("no C compiler (cc or gcc) on PATH: export-fmu builds the container's binary; "
                       "install one (Debian: apt-get install gcc)")
    lib = Path(out_dir) / f"shim-{source_hash()}.so"
    if not lib.is_file():
        lib.parent.mkdir(parents=True, exist_ok=True)
        tmp = lib.with_name(lib.name + ".tmp")
        files = [str(SOURCE_DIR / f) for f in SHIM_C] + [str(LOADER_DIR / f) for f in SHARED_C]
        r = subprocess.run([cc, *CFLAGS, f"-I{LOADER_DIR}", "-o", str(tmp), *files, "-ldl", "-pthread", "-lm"],
                           capture_output=True, text=True)
        if r.returncode != 0:
            raise BadInput(f"compiling the container shim failed: {' '.join(r.stderr.split())[:400]}")
        tmp.replace(lib)
    return lib


def install(fmu_dir: Path, identifier: str) -> Path:
    """In the unpacked container ``fmu_dir``: the toolbox's ``binaries/linux64/<identifier>.so``
    becomes ``container_runtime.so`` and the shim takes its name. Returns the shim's path."""
    bindir = Path(fmu_dir) / "binaries" / "linux64"
    binary = bindir / f"{identifier}.so"
    if not binary.is_file():
        raise BadInput(f"export-fmu: the toolbox wrote no {binary.relative_to(fmu_dir)}")
    binary.replace(bindir / RUNTIME_NAME)
    shutil.copyfile(shim_library(), binary)
    return binary
