"""Fixed-step explicit integrators, separate from the models.

A model provides ``derivatives(t, x) -> x_dot`` (inputs bound by the caller and held
constant over the step). Time inside a step is ``t + c_i h``; callers compute ``t`` as
``t0 + k*h`` from an integer counter. No FMI imports.
"""
from __future__ import annotations

from typing import Callable

import numpy as np

Derivatives = Callable[[float, np.ndarray], np.ndarray]


def rk4_step(f: Derivatives, t: float, x: np.ndarray, h: float) -> np.ndarray:
    """One classical 4th-order Runge-Kutta step from t to t + h."""
    k1 = f(t, x)
    k2 = f(t + 0.5 * h, x + 0.5 * h * k1)
    k3 = f(t + 0.5 * h, x + 0.5 * h * k2)
    k4 = f(t + h, x + h * k3)
    return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)


def heun_step(f: Derivatives, t: float, x: np.ndarray, h: float) -> np.ndarray:
    """One 2nd-order Heun (explicit trapezoid) step from t to t + h."""
    k1 = f(t, x)
    k2 = f(t + h, x + h * k1)
    return x + 0.5 * h * (k1 + k2)


def euler_step(f: Derivatives, t: float, x: np.ndarray, h: float) -> np.ndarray:
    """One explicit Euler step (1st order; for convergence studies only)."""
    return x + h * f(t, x)


METHODS = {"rk4": rk4_step, "heun": heun_step, "euler": euler_step}


def integrate(f: Derivatives, t: float, x: np.ndarray, h: float, n_sub: int,
              method: str = "rk4") -> np.ndarray:
    """Advance x from t to t + h in ``n_sub`` equal sub-steps; sub-step k starts at t + k*h/n_sub."""
    step = METHODS[method]
    dt = h / n_sub
    for k in range(n_sub):
        x = step(f, t + k * dt, x, dt)
    return x
