"""One setting of the whole method for both sensors? An evaluation, and a search.

    python docs/figures/heli_rhonn/one_setting.py                  # heli_rhonn, scaled
    python docs/figures/heli_rhonn/one_setting.py --search 150     # (1+1)-ES from there
    python docs/figures/heli_rhonn/one_setting.py --start heli_rhonn_noisy --search 150

Issue 8 asks for `controller=heli_rhonn` to meet its encoder targets (RMS <= 0.3 deg,
thrust saturated <= 2 %, supervisor on <= 5 %) and the cheap sensor's (RMS <= 1.5 deg)
on the three rigs with one setting. The presets meet them with two settings
(`heli_rhonn`, `heli_rhonn_noisy`). This script asks whether one setting could, when
what depends on the sensor follows it by a rule instead of by hand:

- the dead zone, by the preset's own rule (`controller.robust.dead_zone_margin`, sized
  from the run's sensor group);
- the observer's poles, by the scaling of a steady-state Kalman filter: for a chain of
  n = 4 integrators (rho = 3 plus the bias weight) driven by white noise of intensity
  Q and measured with noise of variance R, the filter's poles are a fixed pattern
  times (Q / R)^(1 / 2n). So with R = sigma^2 + q^2 / 12 (quantization as uniform
  noise), the encoder's poles are the cheap sensor's times
  ((sigma_c^2 + q_c^2 / 12) / (q_e^2 / 12))^(1/8) = 2.63.

Everything else (the pattern of the four observer poles, the three control poles,
g_init, the supervisor's band a with M_e = 5 a / 3) is one value for both sensors. A
candidate runs heli_course on the three rigs with each sensor and seeds 0 and 1 (12
runs, the suite's loop via `build(cfg).simulate()`); its cost is the worst RMS over
its target (encoder 0.3 deg, cheap 1.5 deg) plus penalties for the encoder's thrust
saturation above 2 % and supervisor above 5 % (0.3 per percent) and the cheap sensor's
saturation above 15 % (0.05 per percent). A cost <= 1 with no penalty meets the
targets on those seeds. ``--search N`` runs N steps of a (1+1) evolution strategy on
the logarithms of the nine values (step size x1.5 after a success, x0.93 after a
failure, so it settles where 15 % of the steps succeed), from heli_rhonn's
own setting (scaled to the cheap sensor) or, with ``--start heli_rhonn_noisy``, from that
preset's (scaled to the encoder), and prints each improvement and the best
setting as overrides.
"""

from __future__ import annotations

import argparse
import multiprocessing
from dataclasses import dataclass

import numpy as np

RIGS = ("heli_yaw_light", "heli_yaw", "heli_yaw_heavy")
SEEDS = (0, 1)
TARGET = {"encoder": 0.3, "cheap": 1.5}  # deg


def _sensor(name: str) -> tuple[float, float]:
    """(noise_std, quantization) of ``conf/sensor/NAME.yaml``."""
    from omegaconf import OmegaConf

    from rhonn_mj.resources import conf_dir

    conf = OmegaConf.load(conf_dir() / "sensor" / f"{name}.yaml")
    return float(conf.noise_std), float(conf.quantization)


SENSORS = {name: _sensor(name) for name in ("encoder", "cheap")}


def _noise_variance(sensor: str) -> float:
    sigma, q = SENSORS[sensor]
    return sigma**2 + q**2 / 12


#: The Kalman scaling of the observer's poles, encoder over cheap sensor.
KALMAN_SCALE = (_noise_variance("cheap") / _noise_variance("encoder")) ** (1 / 8)


@dataclass
class Setting:
    """One setting for both sensors; the observer poles are the cheap sensor's."""

    observer_poles: np.ndarray  # 3 poles of observer (15) and the bias weight's, rad/s
    control_poles: np.ndarray  # 3 error poles of law (25), rad/s
    g_init: float
    a: float  # supervisor band, rad; M_e = 5 a / 3

    @classmethod
    def from_log(cls, theta: np.ndarray) -> Setting:
        v = np.exp(theta)
        return cls(v[:4], v[4:7], float(v[7]), float(v[8]))

    def to_log(self) -> np.ndarray:
        return np.log(np.r_[self.observer_poles, self.control_poles, self.g_init, self.a])

    def overrides(self, sensor: str) -> list[str]:
        scale = KALMAN_SCALE if sensor == "encoder" else 1.0
        obs = np.poly(-self.observer_poles * scale)  # s^4 + K_o[0] s^3 + ... + Gamma1
        ctl = np.poly(-self.control_poles)[1:][::-1]  # K_c[i] multiplies e^(i)
        fmt = ",".join
        return [
            "controller=heli_rhonn",
            f"controller.observer_gain=[{fmt(f'{k:.10g}' for k in obs[1:4])}]",
            f"controller.gamma1={obs[4]:.10g}",
            f"controller.kappa1={0.01 / obs[4]:.6g}",  # kappa1 Gamma1 = 0.01 1/s, as the presets
            f"controller.control_gain=[{fmt(f'{k:.10g}' for k in ctl)}]",
            f"controller.g_init={self.g_init:.6g}",
            f"controller.supervisor.a={self.a:.6g}",
            f"controller.supervisor.m_e={5 * self.a / 3:.6g}",
        ]


