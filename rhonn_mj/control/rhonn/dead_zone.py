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
forward-Euler step of ``dt`` per sample. The leakage (kappa1, tiny in every preset) and
the slow products of the regressor (frozen inside the dead zone) are left out.
"""

from __future__ import annotations

import numpy as np

#: How many standard deviations of the sensor noise the dead zone covers.
NOISE_SIGMAS = 4.0


def output_error_sensitivity(
    observer_gain: np.ndarray, bias_gain: float, dt: float, *, horizon: float = 20.0
) -> np.ndarray:
    """Impulse response of ``S``, ``y~ = S n``, of the Euler-sampled observer (15).

    ``observer_gain`` is K_o (rho,), ``bias_gain`` the extended state's gain
    ``Gamma1 z_0^2`` (0: no adapting bias weight), ``dt`` the control period. The
    observer is ``x[k+1] = x[k] + dt (A x[k] + L y~[k])``, ``y~[k] = n[k] - x_1[k]``, with
    ``L = [K_o, bias_gain]`` on the chain ``A`` of rho (+1) integrators. The response is
    taken over ``horizon`` time constants of the slowest observer pole.
    """
    import scipy.signal  # only when a dead zone is sized (it is slow to import)

    gains = np.asarray(observer_gain, dtype=float)
    if bias_gain > 0:
        gains = np.append(gains, bias_gain)
    m = gains.size
    a = np.diag(np.ones(m - 1), 1)
    c = np.zeros((1, m))
    c[0, 0] = 1.0
    a_d = np.eye(m) + dt * (a - np.outer(gains, c))  # closed loop: y~ = n - x_1
    b_d = dt * gains[:, None]
    poles = np.abs(np.linalg.eigvals(a_d))
    if not np.all(poles < 1.0):
        raise ValueError(
            "the observer (controller.observer_gain with the bias weight's gain "
            f"controller.gamma1) is unstable when sampled at dt = {dt:g} s (|pole| "
            f"{poles.max():.4g} >= 1): no dead zone can be sized from it"
        )
    steps = int(np.ceil(horizon / -np.log(poles.max()))) + 1
    _, (h,) = scipy.signal.dimpulse((a_d, b_d, -c, np.ones((1, 1)), dt), n=steps)
    return h[:, 0]


def sensor_dead_zone(
    observer_gain: np.ndarray,
    bias_gain: float,
    dt: float,
    *,
    quantization: float,
    noise_std: float,
    margin: float,
) -> float:
    """``delta = margin (||S||_1 q / 2 + 4 ||S||_2 sigma)`` (module docstring)."""
    h = output_error_sensitivity(observer_gain, bias_gain, dt)
    l1, l2 = float(np.abs(h).sum()), float(np.sqrt(h @ h))
    return margin * (l1 * quantization / 2.0 + NOISE_SIGMAS * l2 * noise_std)
