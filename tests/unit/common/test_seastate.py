"""Sea state (fmus/common/seastate.py): MPM spectrum, the random realization, the elevation.

Closed-form references: S(w) = A/w^5 exp(-B/w^4) with A = 5/16 Hs^2 w0^4, B = 5/4 w0^4 has
dS/dw = 0 at w0 and integral Hs^2/16 (docs/environment.md).
"""
import math

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal
from scipy.integrate import quad
from scipy.signal import welch

from fmus.common.params import ParameterError
from fmus.common.seastate import SeaState, SeaStateParams, mpm_spectrum


def S(w, Hs=5.0, w0=0.69):
    return float(mpm_spectrum(np.array([w]), Hs, w0)[0])


@pytest.mark.parametrize("Hs, w0", [(5.0, 0.69), (2.0, 1.1), (8.0, 0.45)])
def test_spectrum_peak_at_w0(Hs, w0):
    w = np.linspace(0.2 * w0, 3.0 * w0, 200001)   # grid step 1.4e-5 w0
    peak = w[np.argmax(mpm_spectrum(w, Hs, w0))]
    assert abs(peak - w0) <= 2e-5 * w0            # one grid step either side


@pytest.mark.parametrize("Hs, w0", [(5.0, 0.69), (2.0, 1.1), (8.0, 0.45)])
def test_spectrum_integral_is_m0(Hs, w0):
    m0, _ = quad(lambda w: S(w, Hs, w0), 0.0, np.inf, limit=200)
    assert_allclose(m0, Hs**2 / 16.0, rtol=1e-8)  # quad's own accuracy is ~1e-10 here


def test_spectrum_value_paper_sea():
    # docs/environment.md: S(0.69) = 3.244 m^2 s for Hs = 5 m, w0 = 0.69 rad/s (4 digits)
    assert_allclose(S(0.69), 3.244, atol=5e-4)
    assert S(0.0) == 0.0


@pytest.mark.parametrize("seed", [0, 1, 2, 7, 123])
def test_realized_variance_within_half_percent(seed):
    sea = SeaState(SeaStateParams(wave_seed=seed))
    assert_allclose(sea.variance(), 5.0**2 / 16.0, rtol=5e-3)


def test_frequencies_inside_their_bins():
    p = SeaStateParams(wave_seed=3, n_waves=650, dw=0.01)
    sea = SeaState(p)
    i = np.arange(p.n_waves)
    assert np.all(sea.omega >= i * p.dw) and np.all(sea.omega < (i + 1) * p.dw)
    assert np.all((sea.phase >= 0.0) & (sea.phase < 2.0 * np.pi))
    assert_allclose(sea.amp, np.sqrt(2.0 * mpm_spectrum(sea.omega, p.Hs, p.w0) * p.dw), rtol=1e-15)
    assert_allclose(sea.k, sea.omega**2 / 9.81, rtol=1e-15)


def test_same_seed_same_sea_different_seed_different_sea():
    a, b, c = (SeaState(SeaStateParams(wave_seed=s)) for s in (5, 5, 6))
    for name in ("omega", "phase", "amp", "k"):
        assert_array_equal(getattr(a, name), getattr(b, name))
    assert a.elevation(12.0, -3.0, 17.25) == b.elevation(12.0, -3.0, 17.25)   # to the last bit
    assert not np.any(a.phase == c.phase)
    assert abs(a.elevation(0.0, 0.0, 10.0) - c.elevation(0.0, 0.0, 10.0)) > 1e-6


def test_elevation_against_hand_sum():
    sea = SeaState(SeaStateParams(wave_seed=11, n_waves=40, dw=0.05, beta_wave=0.7))
    for X, Y, t in [(0.0, 0.0, 0.0), (35.0, -12.0, 4.5), (-80.0, 240.0, 301.0)]:
        s = X * math.cos(0.7) + Y * math.sin(0.7)
        hand = sum(A * math.cos(w * t + e - k * s)
                   for A, w, e, k in zip(sea.amp, sea.omega, sea.phase, sea.k))
        # 40 terms of O(0.3 m): round-off of the two summation orders ~1e-15 m
        assert_allclose(sea.elevation(X, Y, t), hand, rtol=0, atol=1e-12)


def test_elevation_vectorized_shape():
    sea = SeaState(SeaStateParams(wave_seed=2))
    X = np.linspace(-50.0, 50.0, 12).reshape(3, 4)
    Y = np.zeros_like(X)
    z = sea.elevation(X, Y, 3.0)
    assert z.shape == (3, 4)
    assert_allclose(z[1, 2], sea.elevation(X[1, 2], 0.0, 3.0), rtol=0, atol=1e-12)


def _record(seed, dt=0.5, duration=3 * 3600.0):
    sea = SeaState(SeaStateParams(wave_seed=seed))
    t = np.arange(0.0, duration, dt)
    return sea, np.array([sea.elevation(0.0, 0.0, ti) for ti in t])


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_record_significant_wave_height(seed):
    _, z = _record(seed)
    # 3 h record, 650 random phases: the sample variance of the deterministic sum is within
    # ~0.1 % of sum A_i^2/2 (measured 0.02-0.14 %); the realized variance itself is within 0.5 %
    assert_allclose(4.0 * np.sqrt(np.mean(z**2)), 5.0, rtol=0.03)


@pytest.mark.parametrize("seed", [1, 2])
def test_record_periodogram_follows_spectrum(seed):
    sea, z = _record(seed)
    f, P = welch(z, fs=2.0, nperseg=4096)          # one-sided PSD per Hz, ~10 segments
    w, df = 2 * np.pi * f, f[1] - f[0]
    for a, b in [(0.4, 0.6), (0.6, 0.8), (0.8, 1.0), (1.0, 1.5)]:
        band = (w >= a) & (w < b)
        m_record = P[band].sum() * df
        m_theory, _ = quad(S, a, b)
        m_realized = 0.5 * np.sum(sea.amp[(sea.omega >= a) & (sea.omega < b)] ** 2)
        # realized band energy vs the spectrum: >= 20 bins per band, measured within 1 %
        assert_allclose(m_realized, m_theory, rtol=0.02)
        # Welch band energy: estimator scatter ~1/sqrt(bins x segments) ~ 3 % plus Hann-window
        # leakage over the band edges (~0.012 rad/s of 0.2); measured within 5 %
        assert_allclose(m_record, m_theory, rtol=0.08)


@pytest.mark.parametrize("field, value", [
    ("Hs", -1.0), ("w0", 0.0), ("w0", -0.5), ("wave_seed", -1), ("wave_seed", 1.5),
    ("n_waves", 0), ("dw", 0.0), ("beta_wave", float("nan")),
])
def test_bad_parameters_are_rejected_with_the_field_named(field, value):
    with pytest.raises(ParameterError) as err:
        SeaStateParams(**{field: value})
    assert err.value.field == field
    assert str(err.value).startswith(f"{field} = ")


def test_zero_wave_height_gives_flat_sea():
    sea = SeaState(SeaStateParams(Hs=0.0))
    assert sea.variance() == 0.0
    assert sea.elevation(10.0, 5.0, 3.0) == 0.0
