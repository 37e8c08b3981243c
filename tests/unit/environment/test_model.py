"""EnvironmentModel (fmus/environment/model.py): the sum of waves, wind and current."""
import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from fmus.common.params import ParameterError
from fmus.common.seastate import SeaStateParams
from fmus.environment.current import CurrentModel, CurrentParams
from fmus.environment.model import EnvironmentModel, EnvironmentParams
from fmus.environment.wind import WindModel, WindParams


class UnitDB:
    """|X_j| = 1e6 for every DOF and heading, zero phase."""

    def excitation(self, w, chi, part="total"):
        return np.full((len(w), 6), 1e6 + 0j)


def test_total_is_the_sum_of_the_contributions():
    p = EnvironmentParams(sea=SeaStateParams(beta_wave=0.3), wind=WindParams(beta_wind=1.0),
                          current=CurrentParams(beta_current=-0.5))
    model = EnvironmentModel(p, UnitDB())
    loads = model.evaluate(17.0, 30.0, -4.0, 0.2, 2.0, 0.1)
    assert_allclose(loads.total, loads.wave + loads.wind + loads.current, rtol=1e-15)
    Xw, Yw, Nw = WindModel(p.wind).loads(0.2, 2.0, 0.1)
    Xc, Yc, Nc = CurrentModel(p.current).loads(0.2, 2.0, 0.1)
    assert_allclose(loads.wind, [Xw, Yw, 0, 0, 0, Nw])
    assert_allclose(loads.current, [Xc, Yc, 0, 0, 0, Nc])
    # with |X_j| = 1e6 and zero phase, every wave DOF equals 1e6 zeta
    assert_allclose(loads.wave, np.full(6, 1e6 * loads.zeta), rtol=1e-12, atol=1e-6)
    assert_allclose(loads.zeta, model.sea.elevation(30.0, -4.0, 17.0), atol=1e-12)


def test_calm_conditions_give_zero_loads():
    p = EnvironmentParams(sea=SeaStateParams(Hs=0.0), wind=WindParams(V_wind=0.0),
                          current=CurrentParams(V_current=0.0))
    loads = EnvironmentModel(p, UnitDB()).evaluate(3.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    assert np.all(loads.total == 0.0) and loads.zeta == 0.0


def test_paper_defaults():
    p = EnvironmentParams()
    assert (p.sea.Hs, p.sea.w0, p.sea.n_waves, p.sea.dw, p.sea.beta_wave) == (5.0, 0.69, 650, 0.01, 0.0)
    assert (p.wind.V_wind, p.wind.beta_wind, p.current.V_current, p.current.beta_current) == (30.0, 0.0, 1.0, 0.0)
    assert p.wave_force == "total"
    # following wind and current on a ship at rest heading north push it ahead (X > 0)
    loads = EnvironmentModel(p, None).evaluate(0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    assert loads.wind[0] > 0 and loads.current[0] > 0
    assert_allclose(loads.wind[[1, 5]], 0.0, atol=1e-9)


@pytest.mark.parametrize("kw, field", [({"wave_force": "both"}, "wave_force"),
                                       ({"n_headings": 3}, "n_headings"),
                                       ({"n_headings": 7.5}, "n_headings")])
def test_bad_options(kw, field):
    with pytest.raises(ParameterError) as err:
        EnvironmentParams(**kw)
    assert err.value.field == field


def test_memoryless():
    model = EnvironmentModel(EnvironmentParams(), UnitDB())
    a = model.evaluate(5.0, 1.0, 2.0, 0.1, 1.0, 0.0)
    model.evaluate(9.0, -50.0, 20.0, math.pi, -1.0, 0.5)
    b = model.evaluate(5.0, 1.0, 2.0, 0.1, 1.0, 0.0)
    assert np.array_equal(a.total, b.total) and a.zeta == b.zeta
