"""Uncertainty bounds F_i: the wave-load estimate and the FMU defaults against the derivation."""
import numpy as np
import pytest

from orchestrator.studies.controller_bounds import UncertaintySpec, derive_bounds, froude_krylov_std
from fmus.controller.nominal import NominalParams
from fmus.controller.smc import SmcParams

SPEC = UncertaintySpec()


def test_froude_krylov_head_on_has_no_sway_or_yaw():
    std = froude_krylov_std(SPEC, 0.0)
    assert std[0] > 1e6                         # surge: MN-scale at Hs 5 m
    np.testing.assert_allclose(std[1:], 0.0, atol=1e-6 * std[0])


def test_froude_krylov_surge_closed_form():
    """|X1| = 2 rho g B (1 - exp(-kT))/k |sin(kL/2)| integrated over the MPM spectrum."""
    from fmus.common.seastate import mpm_spectrum
    w = np.linspace(0.02, 6.5, 20001)
    k = w**2 / 9.81
    X1 = 2 * 1025 * 9.81 * 20 * (1 - np.exp(-k * 4.8)) / k * np.abs(np.sin(k * 50))
    ref = np.sqrt(np.trapezoid(X1**2 * mpm_spectrum(w, 5.0, 0.69), w))
    # the module integrates the end pressure with a 41-point rule and a 3000-point w grid
    assert froude_krylov_std(SPEC, 0.0)[0] == pytest.approx(ref, rel=2e-3)


def test_closed_form_agrees_with_database_froude_krylov():
    hydrodb = pytest.importorskip("fmus.hull.hydrodb")
    db = hydrodb.load_database()
    from fmus.common.seastate import mpm_spectrum
    w = np.linspace(max(db.omega[0], 0.02), db.omega[-1], 800)
    S = mpm_spectrum(w, 5.0, 0.69)
    for chi in (0.0, 0.1):
        X = db.excitation(w, chi, part="froude_krylov")[:, [0, 1, 5]]
        ref = np.sqrt(np.trapezoid(np.abs(X) ** 2 * S[:, None], w, axis=0))
        mine = froude_krylov_std(SPEC, chi)
        # Capytaine panels vs the exact box integral, database truncated at its last frequency
        # (0.7 % of the sea's energy above 2.5 rad/s): agreement within 5 %
        idx = [0] if chi == 0.0 else [0, 1, 2]
        np.testing.assert_allclose(mine[idx], ref[idx], rtol=0.05)


def test_default_bounds_cover_the_derivation():
    smc = SmcParams()
    b = derive_bounds(SPEC, NominalParams(), smc.etas, smc.lambdas, smc.Phis)
    assert np.all(np.asarray(smc.Fs) >= b["F"]), (smc.Fs, b["F"])
    # and not grossly above it (gains would be needlessly high): within 20 %
    assert np.all(np.asarray(smc.Fs) <= 1.2 * b["F"])
    assert np.all(b["c"] < 1.0)
    # the wave load dominates surge (the paper's following sea)
    assert b["wave"][0] > 0.5 * b["F"][0]


def test_discrete_boundary_layer_stable_at_the_default_step():
    """k_i h / Phi_i <= 1 at h = 0.05 s: the sampled layer dynamics s_k+1 = (1 - k h/Phi) s_k
    converge without overshoot, also with a one-step delay (Jacobi master needs < 1)."""
    smc = SmcParams()
    assert np.all(smc.k * 0.05 / np.asarray(smc.Phis) <= 1.0)
