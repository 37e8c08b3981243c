"""First-order wave excitation (fmus/environment/waves.py) against closed forms.

A fake database with a known transfer function X_j(chi, w) = c_j(part) w g_j(chi) e^{i phi_j}
stands in for the hydrodynamic database (same API: excitation(w, chi, part) -> (len(w), 6)
complex, paper phase convention), so F_j(t) of a one-component sea is a cosine known by hand.
"""
import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from fmus.common.params import ParameterError
from fmus.common.seastate import SeaState, SeaStateParams
from fmus.environment.waves import WaveExcitation

PHI = np.array([0.3, -1.2, 2.0, 0.7, -2.5, 1.4])          # arg X_j [rad]
MAG = {"total": np.array([2e5, 1e5, 8e5, 3e6, 5e7, 4e6]),   # |X_j| / w [N s/m, N s]
       "diffraction": np.array([5e4, 3e4, 2e5, 1e6, 1e7, 9e5])}


def shape(chi):
    """Heading dependence g_j(chi): surge/heave/pitch even, sway/roll/yaw odd in chi."""
    return np.array([math.cos(chi), math.sin(chi), 1.0 + 0.5 * math.cos(chi),
                     math.sin(chi), math.cos(chi), math.sin(2 * chi)])


class FakeDB:
    def __init__(self):
        self.calls = []

    def transfer(self, w, chi, part):
        return MAG[part][None, :] * np.asarray(w)[:, None] * shape(chi)[None, :] * np.exp(1j * PHI)

    def excitation(self, w, chi, part="total"):
        self.calls.append((float(chi), part))
        return self.transfer(w, chi, part)


def one_component_sea(beta=0.4, seed=4):
    return SeaState(SeaStateParams(Hs=3.0, w0=0.69, wave_seed=seed, n_waves=1, dw=0.9, beta_wave=beta))


def closed_form(sea, X, t, x, y):
    """F_j = |X_j| A cos(w t + eps - k (x cos b + y sin b) + arg X_j) for the single component."""
    A, w, e, k = sea.amp[0], sea.omega[0], sea.phase[0], sea.k[0]
    s = x * math.cos(sea.params.beta_wave) + y * math.sin(sea.params.beta_wave)
    return np.abs(X) * A * np.cos(w * t + e - k * s + np.angle(X))


def test_one_component_closed_form_at_grid_headings():
    sea = one_component_sea()
    db = FakeDB()
    exc = WaveExcitation(sea, db, "total", n_headings=72)
    for m, t, x, y in [(0, 0.0, 0.0, 0.0), (5, 3.7, 40.0, -15.0), (40, 123.4, -300.0, 55.0)]:
        chi = m * 2 * math.pi / 72
        psi = sea.params.beta_wave - chi
        F, zeta = exc.evaluate(t, x, y, psi)
        X = db.transfer(sea.omega, chi, "total")[0]
        # magnitudes up to 5e7 N: round-off of cos/exp products ~1e-16 relative
        assert_allclose(F, closed_form(sea, X, t, x, y), rtol=1e-9, atol=1e-6 * np.abs(X).max())
        assert_allclose(zeta, sea.elevation(x, y, t), rtol=0, atol=1e-12)


def test_force_amplitude_is_transfer_times_wave_amplitude():
    sea = one_component_sea(beta=0.0)
    db = FakeDB()
    exc = WaveExcitation(sea, db, "total")
    w = sea.omega[0]
    t = np.linspace(0.0, 2 * math.pi / w, 2001)          # one period, 2000 intervals
    F = np.array([exc.evaluate(ti, 0.0, 0.0, -math.radians(30))[0] for ti in t])
    expected = np.abs(db.transfer(sea.omega, math.radians(30), "total")[0]) * sea.amp[0]
    # sampled maximum of a cosine: 1 - cos(pi/2000) = 1.2e-6 low at worst
    assert_allclose(F.max(axis=0), expected, rtol=2e-6)


def test_linear_interpolation_between_headings():
    sea = one_component_sea()
    db = FakeDB()
    exc = WaveExcitation(sea, db, "total", n_headings=36)
    d = 2 * math.pi / 36
    chi = 7.3 * d
    X = 0.7 * db.transfer(sea.omega, 7 * d, "total")[0] + 0.3 * db.transfer(sea.omega, 8 * d, "total")[0]
    F, _ = exc.evaluate(2.0, 10.0, 5.0, sea.params.beta_wave - chi)
    assert_allclose(F, closed_form(sea, X, 2.0, 10.0, 5.0), rtol=1e-9, atol=1e-6 * np.abs(X).max())


def test_interpolation_error_converges_second_order():
    sea = one_component_sea()
    db = FakeDB()
    chis = np.linspace(0.0, 2 * math.pi, 97)[:-1] + 0.01
    times = (0.0, 1.0, 2.0, 3.0)
    errs = []
    for n in (36, 72, 144):
        exc = WaveExcitation(sea, db, "total", n_headings=n)
        err = 0.0
        for chi in chis:
            X = db.transfer(sea.omega, chi, "total")[0]
            for t in times:
                F = exc.evaluate(t, 0.0, 0.0, sea.params.beta_wave - chi)[0]
                err = max(err, np.abs(F - closed_form(sea, X, t, 0.0, 0.0)).max())
        errs.append(err)
    # halving the step divides the worst error of linear interpolation by ~4 (smooth g_j(chi))
    assert errs[1] < errs[0] / 3 and errs[2] < errs[1] / 3


