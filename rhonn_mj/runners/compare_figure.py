"""The comparison figure: who wins where, drawn from the rows of ``comparison.csv``.

One heatmap per plant family and sensor: a row per controller setting, a column per case
and plant; each cell's colour is its RMS tracking error as a multiple of the best
non-oracle error of its column (1 = the winner, outlined), its text the error itself in
the family's unit (named in the panel's title). The oracle (true state and model) is a
reference, not a competitor: its row is grey and never the best. A run that did not end
ok shows its status on grey; one that ended ok but did not track (``tracking: poor``) is
hatched. Each row's label and swatch carry its controller kind's
colour (:mod:`rhonn_mj.palette`, the same in every figure); the colour bar and the key of
the kinds sit outside the panels.

The figure draws from the CSV's rows alone, so it can be redrawn from a committed CSV
without running the grid again::

    python -m rhonn_mj.runners.compare_figure docs/comparison/comparison.csv \
        --conf conf/compare.yaml            # writes docs/comparison/comparison.png
"""

from __future__ import annotations

import argparse
import csv
import math
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path

from rhonn_mj.files import atomic_write
from rhonn_mj.palette import CONTROLLER_COLORS, ORACLE, color
from rhonn_mj.sim.units import SCALES
from rhonn_mj.sim.units import scale as unit_scale

__all__ = ["draw", "load_rows", "setting_label", "main"]

#: the ratio at which the colour scale saturates (a cell 100x the best is as dark as 1000x)
WORST = 100.0


def load_rows(path: str | Path) -> list[dict]:
    """The rows of a ``comparison.csv`` (values as the CSV holds them: strings)."""
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"{path}: no such comparison CSV")
    with path.open(newline="") as f:
        rows = list(csv.DictReader(f))
    need = {"controller", "preset", "family", "case", "plant", "sensor", "status"}
    missing = need - set(rows[0] if rows else need)
    if not rows or missing:
        raise ValueError(f"{path}: not a comparison CSV (no rows, or no {sorted(missing)})")
    return rows


def _number(value) -> float | None:
    if value in (None, ""):
        return None
    x = float(value)
    return x if math.isfinite(x) else None


def _oracle(row: Mapping) -> bool:
    return str(row.get("oracle", "")).strip().lower() in ("true", "1")


def setting_label(row: Mapping) -> str:
    """A row's setting, short: ``preset``, ``preset (tuned, N trials)``,
    ``preset (overrides)``; ``[oracle]`` appended for the oracle."""
    label = str(row["preset"])
    if row.get("budget"):
        label += f" (tuned, {row['budget']} trials)"
    elif row.get("overrides"):
        label += f" ({row['overrides']})"
    return label + (" [oracle]" if _oracle(row) else "")


def _ordered(values) -> list:
    return list(dict.fromkeys(values))


def _column_label(case: str, plant: str, cases: list, plants: list) -> str:
    if len(plants) == 1:
        return case
    if len(cases) == 1:
        return plant
    return f"{case}\n{plant}"


