"""The hull: 6-DOF rigid body with block-mesh hydrostatics and radiation memory (docs/hull.md).

Physics modules (no FMI): params, blockmesh, hydrostatics, gz, radiation, model; the FMU wrapper
is hull_fmu (class Hull); the hydrodynamic database is the hydrodb subpackage.
"""
