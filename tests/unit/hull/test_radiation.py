"""Radiation-memory stack against kernels of known 2nd-order systems."""
from collections import namedtuple

import numpy as np
from numpy.testing import assert_allclose
from scipy.linalg import expm

from fmus.hull.radiation import RadiationMemory

RM = namedtuple("RM", "k l A B C")


def second_order(k, l, p, w, z):
    """K(s) = p s / (s^2 + 2 z w s + w^2): the lowest-order passive retardation model."""
    return RM(k, l, np.array([[0.0, 1.0], [-w * w, -2 * z * w]]), np.array([0.0, 1.0]), np.array([0.0, p]))


def kernel(t, p, w, z):
    """Impulse response of p s / (s^2 + 2 z w s + w^2) (closed form)."""
    wd = w * np.sqrt(1 - z * z)
    return p * np.exp(-z * w * t) * (np.cos(wd * t) - z * w / wd * np.sin(wd * t))


MODELS = [second_order(2, 2, 3e6, 1.1, 0.4), second_order(4, 2, -2e7, 0.8, 0.3),
          second_order(3, 3, 5e8, 1.3, 0.5)]


def test_stacked_impulse_responses_are_the_kernels():
    mem = RadiationMemory(MODELS)
    assert mem.n == 6 and mem.entries == [(2, 2), (4, 2), (3, 3)]
    t = np.linspace(0, 20, 81)
    for l, pairs in ((2, [(2, MODELS[0]), (4, MODELS[1])]), (3, [(3, MODELS[2])])):
        resp = np.array([mem.C @ expm(mem.A * tt) @ mem.B[:, l] for tt in t])   # (nt, 6)
        for k, m in pairs:
            p, w2 = m.C[1], -m.A[1, 0]
            w = np.sqrt(w2)
            assert_allclose(resp[:, k], kernel(t, p, w, -m.A[1, 1] / (2 * w)), rtol=1e-9, atol=1e-9 * abs(p))
        others = [k for k in range(6) if k not in [kk for kk, _ in pairs]]
        assert np.all(resp[:, others] == 0.0)


def test_dofs_filter_keeps_only_active_entries():
    mem = RadiationMemory(MODELS + [second_order(5, 1, 1e6, 1.0, 0.5)], dofs=(0, 1, 5))
    assert mem.entries == [(5, 1)] and mem.n == 2
