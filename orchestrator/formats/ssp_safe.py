"""Hardened reading of SSP files: XML without DTDs or entities, zip members kept inside the folder.

* :func:`parse_xml` parses with defusedxml: DTDs (and so entity declarations, the billion-laughs
  bomb, external entities) are refused, nothing is fetched from the network. It also returns the
  namespace prefixes the document binds, so the import can insist on the literal ``ssd:``/
  ``ssc:``/``ssv:`` prefixes other engines need.
* :func:`extract_ssp` unpacks an ``.ssp`` zip after checking every member: no absolute paths,
  no ``..``, no drive letters, no symbolic links, a bounded total size.
Every problem is a :class:`~orchestrator.core.errors.BadInput` whose message starts with the file.
"""
from __future__ import annotations

import io
import stat
import zipfile
from pathlib import Path, PurePosixPath
from typing import Dict, Tuple
import xml.etree.ElementTree as ET

from orchestrator.core.errors import BadInput

#: refuse archives that unpack to more than this (zip bombs) [bytes]
MAX_UNPACKED = 4 * 1024 ** 3


def parse_xml(data: bytes, where: str) -> Tuple[ET.Element, Dict[str, str]]:
    """(root element, {namespace URI: prefix bound to it ("" for a default namespace)})."""
    import defusedxml
    from defusedxml.ElementTree import iterparse
    prefixes: Dict[str, str] = {}
    root = None
    try:
        for event, item in iterparse(io.BytesIO(data), events=("start-ns", "start"),
                                     forbid_dtd=True, forbid_entities=True, forbid_external=True):
            if event == "start-ns":
                prefixes.setdefault(item[1], item[0])
            elif root is None:
                root = item
    except defusedxml.DTDForbidden:
        raise BadInput(f"{where}: XML with a DTD (<!DOCTYPE ...>) is not accepted: entity "
                       "declarations could expand without bound (billion laughs)") from None
    except (defusedxml.EntitiesForbidden, defusedxml.ExternalReferenceForbidden) as exc:
        raise BadInput(f"{where}: XML entity declarations/external references are not accepted "
                       f"({type(exc).__name__})") from None
    except ET.ParseError as exc:
        raise BadInput(f"{where}: not well-formed XML: {exc}") from None
    if root is None:
        raise BadInput(f"{where}: empty XML document")
    return root, prefixes


def read_xml_file(path: Path, where: str) -> Tuple[ET.Element, Dict[str, str]]:
    try:
        data = Path(path).read_bytes()
    except OSError as exc:
        raise BadInput(f"{where}: cannot read {path}: {exc.strerror}") from None
    return parse_xml(data, where)


def _check_member(info: zipfile.ZipInfo, where: str) -> PurePosixPath:
    name = info.filename.replace("\\", "/")
    rel = PurePosixPath(name)
    if rel.is_absolute() or ".." in rel.parts or (rel.parts and ":" in rel.parts[0]):
        raise BadInput(f"{where}: archive member {info.filename!r} escapes the archive folder")
    if stat.S_ISLNK(info.external_attr >> 16):
        raise BadInput(f"{where}: archive member {info.filename!r} is a symbolic link")
    return rel


def extract_ssp(archive: Path, dest: Path) -> Path:
    """Unpack ``archive`` into ``dest`` (checked member by member); returns ``dest``."""
    where = str(archive)
    try:
        z = zipfile.ZipFile(archive)
    except (OSError, zipfile.BadZipFile) as exc:
        raise BadInput(f"{where}: not a readable .ssp (zip) archive: {exc}") from None
    with z:
        infos = z.infolist()
        members = [(_check_member(i, where), i) for i in infos]
        if sum(i.file_size for i in infos) > MAX_UNPACKED:
            raise BadInput(f"{where}: archive unpacks to more than {MAX_UNPACKED} bytes")
        root = dest.resolve()
        for rel, info in members:
            target = (root / rel).resolve()
            if root != target and root not in target.parents:
                raise BadInput(f"{where}: archive member {info.filename!r} escapes the archive folder")
            if info.is_dir():
                target.mkdir(parents=True, exist_ok=True)
                continue
            target.parent.mkdir(parents=True, exist_ok=True)
            with z.open(info) as src, open(target, "wb") as out:
                while True:
                    chunk = src.read(1 << 20)
                    if not chunk:
                        break
                    out.write(chunk)
    return dest


def inside(base: Path, ref: str, where: str) -> Path:
    """``base / ref`` resolved, refused if it leaves ``base`` (a file reference in an SSD)."""
    if "://" in ref and not ref.startswith("file:"):
        raise BadInput(f"{where}: {ref!r}: only relative file references are supported")
    rel = ref[len("file:"):] if ref.startswith("file:") else ref
    target = (base / rel).resolve()
    root = base.resolve()
    if root not in target.parents:
        raise BadInput(f"{where}: {ref!r} points outside the SSP folder")
    return target
