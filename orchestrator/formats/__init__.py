"""File formats: the JSON wiring file and its checks, SSP 1.0 read/write (safe XML), OSP-IS.

:mod:`~orchestrator.formats.wiring` turns a wiring document into a validated System
(:mod:`~orchestrator.formats.wiring_checks` checks entries against the FMU variables);
``ssp_read``/``ssp_import`` read an SSP system into the same document, ``ssp_ssd``/``ssp_export``
write one, ``ssp_safe``/``ssp_xml`` are the archive and XML helpers, ``osp`` the OSP-IS files.
Imports the core only; it never builds FMUs (a built name is resolved by a callable passed in,
see :mod:`orchestrator.session.loading`).
"""
