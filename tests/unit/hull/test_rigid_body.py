"""Mass properties and rigid-body matrices of the hull."""
import numpy as np
import pytest
from numpy.testing import assert_allclose

from fmus.common.params import ParameterError
from fmus.common.rigid_body import coriolis_matrix
from fmus.hull.model import coriolis_times_nu
from fmus.hull.params import HullParams


def test_mass_matrix_symmetric_positive_definite():
    M = HullParams().mass_matrix()
    assert_allclose(M, M.T, rtol=0, atol=0)
    assert np.all(np.linalg.eigvalsh(M) > 0)
    assert_allclose(M[0, 0], 9.84e6)
    assert_allclose(M[0, 4], 9.84e6 * HullParams().z_G)     # m z_G couples surge and pitch


def test_coriolis_is_workless_and_fast_form_matches():
    M = HullParams().mass_matrix()
    rng = np.random.default_rng(7)
    for _ in range(20):
        nu = rng.normal(size=6) * [3, 1, 0.5, 0.1, 0.05, 0.1]
        C = coriolis_matrix(M, nu)
        # nu . C nu = 0 up to rounding of terms ~ |M| |nu|^2 ~ 1e8
        assert abs(nu @ C @ nu) < 1e-8 * np.abs(M).max() * (nu @ nu)
        assert_allclose(coriolis_times_nu(M, nu), C @ nu, rtol=1e-12, atol=1e-6)


def test_damping_matrix():
    p = HullParams()
    I = np.diag(p.inertia_about_o())
    assert_allclose(np.diag(p.damping_matrix()), np.array([p.m, p.m, 3 * p.m, 8 * I[0], 8 * I[1], 8 * I[2]]))


@pytest.mark.parametrize("field,value", [("m", -1.0), ("mode", "4dof"), ("z_G", 9.0), ("k_xx", 0.0),
                                         ("n_sub", 0), ("T_f", 0.0), ("method", "euler")])
def test_bad_parameters_refused(field, value):
    with pytest.raises(ParameterError, match=field):
        HullParams(**{field: value})
