"""The paper's figures from finished runs, as PNG.

    rhonn-figures RUN_DIR... [--out DIR] [--labels NAME...]

Reads ``trajectory.npz`` of every run directory and draws, with the runs overlaid:

- ``tracking.png``: the output y and the reference y_d against time, and below the
  tracking error y_d - x1 of the true output;
- ``observer_error_x<i>.png``: the observation error x_i - x_i_hat against time, one
  figure per normal-form state (x1 and x2 for the paper's relative degree 2).

Runs are named by ``--labels``, else by the ``name`` of their Hydra config
(``.hydra/config.yaml``) or metrics, else by their directory. Axes are in the runs' unit
(the trajectory's ``unit``: rad for a hinge, m for a slide).

Each PNG is written atomically; an output directory that holds these figures already is
refused unless ``--overwrite``, one that a live process writes into always. A missing or
unreadable input (a trajectory, a metrics.json) is one line naming the file, exit status
2, with nothing written.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from rhonn_mj.files import DirectoryInUse, atomic_write, claimed, tool_outputs  # noqa: E402
from rhonn_mj.palette import color as kind_color  # noqa: E402
from rhonn_mj.sim.result import Result  # noqa: E402
from rhonn_mj.sim.units import derivative_units  # noqa: E402

__all__ = ["FiguresError", "cli", "main", "make_figures", "run_label"]


class FiguresError(ValueError):
    """A missing or unreadable input, or an occupied output: one line naming the file."""


def _first(exc: BaseException) -> str:
    return (str(exc).strip().splitlines() or [type(exc).__name__])[0]


_STYLES = ("-", "--", "-.", ":")


def run_label(run_dir: Path) -> str:
    """The run's name: metrics.json ``name``, else its Hydra config's, else the dir name."""
    metrics = run_dir / "metrics.json"
    if metrics.is_file():
        try:
            found = json.loads(metrics.read_text())
        except (OSError, UnicodeDecodeError, ValueError) as exc:
            raise FiguresError(f"{metrics}: not a readable metrics.json ({_first(exc)})") from None
        name = found.get("name") if isinstance(found, dict) else None
        if name:
            return str(name)
    hydra = run_dir / ".hydra" / "config.yaml"
    if hydra.is_file():
        try:
            text = hydra.read_text()
        except (OSError, UnicodeDecodeError) as exc:
            raise FiguresError(f"{hydra}: unreadable ({_first(exc)})") from None
        for line in text.splitlines():
            if line.startswith("name:"):
                return line.split(":", 1)[1].strip().strip("'\"")
    return run_dir.resolve().name


def run_kind(run_dir: Path) -> str | None:
    """The run's controller kind: metrics.json ``controller``, else its Hydra config's
    ``controller.kind``, else None."""
    metrics = run_dir / "metrics.json"
    if metrics.is_file():
        try:
            kind = json.loads(metrics.read_text()).get("controller")
        except ValueError:
            kind = None
        if kind:
            return str(kind)
    hydra = run_dir / ".hydra" / "config.yaml"
    if hydra.is_file():
        import yaml

        try:
            kind = ((yaml.safe_load(hydra.read_text()) or {}).get("controller") or {}).get("kind")
        except (yaml.YAMLError, AttributeError):
            kind = None
        return str(kind) if kind else None
    return None


def _axes_style(ax, ylabel: str) -> None:
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize="small")


def make_figures(
    runs: list[Path], out: Path, labels: list[str] | None = None, *, overwrite: bool = False
) -> list[Path]:
    """Draw the figures of `runs` into `out`; return the PNG paths.

    Raises :class:`FiguresError` naming the file for a missing or unreadable input, or
    an `out` that holds these figures already (unless `overwrite`), before writing.

    Parameters
    ----------
    runs : list of Path
        Run directories holding ``trajectory.npz``.
    out : Path
        Output directory (created).
    labels : list of str, optional
        Legend names, one per run (default: `run_label`).
    overwrite : bool
        Replace figures already in `out`.
    """
    if labels is not None and len(labels) != len(runs):
        raise ValueError(f"--labels: {len(labels)} names for {len(runs)} runs")
    results = []
    for r in runs:
        path = Path(r) / "trajectory.npz"
        try:
            results.append(Result.load_npz(path))
        except FileNotFoundError:
            raise FiguresError(f"{path}: no trajectory (is {r} a run directory?)") from None
        except Exception as exc:  # a truncated or foreign file
            raise FiguresError(f"{path}: not a readable trajectory ({_first(exc)})") from None
    labels = labels or [run_label(Path(r)) for r in runs]
    found = tool_outputs(out, ["figures"])
    if found and not overwrite:
        raise FiguresError(
            f"--out {str(out)!r} already holds figures ({', '.join(found)}); choose another "
            "directory or pass --overwrite"
        )
    # one colour per controller kind, as in every figure (rhonn_mj.palette); runs of one
    # kind differ by line style; a run of unknown kind takes the next colour of the cycle
    cycle = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    kinds = [run_kind(Path(r)) for r in runs]
    colors = [kind_color(k) if k else cycle[i % len(cycle)] for i, k in enumerate(kinds)]
    with claimed(out, what="rhonn-figures"):
        return _draw(results, labels, out, colors)


def _draw(results, labels, out: Path, colors) -> list[Path]:
    paths = []

    fig, (top, bottom) = plt.subplots(
        2, 1, figsize=(8, 6), sharex=True, gridspec_kw={"height_ratios": [2, 1]}
    )
    references = []
    for k, (res, label) in enumerate(zip(results, labels, strict=True)):
        color = colors[k]
        top.plot(
            res.time, res.y, color=color, lw=1.2, ls=_STYLES[k % len(_STYLES)], label=f"y, {label}"
        )
        if not any(
            r.shape == res.reference[:, 0].shape and np.allclose(r, res.reference[:, 0])
            for r in references
        ):
            references.append(res.reference[:, 0])
            name = "$y_d$" if len(references) == 1 else f"$y_d$, {label}"
            top.plot(res.time, res.reference[:, 0], color="k", lw=0.8, ls=":", label=name, zorder=3)
        bottom.plot(
            res.time,
            res.tracking_error,
            color=color,
            lw=1.0,
            ls=_STYLES[k % len(_STYLES)],
            label=label,
        )
    top.set_title("Tracking")
    # the runs' unit ("" in a trajectory written before units were saved: not claimed)
    unit = "/".join(sorted({r.unit or "output's unit" for r in results}))
    _axes_style(top, f"output y [{unit}]")
    _axes_style(bottom, f"$y_d - x_1$ [{unit}]")
    bottom.set_xlabel("time t [s]")
    fig.tight_layout()
    paths.append(out / "tracking.png")
    _save(fig, paths[-1])

    rho = max(r.relative_degree for r in results)
    for i in range(rho):
        fig, ax = plt.subplots(figsize=(8, 3.5))
        for k, (res, label) in enumerate(zip(results, labels, strict=True)):
            if res.relative_degree > i and not np.all(np.isnan(res.observer_error[:, i])):
                ax.plot(
                    res.time,
                    res.observer_error[:, i],
                    color=colors[k],
                    lw=1.0,
                    ls=_STYLES[k % len(_STYLES)],
                    label=label,
                )
        state_unit = "/".join(
            sorted({derivative_units(r.unit, i + 1)[i] if r.unit else "-" for r in results})
        ).replace("^2", "$^2$")
        ax.set_title(f"Observation error of $x_{i + 1}$")
        _axes_style(ax, f"$x_{i + 1} - \\hat x_{i + 1}$ [{state_unit}]")
        ax.set_xlabel("time t [s]")
        fig.tight_layout()
        paths.append(out / f"observer_error_x{i + 1}.png")
        _save(fig, paths[-1])
    return paths


def _save(fig, path: Path) -> None:
    try:
        with atomic_write(path) as tmp:
            fig.savefig(tmp, dpi=150)
    finally:
        plt.close(fig)


def main(argv: list[str] | None = None) -> list[Path]:
    """``rhonn-figures RUN_DIR... [--out DIR] [--labels NAME...] [--overwrite]``; a bad
    input or an occupied output is one line on stderr and exit status 2."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("runs", nargs="+", type=Path, help="run directories (trajectory.npz)")
    parser.add_argument("--out", type=Path, default=Path("figures"), help="output directory")
    parser.add_argument("--labels", nargs="+", help="legend names, one per run")
    parser.add_argument("--overwrite", action="store_true", help="replace figures in --out")
    args = parser.parse_args(argv)
    try:
        paths = make_figures(args.runs, args.out, args.labels, overwrite=args.overwrite)
    except (ValueError, DirectoryInUse) as exc:
        print(f"error: {exc}", file=sys.stderr)
        raise SystemExit(2) from None
    for p in paths:
        print(p)
    return paths


def cli() -> None:
    """``rhonn-figures``: :func:`main` on ``sys.argv``."""
    main(sys.argv[1:])


if __name__ == "__main__":
    cli()
