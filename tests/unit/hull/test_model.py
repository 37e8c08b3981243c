"""Hull equations of motion: equilibrium, steady surge, 3-DOF vs constrained 6-DOF, divergence."""
from collections import namedtuple

import numpy as np
import pytest
from numpy.testing import assert_allclose

from fmus.common.seastate import SeaStateParams
from fmus.hull.model import DivergenceError, HullModel
from fmus.hull.params import HullParams
from fmus.hull.radiation import HydroCoefficients, load_hydro

RM = namedtuple("RM", "k l A B C")
CALM = SeaStateParams(Hs=0.0)


def synthetic_hydro(entries=((0, 0), (1, 1), (5, 1), (1, 5), (5, 5), (3, 1), (2, 0))):
    """A_inf and 2nd-order memory models of plausible size (tests must not need the database)."""
    A_inf = np.diag([0.1, 0.6, 1.0, 0.2, 0.8, 0.6]) * np.array([1, 1, 1, 60, 700, 700]) * 9.84e6
    A_inf[1, 5] = A_inf[5, 1] = 3e7
    models = [RM(k, l, np.array([[0.0, 1.0], [-1.0, -0.9]]), np.array([0.0, 1.0]),
                 np.array([0.0, 2e6 * (1 + k + l)])) for k, l in entries]
    return HydroCoefficients(A_inf, tuple(models), "synthetic")


def run(model, x, tau, t_end, h=0.05):
    for k in range(int(round(t_end / h))):
        x = model.step(k * h, h, x, tau)
    return x


def test_calm_water_equilibrium_600s():
    model = HullModel(HullParams(), CALM, load_hydro("auto"))
    x = run(model, model.initial(np.zeros(12)), np.zeros(6), 600.0)
    # the block sums give V = 9600 m^3 exactly at draft 4.8 m; what is left is rounding of
    # rho g V - m g (~1e-9 relative): offsets below 1 micrometre / 1 nanoradian
    assert np.all(np.abs(x[:3]) < 1e-6) and np.all(np.abs(x[3:6]) < 1e-9)
    assert np.all(np.abs(x[6:12]) < 1e-8)


@pytest.mark.parametrize("mode", ["6dof", "3dof"])
def test_constant_surge_force_gives_F_over_m_bu(mode):
    F = 2.0e7
    model = HullModel(HullParams(mode=mode), CALM, synthetic_hydro())
    x = run(model, model.initial(np.zeros(12)), np.array([F, 0, 0, 0, 0, 0]), 300.0)
    # slowest transient: the moving average (T_f = 20 s) that feeds the memory; after 300 s
    # dnu ~ 2 m/s * exp(-15) = 6e-7 m/s, so the memory force has died out
    assert_allclose(x[6], F / (9.84e6 * 1.0), rtol=1e-6)
    assert_allclose(x[7:12], 0.0, atol=1e-7)


def constrained_6dof_rates(m6, t, x, tau):
    """6-DOF rates with heave, roll, pitch held at zero by Lagrange-multiplier constraint forces."""
    dx = m6.derivatives(t, x, tau).copy()
    f = m6.M @ dx[6:12]                     # the unconstrained force balance M nu' = f
    E = np.zeros((3, 6))
    E[[0, 1, 2], [2, 3, 4]] = 1.0
    Mi = np.linalg.inv(m6.M)
    lam = np.linalg.solve(E @ Mi @ E.T, E @ Mi @ f)
    dx[6:12] = Mi @ (f - E.T @ lam)
    dx[[2, 3, 4]] = 0.0
    return dx


def test_3dof_equals_6dof_held_at_zero():
    hydro = synthetic_hydro()
    sea = SeaStateParams(Hs=5.0)
    m6 = HullModel(HullParams(mode="6dof"), sea, hydro)
    m3 = HullModel(HullParams(mode="3dof"), sea, hydro)
    assert m3.n_state + 4 == m6.n_state   # the (3,1) and (2,0) entries only exist in 6-DOF
    rng = np.random.default_rng(11)
    tau = np.array([3e7, 2e6, 1e8, 5e7, -4e7, 3e8])
    for t in (0.0, 7.3, 41.0):
        eta_nu = np.array([10, -4, 0, 0, 0, 0.3, 2.0, 0.4, 0, 0, 0, 0.02]) * rng.uniform(0.5, 1.5, 12)
        x3 = m3.initial(eta_nu)
        x3[12:18] = x3[6:12] * 0.9
        x3[18:] = rng.normal(size=m3.radiation.n) * 0.1
        x6 = np.concatenate([x3, np.zeros(4)])
        r6 = m6.restoring(t, x6[:6])
        assert_allclose(r6[[0, 1, 5]], 0.0, atol=1e-6 * np.abs(r6).max())   # no surge/sway/yaw part
        d6 = constrained_6dof_rates(m6, t, x6, tau)
        d3 = m3.derivatives(t, x3, tau)
        assert_allclose(d3, d6[:m3.n_state], rtol=1e-10, atol=1e-12)


def test_3dof_trajectory_equals_constrained_6dof():
    from fmus.common.integrators import integrate
    hydro = synthetic_hydro()
    m6 = HullModel(HullParams(mode="6dof"), CALM, hydro)
    m3 = HullModel(HullParams(mode="3dof"), CALM, hydro)
    tau = np.array([3e7, 2e6, 0, 0, 0, 3e8])
    x3 = m3.initial(np.array([1, 9, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0.0]))
    x6 = np.concatenate([x3, np.zeros(4)])
    for k in range(200):
        x3 = m3.step(k * 0.05, 0.05, x3, tau)
        x6 = integrate(lambda t, x: constrained_6dof_rates(m6, t, x, tau), k * 0.05, x6, 0.05, 1,
                       m3.params.method)
    # identical equations, rounding only
    assert_allclose(x3, x6[:m3.n_state], rtol=1e-9, atol=1e-9)


def test_divergence_is_reported():
    model = HullModel(HullParams(), CALM)
    x = model.initial(np.zeros(12))
    with pytest.raises(DivergenceError, match="phi"):
        run(model, x, np.array([0, 0, 0, 1e12, 0, 0]), 10.0)


def test_fast_memory_pole_raises_sub_steps():
    """A memory pole at -60 1/s would make heun unstable at 0.05 s (h lambda = -3): sub-stepped."""
    fast = RM(2, 2, np.array([[-60.0]]), np.array([1.0]), np.array([1e7]))
    model = HullModel(HullParams(), CALM, HydroCoefficients(np.zeros((6, 6)), (fast,), "synthetic"))
    assert model.stable_sub_steps(0.05) == 6
    eta_nu = np.zeros(12)
    eta_nu[8] = 0.5
    x = run(model, model.initial(eta_nu), np.zeros(6), 20.0)
    assert abs(x[2]) < 0.05 and np.all(np.isfinite(x))
