"""Relative flow (wind or current) seen by the ship, in the horizontal plane.

Conventions (docs/environment.md "Angles"): a flow of speed ``V`` [m/s] has a direction
``beta`` [rad] measured like a heading (from north towards east) that the flow TRAVELS TOWARDS,
the same convention as ``beta_wave``; ``beta = 0`` with the ship heading north (``psi = 0``) is
a following wind or current. The ship's velocity over ground in body axes is ``(u, v)``
[m/s] (the hull's outputs); roll and pitch are neglected for these loads (horizontal plane).

The flow velocity relative to the ship in body axes is::

    w_x = V cos(beta - psi) - u,   w_y = V sin(beta - psi) - v,   V_r = |w|

and the relative angle ``gamma_r = atan2(-w_y, -w_x)`` in (-pi, pi] is the relative bearing the
flow COMES FROM: 0 on the bow (head wind / head current), +pi/2 from starboard, -pi/2 from port,
pi from astern (a clockwise-positive relative bearing, as seen from above with z down). Note that
MSS (Fossen) uses the opposite sign, gamma_MSS = -gamma_r. No FMI imports.
"""
from __future__ import annotations

import math


def relative_flow(V: float, beta: float, psi: float, u: float, v: float):
    """Relative flow ``(V_r [m/s], gamma_r [rad], w_x [m/s], w_y [m/s])`` in body axes.

    ``V`` flow speed over ground, ``beta`` direction it travels towards [rad], ``psi`` heading
    [rad], ``u, v`` ship velocity over ground in body axes [m/s]. ``gamma_r`` is 0 when the
    relative speed is zero (every load is then zero anyway).
    """
    a = beta - psi
    w_x = V * math.cos(a) - u
    w_y = V * math.sin(a) - v
    V_r = math.hypot(w_x, w_y)
    gamma_r = math.atan2(0.0 - w_y, -w_x) if V_r > 0.0 else 0.0  # 0.0 - w_y: no -0.0, so (-pi, pi]
    return V_r, gamma_r, w_x, w_y
