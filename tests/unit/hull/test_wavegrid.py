"""ElevationGrid (fmus.common.seastate): exact at nodes, interpolation error bounded as stated."""
import numpy as np
from numpy.testing import assert_allclose

from fmus.common.seastate import ElevationGrid, SeaState, SeaStateParams


def test_nodes_are_the_exact_sum():
    sea = SeaState(SeaStateParams())
    g = ElevationGrid(sea, 0.5, 240)
    for t, s_min in ((0.0, 0.0), (13.7, -57.25), (250.0, 1234.5)):
        exact = sea.elevation_along(s_min + 0.5 * np.arange(240), t)
        # single-precision product over 1300 terms of <= 0.3 m: rounding below 1e-5 m
        assert_allclose(g.nodes(t, s_min), exact, atol=1e-5)


def test_interpolation_error_within_the_component_bound():
    """Linear interpolation: |error| <= sum_i A_i (k_i h)^2 / 8 (+ rounding); RMS far below it."""
    sea = SeaState(SeaStateParams())
    s = np.random.default_rng(5).uniform(0.0, 110.0, 3000)
    for h in (1.0, 0.5, 0.25):
        g = ElevationGrid(sea, h, int(120 / h))
        err = g.along(s + 17.3, 12.3, 17.3) - sea.elevation_along(s + 17.3, 12.3)
        bound = np.sum(sea.amp * np.minimum((sea.k * h) ** 2 / 8, 2.0)) + 1e-5
        assert np.abs(err).max() <= bound
    # the default spacing 0.5 m: RMS error measured 7 mm in the paper's Hs = 5 m sea
    g = ElevationGrid(sea, 0.5, 240)
    err = g.along(s + 17.3, 12.3, 17.3) - sea.elevation_along(s + 17.3, 12.3)
    assert np.sqrt(np.mean(err**2)) < 0.01
