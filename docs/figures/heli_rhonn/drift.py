"""Drift of the RHONN's weights over ``experiment=heli_course_long`` (300 s), three rigs.

    python docs/figures/heli_rhonn/drift.py controller=heli_rhonn sensor=encoder
    python docs/figures/heli_rhonn/drift.py controller=heli_rhonn_noisy sensor=cheap

Issue 8's criterion: |W1|, |W2| and g_hat = W2^T z at 300 s within 2x of their values
at 35 s (the same point of the course, heli_course_long). Printed per rig and signal:
the point values and their ratio (the criterion as worded); the ratios of the 5 s
medians and of the 5 s maxima ending at the two instants; the largest value after
35 s; and the 5-95 % band of each 5 s window (|W1| is mostly W1's bias weight, the
extended state, which carries the disturbance and the sensor's noise at each instant,
so a point value samples that signal rather than a parameter: the bands show whether
its distribution moved); and each run's RMS heading error. Runs the suite's loop
(``Setup.simulate``), nothing else.
"""

from __future__ import annotations

import sys

import numpy as np
from hydra import compose, initialize_config_dir

from rhonn_mj.config import register_configs
from rhonn_mj.resources import conf_dir
from rhonn_mj.runners.experiment import build
from rhonn_mj.sim.metrics import compute_metrics

RIGS = ("heli_yaw_light", "heli_yaw", "heli_yaw_heavy")


def window(t: np.ndarray, x: np.ndarray, t_end: float, width: float, stat):
    """``stat`` of ``x`` over ``(t_end - width, t_end]``."""
    return stat(x[(t > t_end - width) & (t <= t_end + 1e-9)])


def main(overrides: list[str]) -> None:
    register_configs()
    with initialize_config_dir(config_dir=str(conf_dir()), version_base=None):
        for rig in RIGS:
            cfg = compose(
                "config",
                overrides=[
                    "recording=off",
                    "experiment=heli_course_long",
                    f"plant={rig}",
                    *overrides,
                ],
            )
            setup = build(cfg)
            result = setup.simulate()
            t = result.time
            i35, i300 = int(np.searchsorted(t, 35.0 - 1e-9)), len(t) - 1
            m = compute_metrics(
                result, t_start=setup.config.metrics.t_start, sim_time_s=setup.config.sim.duration
            )
            print(
                f"{rig} ({' '.join(overrides)}), t = {t[i35]:g} s and {t[i300]:g} s; "
                f"RMS heading error {np.degrees(m['rms_tracking_error']):.3g} deg "
                f"(t >= {setup.config.metrics.t_start:g} s), {m['status']}:"
            )
            for name in ("w1_norm", "w2_norm", "g_hat"):
                x = np.asarray(result[name])
                med = window(t, x, t[i300], 5.0, np.median) / window(t, x, 35.0, 5.0, np.median)
                top = window(t, x, t[i300], 5.0, np.max) / window(t, x, 35.0, 5.0, np.max)
                band = [
                    window(t, x, end, 5.0, lambda v: np.percentile(v, [5, 95]))
                    for end in (35.0, t[i300])
                ]
                print(
                    f"  {name}: {x[i35]:.4g} -> {x[i300]:.4g} (x{x[i300] / x[i35]:.3f}); "
                    f"5 s median x{med:.3f}, 5 s max x{top:.3f}; "
                    f"max after 35 s {x[i35:].max():.4g}; "
                    f"5 s 5-95 % band [{band[0][0]:.4g}, {band[0][1]:.4g}] -> "
                    f"[{band[1][0]:.4g}, {band[1][1]:.4g}]"
                )


if __name__ == "__main__":
    main(sys.argv[1:])
