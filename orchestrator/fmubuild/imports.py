"""What an FMU's code imports, read from the sources (no import is executed).

:func:`import_closure` follows ``import`` / ``from ... import`` statements (also those inside
functions, which run lazily) from an FMU's main script through the package it bundles, and returns
the modules of that package reached. The build and the layout tests use it: every module of
``fmus/`` must be reached by some FMU (no tooling in the archives) and none may import
``orchestrator``.
"""
from __future__ import annotations

import ast
from pathlib import Path
from typing import Dict, Iterable, Set


def package_modules(package_dir: Path) -> Dict[str, Path]:
    """``dotted name -> file`` of every module under ``package_dir`` (named from its parent)."""
    root = package_dir.parent
    out: Dict[str, Path] = {}
    for path in sorted(package_dir.rglob("*.py")):
        if "__pycache__" in path.parts:
            continue
        parts = list(path.relative_to(root).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        out[".".join(parts)] = path
    return out


def imported_names(path: Path, module: str) -> Set[str]:
    """Every dotted name ``path`` imports (relative imports made absolute from ``module``)."""
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    names: Set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            names.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parts = package.split(".")[: len(package.split(".")) - (node.level - 1)]
                base = ".".join(parts + ([node.module] if node.module else []))
            names.add(base)
            names.update(f"{base}.{a.name}" for a in node.names)
    return names


def _known_prefixes(name: str, modules: Dict[str, Path]) -> Iterable[str]:
    parts = name.split(".")
    return (".".join(parts[:i]) for i in range(1, len(parts) + 1) if ".".join(parts[:i]) in modules)


def import_closure(scripts: Iterable[Path], package_dir: Path) -> Set[str]:
    """Modules of the package at ``package_dir`` reached from ``scripts`` (those that are in it)."""
    modules = package_modules(package_dir)
    by_path = {p.resolve(): m for m, p in modules.items()}
    stack = [by_path.get(Path(s).resolve(), Path(s).stem) for s in scripts]
    files = {m: modules.get(m, Path(s)) for m, s in zip(stack, scripts)}
    seen: Set[str] = set()
    while stack:
        mod = stack.pop()
        if mod in seen:
            continue
        seen.add(mod)
        for name in imported_names(files.get(mod, modules.get(mod)), mod):
            for dep in _known_prefixes(name, modules):
                files.setdefault(dep, modules[dep])
                stack.append(dep)
    return {m for m in seen if m in modules}


def foreign_imports(modules: Iterable[str], package_dir: Path, forbidden: str) -> Dict[str, Set[str]]:
    """``module -> names`` for the modules that import ``forbidden`` (a top-level package)."""
    files = package_modules(package_dir)
    out: Dict[str, Set[str]] = {}
    for mod in modules:
        bad = {n for n in imported_names(files[mod], mod) if n == forbidden or n.startswith(forbidden + ".")}
        if bad:
            out[mod] = bad
    return out
