"""Receptive fields drawn in a plane of a higher-dimensional input: the marginal of each Gaussian."""

import numpy as np

from animat.plots.fields import _project


def test_projection_is_the_marginal_covariance():
    rng = np.random.default_rng(0)
    L = rng.normal(size=(4, 4))
    cov = L @ L.T + 0.1 * np.eye(4)
    centre = rng.normal(size=4)
    c, info = _project(centre, np.linalg.inv(cov), [2, 3])
    np.testing.assert_array_equal(c, centre[[2, 3]])
    np.testing.assert_allclose(np.linalg.inv(info), cov[2:, 2:], rtol=1e-12)
    # a marginal is wider than the slice through the centre (the conditional) along every axis
    H = np.linalg.inv(cov)
    assert np.all(np.diag(np.linalg.inv(info)) >= np.diag(np.linalg.inv(H[2:, 2:])))


def test_two_dimensional_input_is_drawn_as_is():
    info = np.array([[4.0, 1.0], [1.0, 9.0]])
    c, i2 = _project(np.array([0.1, 0.2]), info, [0, 1])
    assert i2 is info and c.tolist() == [0.1, 0.2]
