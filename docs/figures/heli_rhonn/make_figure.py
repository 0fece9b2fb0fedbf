"""The RHONN's estimates of f and g against the rig's true f and g, and its weight norms.

    python docs/figures/heli_rhonn/make_figure.py [--out docs/figures/heli_rhonn]

Runs ``experiment=heli_course controller=heli_rhonn`` on the three rigs twice: with
``sensor=encoder`` (the preset as shipped) and with ``sensor=ideal
controller.robust.dead_zone=0`` (the dead zone sized for a sensor without error, so
the weights adapt). The loop is the suite's (measure, controller step, actuate,
advance; the same calls as :func:`rhonn_mj.sim.loop.simulate`, so the same run to the
last bit, which the script checks against ``Setup.simulate``); at every sampling
instant it also asks the plant's truth channel,
:meth:`rhonn_mj.plant.truth.MujocoTruth.normal_form`, for the true ``f`` and ``g`` of
``y''' = f + g u`` (rho = 3: ``MujocoPlant.true_dynamics``, and so ``trajectory.npz``,
has them for rho = 2 only). The truth channel works on its own ``MjData``, so the
simulation is untouched.

Writes ``estimates.png``: per column (encoder / ideal sensor), g_hat = W2^T z against
the true g of each rig; on the nominal rig, f_hat = W1^T z against the true f and against
``f + (g - g_hat) u``, the lumped term the extended state (W1's bias) has to carry when
g_hat is not g (0.05 s moving averages: the true f holds the turbulence's rate, held
per 1 ms step, which is white); |W1| (raw, faint, and its 0.05 s mean: W1's bias, the
extended state, jumps at every encoder count) and |W2| of each rig.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from hydra import compose, initialize_config_dir  # noqa: E402

from rhonn_mj.config import register_configs  # noqa: E402
from rhonn_mj.resources import conf_dir  # noqa: E402
from rhonn_mj.runners.experiment import build  # noqa: E402

RIGS = {"heli_yaw_light": "light", "heli_yaw": "nominal", "heli_yaw_heavy": "heavy"}
COLORS = {"heli_yaw_light": "tab:blue", "heli_yaw": "tab:green", "heli_yaw_heavy": "tab:red"}
CASES = {
    "encoder (preset as shipped)": ["sensor=encoder"],
    "ideal sensor, dead_zone = 0 (the weights adapt)": [
        "sensor=ideal",
        "controller.robust.dead_zone=0",
    ],
}


def _compose(overrides: list[str]):
    register_configs()
    with initialize_config_dir(config_dir=str(conf_dir()), version_base=None):
        return compose("config", overrides=["recording=off", *overrides])


def simulate_with_truth(overrides: list[str]) -> dict[str, np.ndarray]:
    """One run with the truth channel's f, g at every sampling instant."""
    setup = build(_compose(["experiment=heli_course", "controller=heli_rhonn", *overrides]))
    plant, ctrl = setup.plant, setup.controller
    truth = plant.truth_channel(setup.disturbance)
    n = setup.reference.shape[0]
    dt = plant.control_period
    names = [s.name for s in ctrl.signals]
    out = np.empty((n, len(names)))
    f_true, g_true, y_true = np.empty(n), np.empty(n), np.empty(n)
    ctrl.reset()
    plant.reset()
    for k in range(n):
        t = k * dt
        y = plant.measure()
        x, f_true[k], g_true[k] = truth.normal_form(t)
        y_true[k] = x[0]
        u = ctrl.step(t, y, setup.reference[k])
        out[k] = ctrl.outputs[0]
        plant.actuate(u[0], setup.disturbance[k])
        plant.advance()
    # The same run as the suite's loop (the truth channel must not touch the simulation).
    check = setup.simulate(truth=False)
    if not np.array_equal(check.x_true[:, 0], y_true):
        raise RuntimeError("the re-simulated trajectory differs from the suite's loop")
    sig = {name: out[:, i] for i, name in enumerate(names)}
    sig.update(time=np.arange(n) * dt, f_true=f_true, g_true=g_true)
    sig["error"] = setup.reference[:, 0] - y_true
    return sig


def _smooth(x: np.ndarray, width: int = 50) -> np.ndarray:
    return np.convolve(x, np.ones(width) / width, mode="same")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path(__file__).resolve().parent)
    args = parser.parse_args()
    runs = {
        (case, rig): simulate_with_truth([f"plant={rig}", *ov])
        for case, ov in CASES.items()
        for rig in RIGS
    }
    fig, axes = plt.subplots(3, 2, figsize=(13, 10), sharex=True)
    for col, case in enumerate(CASES):
        ax_g, ax_f, ax_w = axes[:, col]
        for rig, label in RIGS.items():
            r = runs[(case, rig)]
            t, c = r["time"], COLORS[rig]
            rms = np.sqrt(np.mean(r["error"][t >= 3.0] ** 2))
            ax_g.plot(t, r["g_true"], color=c, lw=1.0, alpha=0.6, label=f"g {label} (true)")
            ax_g.plot(
                t,
                r["g_hat"],
                color=c,
                lw=2.0,
                ls="--",
                label=f"g_hat {label} ({np.rad2deg(rms):.3f} deg RMS)",
            )
            ax_w.plot(t, r["w1_norm"], color=c, lw=0.3, alpha=0.25)
            ax_w.plot(
                t, _smooth(r["w1_norm"]), color=c, lw=1.2, label=f"|W1| {label} (0.05 s mean)"
            )
            ax_w.plot(t, r["w2_norm"], color=c, lw=2.0, ls="--", label=f"|W2| {label}")
        r = runs[(case, "heli_yaw")]
        t = r["time"]
        lumped = r["f_true"] + (r["g_true"] - r["g_hat"]) * r["u"]
        ax_f.plot(t, _smooth(r["f_true"]), color="0.6", lw=1.0, label="f (true), nominal rig")
        ax_f.plot(t, _smooth(lumped), color="k", lw=1.0, label="f + (g - g_hat) u (true)")
        ax_f.plot(
            t, _smooth(r["f_hat"]), color="tab:orange", lw=1.2, ls="--", label="f_hat = W1^T z"
        )
        ax_g.set_title(case)
        ax_g.set_ylabel("g [rad s$^{-3}$ N$^{-1}$]")
        ax_f.set_ylabel("f [rad s$^{-3}$], 0.05 s mean")
        ax_f.set_ylim(-400, 600)
        ax_w.set_ylabel("weight norm")
        ax_w.set_ylim(0, 400)
        ax_w.set_xlabel("t [s]")
        for ax in (ax_g, ax_f, ax_w):
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7, loc="upper right", ncol=2)
    fig.suptitle(
        "heli_course, controller=heli_rhonn: estimates of f and g against the rig's "
        "truth (MujocoTruth.normal_form), weight norms"
    )
    fig.tight_layout()
    args.out.mkdir(parents=True, exist_ok=True)
    path = args.out / "estimates.png"
    fig.savefig(path, dpi=110)
    print(path)
    for (case, rig), r in runs.items():
        t = r["time"]
        rms = np.sqrt(np.mean(r["error"][t >= 3.0] ** 2))
        print(
            f"{case:30s} {rig:15s} RMS {np.rad2deg(rms):.3f} deg, g_hat(35 s) "
            f"{r['g_hat'][-1]:.1f} (true {r['g_true'][-1]:.1f}), |W1| {r['w1_norm'][-1]:.1f}, "
            f"|W2| {r['w2_norm'][-1]:.1f}"
        )


if __name__ == "__main__":
    main()