def draw(rows: Sequence[Mapping], path: str | Path, units: Mapping[str, str] | None = None):
    """Draw the comparison figure of ``rows`` (dicts as written to or read from
    ``comparison.csv``) into ``path`` (PNG, written atomically). ``units``: family ->
    unit its errors are shown in (default: the rows' unit, else rad)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import LogNorm
    from matplotlib.patches import Patch, Rectangle

    units = dict(units or {})
    families = _ordered(r["family"] for r in rows)
    sensors = _ordered(r["sensor"] for r in rows)
    if not families:
        raise ValueError("no rows to draw")
    layout = {}
    for fam in families:
        sel = [r for r in rows if r["family"] == fam]
        cases, plants = _ordered(r["case"] for r in sel), _ordered(r["plant"] for r in sel)
        columns = _ordered((r["case"], r["plant"]) for r in sel)
        labels = _ordered((r["controller"], setting_label(r)) for r in sel)
        labels.sort(key=lambda kl: (kl[1].endswith("[oracle]"), _kind_order(kl[0])))
        unit = units.get(fam) or next((r.get("unit") for r in sel if r.get("unit")), "rad")
        layout[fam] = (cases, plants, columns, labels, unit)

    cmap = plt.get_cmap("YlOrRd")
    norm = LogNorm(vmin=1.0, vmax=WORST)
    heights = [len(layout[f][3]) + 3 for f in families]
    fig, axes = plt.subplots(
        len(families),
        len(sensors),
        figsize=(4.2 + 2.3 * len(sensors), 0.32 * sum(heights) + 1.6),
        gridspec_kw={"height_ratios": heights},
        squeeze=False,
    )
    for i, fam in enumerate(families):
        cases, plants, columns, labels, unit = layout[fam]
        for j, sensor in enumerate(sensors):
            ax = axes[i, j]
            cell = {
                ((r["controller"], setting_label(r)), (r["case"], r["plant"])): r
                for r in rows
                if r["family"] == fam and r["sensor"] == sensor
            }
            for c, col in enumerate(columns):
                values = {}
                for label in labels:
                    r = cell.get((label, col))
                    rms = _number(r.get("rms_tracking_error")) if r else None
                    if r is not None and r["status"] == "ok" and rms is not None:
                        factor = unit_scale(r.get("unit") or SCALES[unit][0], unit)
                        values[label] = rms * factor
                contenders = [v for (k, lab), v in values.items() if not lab.endswith("[oracle]")]
                best = min(contenders) if contenders else None
                for y, label in enumerate(labels):
                    r = cell.get((label, col))
                    oracle = label[1].endswith("[oracle]")
                    value = values.get(label)
                    if r is None:
                        face, text, ink = "white", "", "black"
                    elif value is None:
                        face, text, ink = "#bbbbbb", r["status"], "black"
                    elif oracle or not best:
                        face, text, ink = "#eeeeee", f"{value:.3g}", "#555555"
                    else:
                        ratio = value / best
                        face = cmap(norm(min(max(ratio, 1.0), WORST)))
                        text = f"{value:.3g}"
                        ink = "white" if ratio > 20 else "black"
                    ax.add_patch(Rectangle((c, y), 1, 1, facecolor=face, edgecolor="white"))
                    if r is not None and r.get("tracking") == "poor":  # ok, but did not track
                        ax.add_patch(Rectangle((c, y), 1, 1, fill=False, hatch="///", lw=0))
                    winner = value is not None and not oracle and value == best
                    if winner:
                        ax.add_patch(
                            Rectangle((c + 0.04, y + 0.06), 0.92, 0.88, fill=False, lw=1.8)
                        )
                    ax.text(
                        c + 0.5,
                        y + 0.5,
                        text,
                        ha="center",
                        va="center",
                        fontsize=7.5,
                        color=ink,
                        fontweight="bold" if winner else "normal",
                    )
            ax.set_xlim(0, len(columns))
            ax.set_ylim(len(labels), 0)
            ax.set_xticks(
                [c + 0.5 for c in range(len(columns))],
                [_column_label(cs, p, cases, plants) for cs, p in columns],
                fontsize=7.5,
                rotation=20,
                ha="left",
                rotation_mode="anchor",
            )
            ax.xaxis.tick_top()
            ax.tick_params(length=0)
            ax.set_yticks([y + 0.5 for y in range(len(labels))])
            if j == 0:
                ax.set_yticklabels([lab for _, lab in labels], fontsize=7.5)
                for tick, (kind, lab) in zip(ax.get_yticklabels(), labels, strict=True):
                    tick.set_color(ORACLE if lab.endswith("[oracle]") else color(kind))
                ax.tick_params(axis="y", pad=12)
                for y, (kind, lab) in enumerate(labels):  # the kind's swatch left of the row
                    swatch = ORACLE if lab.endswith("[oracle]") else color(kind)
                    ax.add_patch(Rectangle((-0.2, y + 0.1), 0.14, 0.8, color=swatch, clip_on=False))
                ax.text(
                    -0.02,
                    1.0 + 2.6 / len(labels),
                    f"{fam}: RMS tracking error [{unit}]",
                    transform=ax.transAxes,
                    ha="right",
                    va="bottom",
                    fontsize=10,
                    fontweight="bold",
                )
            else:
                ax.set_yticklabels([])
            ax.text(
                0.0,
                1.0 + 2.6 / len(labels),
                f"sensor: {sensor}",
                transform=ax.transAxes,
                ha="left",
                va="bottom",
                fontsize=9,
                fontstyle="italic",
            )
            for side in ax.spines.values():
                side.set_visible(False)
    fig.subplots_adjust(left=0.3, right=0.83, top=0.88, bottom=0.08, hspace=0.45, wspace=0.06)
    bar_ax = fig.add_axes((0.9, 0.25, 0.018, 0.5))
    bar = fig.colorbar(plt.cm.ScalarMappable(norm=norm, cmap=cmap), cax=bar_ax)
    bar.set_label("RMS / best non-oracle RMS of its column", fontsize=8)
    ticks = [1, 2, 5, 10, 20, 50, 100]
    bar.set_ticks(ticks, labels=[f"{k}x" for k in ticks[:-1]] + ["100x+"])
    bar.ax.minorticks_off()
    bar.ax.tick_params(labelsize=7)
    kinds = _ordered(r["controller"] for r in rows)
    kinds.sort(key=_kind_order)
    handles = [
        Patch(color=color(k), label=k + (" (oracle)" if color(k) == ORACLE else "")) for k in kinds
    ]
    fig.legend(handles=handles, loc="lower center", ncol=len(handles), fontsize=8, frameon=False)
    fig.suptitle(
        "Who wins where: RMS tracking error per cell; colour = multiple of the column's best "
        "(outlined)",
        fontsize=10,
        y=0.985,
    )
    path = Path(path)
    with atomic_write(path) as tmp:
        fig.savefig(tmp, dpi=110, format="png")
    plt.close(fig)


def _kind_order(kind: str) -> int:
    order = list(CONTROLLER_COLORS)
    return order.index(kind) if kind in order else len(order)


def _units_from(conf: Path) -> dict[str, str]:
    import yaml

    families = (yaml.safe_load(conf.read_text()) or {}).get("families") or {}
    return {name: f.get("unit") for name, f in families.items() if f and f.get("unit")}


def main(argv: list[str] | None = None) -> int:
    """``python -m rhonn_mj.runners.compare_figure CSV [--out PNG] [--conf compare.yaml]``."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("csv", type=Path)
    parser.add_argument("--out", type=Path, default=None, help="default: CSV's dir/comparison.png")
    parser.add_argument("--conf", type=Path, default=None, help="compare.yaml: the families' units")
    args = parser.parse_args(argv)
    try:
        rows = load_rows(args.csv)
        units = _units_from(args.conf) if args.conf else {}
    except (ValueError, OSError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    out = args.out or args.csv.with_name("comparison.png")
    draw(rows, out, units)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
