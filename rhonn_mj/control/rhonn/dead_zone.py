"""The width of the adaptive law's dead zone, sized from the sensor's datasheet figures.

The dead zone of :class:`~rhonn_mj.control.rhonn.controller.RobustConfig` freezes the
weights while the output error ``y~ = y - x_hat_1`` could be explained by the sensor
alone (Ioannou & Sun, "Robust Adaptive Control", 1996, 8.5.4: the width must bound the
part of the error the adaptive law cannot reduce). A measurement error ``n`` (the
sensor's quantization and noise) reaches ``y~`` through the observer's output-error
sensitivity ``S``, ``y~ = S n``: with the weights frozen, observer (15) is linear, and
W1's bias weight, when it keeps adapting inside the dead zone (``exempt_bias``), is one
more integrator with gain ``Gamma1 z_0^2``, the extended state of an extended-state
observer. So for a quantization step ``q`` (error within ``+-q/2``) and a white noise
of standard deviation ``sigma``::

    |y~| <= ||S||_1 q / 2 + 4 ||S||_2 sigma        (peak of the first, 4 sigma of the second)
    delta = margin * (||S||_1 q / 2 + 4 ||S||_2 sigma)

``||S||_1`` is the l1 norm of the impulse response of ``S`` (the worst-case gain of a
bounded error), ``||S||_2`` its l2 norm (the gain of a white noise's standard
deviation), both of the sampled loop the controller runs: observer (15) advanced by one
forward-Euler step of ``dt`` per sample, ``x[k+1] = x[k] + dt (A x[k] + L y~[k])``,
``L = [K_o, Gamma1 z_0^2]``, so ``S(z) = (z - 1)^m / det(z I - I - dt (A - L C))``.

What the rule leaves out: it is S of the observer with the plant's g equal to g_hat
(a mismatch adds a path (g - g_hat) u through the control law and the plant, which
the margin is there to cover), the leakage kappa1 (kappa1 Gamma1 = 0.01 1/s in every
preset) and the slow products of the regressor (frozen inside the dead zone).
"""

from __future__ import annotations

import numpy as np

#: How many standard deviations of the sensor noise the dead zone covers.
NOISE_SIGMAS = 4.0
#: Most samples of the impulse response summed for ||S||_1 (a pole near 1 cancels
#: against S's zeros at 1, so the tail beyond this adds nothing measurable).
MAX_STEPS = 200_000


class UnstableObserverError(ValueError):
    """The sampled observer has a pole on or outside the unit circle."""


def _sampled_observer(
    observer_gain: np.ndarray, bias_gain: float, dt: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(A_d, B_d, C)`` of ``x[k+1] = A_d x[k] + B_d n[k]``, ``y~[k] = n[k] - C x[k]``."""
    gains = np.asarray(observer_gain, dtype=float)
    if bias_gain > 0:
        gains = np.append(gains, bias_gain)
    m = gains.size
    c = np.zeros((1, m))
    c[0, 0] = 1.0
    a_d = np.eye(m) + dt * (np.diag(np.ones(m - 1), 1) - np.outer(gains, c))
    return a_d, dt * gains[:, None], c


def output_error_sensitivity(
    observer_gain: np.ndarray, bias_gain: float, dt: float, *, horizon: float = 20.0
) -> np.ndarray:
    """Impulse response of ``S``, ``y~ = S n``, of the Euler-sampled observer (15).

    ``observer_gain`` is K_o (rho,), ``bias_gain`` the extended state's gain
    ``Gamma1 z_0^2`` (0: no adapting bias weight), ``dt`` the control period. The
    response is taken over ``horizon`` time constants of the slowest pole, at least
    ``m + 1`` samples (a deadbeat observer's whole response) and at most
    :data:`MAX_STEPS`. Raises :class:`UnstableObserverError` for a pole with
    ``|p| >= 1``.
    """
    import scipy.signal  # only when a dead zone is sized (it is slow to import)

    a_d, b_d, c = _sampled_observer(observer_gain, bias_gain, dt)
    m = a_d.shape[0]
    radius = float(np.abs(np.linalg.eigvals(a_d)).max())
    if not radius < 1.0:
        raise UnstableObserverError(f"|pole| {radius:.4g} >= 1")
    steps = m + 1 if radius == 0.0 else int(np.ceil(horizon / -np.log(radius))) + 1
    steps = min(max(steps, m + 1), MAX_STEPS)
    _, (h,) = scipy.signal.dimpulse((a_d, b_d, -c, np.ones((1, 1)), dt), n=steps)
    return h[:, 0]


def sensitivity_norms(
    observer_gain: np.ndarray, bias_gain: float, dt: float
) -> tuple[float, float]:
    """``(||S||_1, ||S||_2)`` from the impulse response :func:`output_error_sensitivity`."""
    h = output_error_sensitivity(observer_gain, bias_gain, dt)
    return float(np.abs(h).sum()), float(np.sqrt(h @ h))


def sensor_dead_zone(
    observer_gain: np.ndarray,
    bias_gain: float,
    dt: float,
    *,
    quantization: float,
    noise_std: float,
    margin: float,
) -> float:
    """``delta = margin (||S||_1 q / 2 + 4 ||S||_2 sigma)`` (module docstring); 0 for a
    sensor without error, whatever the observer."""
    if quantization == 0 and noise_std == 0:
        return 0.0
    l1, l2 = sensitivity_norms(observer_gain, bias_gain, dt)
    return margin * (l1 * quantization / 2.0 + NOISE_SIGMAS * l2 * noise_std)