def test_heading_interpolation_is_periodic():
    sea = one_component_sea()
    exc = WaveExcitation(sea, FakeDB(), "total", n_headings=72)
    beta = sea.params.beta_wave
    a = exc.evaluate(5.0, 1.0, 2.0, 0.3)[0]
    for psi in (0.3 + 2 * math.pi, 0.3 - 4 * math.pi):
        assert_allclose(exc.evaluate(5.0, 1.0, 2.0, psi)[0], a, rtol=1e-12, atol=1e-3)
    # continuous across chi = 0 (= 2 pi): both sides tend to the chi = 0 value
    eps = 1e-9
    left = exc.evaluate(5.0, 1.0, 2.0, beta - (2 * math.pi - eps))[0]
    right = exc.evaluate(5.0, 1.0, 2.0, beta - eps)[0]
    at0 = exc.evaluate(5.0, 1.0, 2.0, beta)[0]
    scale = np.abs(at0).max()
    assert_allclose(left, at0, atol=1e-6 * scale)
    assert_allclose(right, at0, atol=1e-6 * scale)


def test_wave_phase_taken_at_the_ship_position():
    sea = one_component_sea(beta=0.9)
    exc = WaveExcitation(sea, FakeDB(), "total")
    lam = 2 * math.pi / sea.k[0]
    F0, z0 = exc.evaluate(3.0, 10.0, 20.0, 0.2)
    # one wavelength further along the wave direction: the same phase
    F1, z1 = exc.evaluate(3.0, 10.0 + lam * math.cos(0.9), 20.0 + lam * math.sin(0.9), 0.2)
    assert_allclose(F1, F0, rtol=1e-8, atol=1e-6 * np.abs(F0).max())
    assert_allclose(z1, z0, atol=1e-9)
    # perpendicular to it: the same phase (long-crested sea)
    F2, _ = exc.evaluate(3.0, 10.0 - 77.0 * math.sin(0.9), 20.0 + 77.0 * math.cos(0.9), 0.2)
    assert_allclose(F2, F0, rtol=1e-8, atol=1e-6 * np.abs(F0).max())


def test_diffraction_option_splits_per_mode():
    """"diffraction": total excitation in X, Y, N (the mesh carries no horizontal wave pressure),
    diffraction only in Z, K, M (where the mesh buoyancy carries the Froude-Krylov part)."""
    sea = one_component_sea()
    db = FakeDB()
    exc = WaveExcitation(sea, db, "diffraction", n_headings=72)
    assert {part for _, part in db.calls} == {"total", "diffraction"}
    psi = sea.params.beta_wave - 10 * 2 * math.pi / 72
    F, _ = exc.evaluate(1.5, 0.0, 0.0, psi)
    chi = 10 * 2 * math.pi / 72
    X = db.transfer(sea.omega, chi, "total")[0]
    X[[2, 3, 4]] = db.transfer(sea.omega, chi, "diffraction")[0][[2, 3, 4]]
    assert_allclose(F, closed_form(sea, X, 1.5, 0.0, 0.0), rtol=1e-9, atol=1e-6 * np.abs(X).max())
    F_total, _ = WaveExcitation(sea, FakeDB(), "total", n_headings=72).evaluate(1.5, 0.0, 0.0, psi)
    assert_allclose(F[[0, 1, 5]], F_total[[0, 1, 5]], rtol=1e-12)


def test_head_and_following_seas_have_no_sway_roll_yaw_for_a_symmetric_database():
    sea = SeaState(SeaStateParams(wave_seed=2, beta_wave=0.0))
    exc = WaveExcitation(sea, FakeDB(), "total")
    for psi in (0.0, math.pi):
        for t in (0.0, 7.0, 55.5):
            F, _ = exc.evaluate(t, 3.0, -2.0, psi)
            big = np.abs(F[[0, 2, 4]]).max()
            # sin(chi) of the fake database is ~1e-16 at chi = pi
            assert np.all(np.abs(F[[1, 3, 5]]) <= 1e-12 * big)


def test_zero_wave_height_gives_zero_loads():
    exc = WaveExcitation(SeaState(SeaStateParams(Hs=0.0)), FakeDB(), "total")
    F, zeta = exc.evaluate(12.0, 1.0, 1.0, 0.5)
    assert np.all(F == 0.0) and zeta == 0.0


def test_full_sea_elevation_matches_seastate():
    sea = SeaState(SeaStateParams(wave_seed=9, beta_wave=0.25))
    exc = WaveExcitation(sea, FakeDB(), "total")
    for t, x, y in [(0.0, 0.0, 0.0), (13.3, 120.0, -40.0), (600.0, -5.0, 7.0)]:
        # components below 1e-16 of the largest amplitude (2.5e-1 m) are dropped: < 1e-14 m
        assert_allclose(exc.evaluate(t, x, y, 0.1)[1], sea.elevation(x, y, t), rtol=0, atol=1e-12)


def test_without_database_only_elevation():
    sea = SeaState(SeaStateParams(wave_seed=9))
    F, zeta = WaveExcitation(sea, None, "total").evaluate(4.0, 0.0, 0.0, 0.0)
    assert np.all(F == 0.0)
    assert_allclose(zeta, sea.elevation(0.0, 0.0, 4.0), atol=1e-12)


def test_bad_options_are_rejected():
    sea = one_component_sea()
    with pytest.raises(ParameterError) as err:
        WaveExcitation(sea, FakeDB(), "froude-krylov")
    assert err.value.field == "wave_force"
    with pytest.raises(ParameterError) as err:
        WaveExcitation(sea, FakeDB(), "total", n_headings=2)
    assert err.value.field == "n_headings"


def test_database_shape_is_checked():
    class Bad(FakeDB):
        def excitation(self, w, chi, part="total"):
            return super().excitation(w, chi, part)[:, :3]
    with pytest.raises(ValueError, match="shape"):
        WaveExcitation(one_component_sea(), Bad(), "total")
