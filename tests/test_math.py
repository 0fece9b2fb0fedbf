"""Regressor, references, supervisor pieces: small analytic cases."""

from __future__ import annotations

import numpy as np
import pytest

from rhonn_mj.control.normal_form import tracking_error_matrix
from rhonn_mj.control.rhonn.regressor import monomial_exponents, regressor, sigmoid
from rhonn_mj.control.rhonn.supervisor import indicator, lyapunov_p1
from rhonn_mj.signals.disturbances import DisturbanceConfig, make_disturbance
from rhonn_mj.signals.references import ReferenceConfig, SineComponent, SmoothStep, make_reference


def test_sigmoid_special_cases():
    x = np.linspace(-3, 3, 7)
    np.testing.assert_allclose(sigmoid(x, 2.0, 2.0, -1.0), np.tanh(x), atol=1e-15)
    np.testing.assert_allclose(sigmoid(0.0), 0.5)


def test_monomials_up_to_order_two_with_bias():
    exps = monomial_exponents(2, 2, bias=True)
    assert exps.tolist() == [[0, 0], [1, 0], [0, 1], [2, 0], [1, 1], [0, 2]]
    assert len(monomial_exponents(3, 3, bias=False)) == 3 + 6 + 10
    s1, s2 = sigmoid(0.3), sigmoid(-0.7)
    np.testing.assert_allclose(
        regressor(np.array([0.3, -0.7]), exps), [1, s1, s2, s1 * s1, s1 * s2, s2 * s2]
    )


def _numeric_derivatives(ref, t, rho):
    h = 1e-4
    table = ref(t, rho)
    for n in range(1, rho + 1):
        fd = (ref(t + h, rho)[:, n - 1] - ref(t - h, rho)[:, n - 1]) / (2 * h)
        np.testing.assert_allclose(table[:, n], fd, atol=1e-3 * max(1, np.abs(fd).max()))
    return table


@pytest.mark.parametrize("rho", [1, 2, 3])
def test_reference_derivatives_are_exact(rho):
    t = np.linspace(0.0, 12.0, 301)
    sine = make_reference(ReferenceConfig())
    np.testing.assert_allclose(_numeric_derivatives(sine, t, rho)[:, 0], np.sin(t), atol=1e-12)
    multi = make_reference(
        ReferenceConfig(
            kind="multisine",
            components=[SineComponent(0.5, 0.2, 0.1), SineComponent(0.2, 0.7, 1.0)],
        )
    )
    _numeric_derivatives(multi, t, rho)
    steps = make_reference(
        ReferenceConfig(
            kind="steps", initial=0.2, steps=[SmoothStep(1.0, 2.0, 1.0), SmoothStep(6.0, 1.5, -0.5)]
        )
    )
    table = _numeric_derivatives(steps, t, rho)
    assert table[0, 0] == pytest.approx(0.2) and table[-1, 0] == pytest.approx(0.7)
    assert np.all(table[t > 7.5, 1:] == 0.0)


def test_bad_reference_and_disturbance_kinds_are_named():
    with pytest.raises(ValueError, match="reference.kind"):
        make_reference(ReferenceConfig(kind="square"))
    with pytest.raises(ValueError, match="disturbance.kind"):
        make_disturbance(DisturbanceConfig(kind="gust?"))


def test_disturbance_sine_is_the_papers():
    d = make_disturbance(DisturbanceConfig(kind="sine", amplitude=4.0, frequency=10 / (2 * np.pi)))
    t = np.linspace(0, 2, 11)
    np.testing.assert_allclose(d(t), 4 * np.sin(10 * t), atol=1e-12)


def test_lyapunov_and_indicator():
    k = np.array([400.0, 40.0])
    p1 = lyapunov_p1(k, 2.0)
    lam = tracking_error_matrix(k)
    np.testing.assert_allclose(lam.T @ p1 + p1 @ lam, -2.0 * np.eye(2), atol=1e-10)
    assert np.all(np.linalg.eigvalsh(p1) > 0)
    np.testing.assert_allclose(
        indicator([0.0, 0.02, 0.035, 0.05, 1.0], 0.02, 0.05), [0.0, 0.0, 0.5, 1.0, 1.0]
    )