#: heli_rhonn's own setting: poles (s + 125)^3 (s + 87.5) with the encoder, -11, 36.
HELI_RHONN = Setting(
    np.array([125.0, 125.0, 125.0, 87.5]) / KALMAN_SCALE, np.full(3, 11.0), 36.0, 0.035
)


#: heli_rhonn_noisy's setting: poles (s + 17.6)(s + 13.5)(s + 4.2)(s + 33) with the cheap
#: sensor, (s + 49)(s + 42)(s + 36), 26.6, a = 0.12 (M_e = 0.2 = 5 a / 3).
HELI_RHONN_NOISY = Setting(
    np.array([17.6, 13.5, 4.2, 33.0]), np.array([49.0, 42.0, 36.0]), 26.6, 0.12
)
STARTS = {"heli_rhonn": HELI_RHONN, "heli_rhonn_noisy": HELI_RHONN_NOISY}


def _run(job: tuple[list[str], str, str, int]) -> tuple[float, float, float]:
    """(RMS deg, saturated fraction, supervisor fraction) of one heli_course run."""
    overrides, rig, sensor, seed = job
    from hydra import compose, initialize_config_dir

    from rhonn_mj.config import register_configs
    from rhonn_mj.resources import conf_dir
    from rhonn_mj.runners.experiment import build
    from rhonn_mj.sim.metrics import compute_metrics

    register_configs()
    with initialize_config_dir(config_dir=str(conf_dir()), version_base=None):
        cfg = compose(
            "config",
            overrides=[
                "recording=off",
                "experiment=heli_course",
                f"plant={rig}",
                f"sensor={sensor}",
                f"seed={seed}",
                *overrides,
            ],
        )
    try:
        setup = build(cfg)
    except ValueError as err:  # a candidate whose observer is unstable when sampled
        if "is unstable" not in str(err):
            raise
        return np.inf, 1.0, 1.0
    result = setup.simulate()
    m = compute_metrics(result, t_start=setup.config.metrics.t_start, sim_time_s=35.0)
    rms = np.degrees(m["rms_tracking_error"]) if m["status"] == "ok" else np.inf
    return rms, m["saturation_fraction"], m["supervisor_active_fraction"]


def evaluate(pool, setting: Setting) -> tuple[float, list[tuple[str, str, int, tuple]]]:
    """The cost of ``setting`` (module docstring) and each run's numbers."""
    keys = [(s, rig, seed) for s in SENSORS for rig in RIGS for seed in SEEDS]
    out = pool.map(_run, [(setting.overrides(s), rig, s, seed) for s, rig, seed in keys])
    worst, penalty = 0.0, 0.0
    for (sensor, _, _), (rms, sat, sup) in zip(keys, out, strict=True):
        worst = max(worst, rms / TARGET[sensor])
        if sensor == "encoder":
            penalty += 0.3 * 100 * (max(0.0, sat - 0.02) + max(0.0, sup - 0.05))
        else:
            penalty += 0.05 * 100 * max(0.0, sat - 0.15)
    return worst + penalty, [(*k, o) for k, o in zip(keys, out, strict=True)]


def report(cost: float, setting: Setting, runs) -> None:
    print(
        f"cost {cost:.3f}: observer poles (cheap) {np.round(setting.observer_poles, 1)}, "
        f"(encoder) {np.round(setting.observer_poles * KALMAN_SCALE, 1)}, control poles "
        f"{np.round(setting.control_poles, 1)}, g_init {setting.g_init:.1f}, a {setting.a:.3f}"
    )
    for sensor in SENSORS:
        cells = [
            f"{rig} s{seed} {rms:.3g} deg ({100 * sat:.1f} %, sup {100 * sup:.1f} %)"
            for s, rig, seed, (rms, sat, sup) in runs
            if s == sensor
        ]
        print(f"  {sensor}: " + "; ".join(cells))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--search", type=int, default=0, help="ES steps (0: evaluate only)")
    parser.add_argument("--seed", type=int, default=0, help="the ES's random seed")
    parser.add_argument(
        "--start",
        choices=sorted(STARTS),
        default="heli_rhonn",
        help="the preset whose setting is evaluated and the search starts from",
    )
    parser.add_argument(
        "--setting",
        type=float,
        nargs=9,
        metavar="V",
        help="start from this setting instead of --start's: the cheap sensor's four observer "
        "poles, the three control poles (rad/s), g_init and a (rad), as `report` prints them",
    )
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)
    with multiprocessing.Pool(2) as pool:
        if args.setting:
            v = np.array(args.setting)
            best = Setting(v[:4], v[4:7], float(v[7]), float(v[8]))
        else:
            best = STARTS[args.start]
        cost, runs = evaluate(pool, best)
        report(cost, best, runs)
        step = 0.15
        for it in range(args.search):
            cand = Setting.from_log(best.to_log() + step * rng.standard_normal(9))
            c, r = evaluate(pool, cand)
            if c < cost:
                best, cost, runs, step = cand, c, r, step * 1.5
                print(f"step {it}:", end=" ")
                report(cost, best, runs)
            else:
                step *= 0.93
            step = min(max(step, 0.02), 0.5)
        if args.search:
            print("best setting, encoder:", " ".join(best.overrides("encoder")))
            print("best setting, cheap:  ", " ".join(best.overrides("cheap")))


if __name__ == "__main__":
    main()
