"""Fill the generated blocks of README.md and docs/ from the results files.

A generated block is the text between ``<!-- results:NAME -->`` and ``<!-- /results -->``
in README.md or any page under docs/; NAME is one of :data:`BLOCKS`, each a function of
the results of one study (``results/<study>.json``). Everything is rendered in memory
first: a results file that is missing, truncated (not JSON) or of another study, an
unknown block name or a block left open is a one-line error naming it, exit status 2,
and nothing is written. Results made from other code than the working tree's (a source
file under rhonn_mj/, conf/, models/ or the study changed since their commit, or made
from uncommitted changes) are a one-line warning, not a failure: the smoke check
(``tests/test_studies.py``) is what fails when a number moved.

    python studies/render.py           # rewrite the blocks (each changed file whole, atomically)
    python studies/render.py --check   # exit 1 if any block differs from its rendering (CI)
"""

from __future__ import annotations

import argparse
import os
import re
import sys
import tempfile
from collections.abc import Callable
from pathlib import Path

if __package__ in (None, ""):  # python studies/render.py
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from studies import STUDIES, _results

ROOT = _results.ROOT
OPEN = re.compile(r"^<!-- results:([a-z0-9_]+) -->\s*$")
CLOSE = "<!-- /results -->"


def fmt(x: float | None, scale: float = 1.0) -> str:
    """Three significant figures, trailing zeros kept (35.0, 0.0813, 285); 1143 whole."""
    if x is None:
        return "n/a"
    value = x * scale
    if abs(value) >= 1000:
        return f"{value:.0f}"
    text = f"{value:#.3g}"
    if "e" in text:
        return f"{value:.3g}"
    return text.rstrip(".")


def percent(x: float) -> str:
    """A fraction as a percentage, two significant figures below 10 %: 0, 0.06 %, 1.6 %, 27 %."""
    if x == 0:
        return "0"
    return f"{100 * x:.0f} %" if x >= 0.1 else f"{100 * x:.2g} %"


def _disturbance(run: dict) -> str:
    if run["disturbance"] == "none" or run["disturbance_amplitude"] == 0:
        return "0"
    if run["disturbance"] == "sine":
        omega = 2 * 3.141592653589793 * run["disturbance_frequency_hz"]
        return f"{run['disturbance_amplitude']:g} sin {omega:.3g}t"
    return run["disturbance"]


def _source(study: str, data: dict) -> str:
    prov = data.get("provenance") or {}
    commit = (prov.get("commit") or "unknown")[:10]
    return (
        f"*Rendered by `python studies/render.py` from `results/{study}.json` "
        f"(`{data.get('command')}`, commit `{commit}`); do not edit by hand.*"
    )


def _label(run: dict) -> str:
    label = run["label"]
    if label.endswith(", supervisor off"):
        return "same, `controller.supervisor.enabled=false`"
    return f"`{label}`"


def arm_table(data: dict) -> str:
    """The arm's presets: every column of docs/results/arm.md."""
    rows = [
        "| preset | supervisor | d(t) [N m] | RMS error [mrad] | max error [mrad] "
        "| RMS obs. error x1 [mrad], x2 [mrad/s] | supervisor active |",
        "|---|---|---|---|---|---|---|",
    ]
    for run in data["runs"]:
        m = run["metrics"]
        obs = ", ".join(fmt(v, 1e3) for v in m["rms_observer_error"])
        rows.append(
            f"| {_label(run)} | {'on' if run['supervisor'] else 'off'} | {_disturbance(run)} "
            f"| **{fmt(m['rms_tracking_error'], 1e3)}** | {fmt(m['max_tracking_error'], 1e3)} "
            f"| {obs} | {percent(m['supervisor_active_fraction'])} |"
        )
    return "\n".join(rows) + "\n\n" + _source("arm_presets", data)


def arm_headline(data: dict) -> str:
    """The README's headline table: tracking error of the arm's presets."""
    horizon = {run["sim_duration_s"] for run in data["runs"]}
    t_start = {run["metrics"]["t_start"] for run in data["runs"]}
    rows = [
        f"| preset (the arm, y_d = sin t, {'/'.join(f'{h:g}' for h in sorted(horizon))} s; "
        f"errors from t = {'/'.join(f'{t:g}' for t in sorted(t_start))} s) | supervisor "
        "| d(t) [N m] | RMS error [mrad] | max error [mrad] |",
        "|---|---|---|---|---|",
    ]
    for run in data["runs"]:
        m = run["metrics"]
        rows.append(
            f"| {_label(run)} | {'on' if run['supervisor'] else 'off'} | {_disturbance(run)} "
            f"| **{fmt(m['rms_tracking_error'], 1e3)}** | {fmt(m['max_tracking_error'], 1e3)} |"
        )
    return "\n".join(rows) + "\n\n" + _source("arm_presets", data)


def supervisor_cases(data: dict) -> str:
    """The supervisor's choices on ``supervisor_poor_init``, the whole run from t = 0."""
    from studies.supervisor_cases import COMMON, DESCRIPTION

    rows = [
        "| supervisor of `supervisor_poor_init` | RMS [mrad] | all-time max [mrad] "
        "| saturated | active |",
        "|---|---|---|---|---|",
    ]
    for run in data["runs"]:
        m = run["metrics"]
        settings = [o for o in run["overrides"] if o not in COMMON]
        what = DESCRIPTION.get(run["label"], run["label"])
        if settings:
            what += f" (`{' '.join(settings)}`)"
        rows.append(
            f"| {what} | {fmt(m['rms_tracking_error'], 1e3)} "
            f"| {fmt(m['max_tracking_error'], 1e3)} | {percent(m['saturation_fraction'])} "
            f"| {percent(m['supervisor_active_fraction'])} |"
        )
    return "\n".join(rows) + "\n\n" + _source("supervisor_cases", data)


def rig_presets(data: dict) -> str:
    """One setting per relative degree on the three rigs (``heli_course``), in degrees."""
    from studies.rig_presets import PLANTS

    deg = 180.0 / 3.141592653589793
    rows = [
        "| relative degree | plant | RMS heading error [deg] | max [deg] | saturated |",
        "|---|---|---|---|---|",
    ]
    seen = set()
    for run in data["runs"]:
        m = run["metrics"]
        rho, plant = run["label"].split(", ")
        degree = rho[-1]
        if degree not in seen:
            seen.add(degree)
            degree += " (lag kept, `heli_rho3`)" if degree == "3" else " (lag ignored, `heli_rho2`)"
        rows.append(
            f"| {degree} | {PLANTS[plant]} | **{fmt(m['rms_tracking_error'], deg)}** "
            f"| {fmt(m['max_tracking_error'], deg)} | {percent(m['saturation_fraction'])} |"
        )
    return "\n".join(rows) + "\n\n" + _source("rig_presets", data)


def _by_label(data: dict) -> dict[str, dict]:
    return {run["label"]: run["metrics"] for run in data["runs"]}


def sensors_table(data: dict) -> str:
    """Each sensor on the nominal rig (``heli_rho3``, deg) and the arm (``paper_sim1``, mrad);
    a delay's two modes share a row when they give the same numbers."""
    from studies.sensors import SENSORS

    deg = 180.0 / 3.141592653589793
    runs = _by_label(data)
    rows = [
        "| sensor | heli_course, nominal rig, rho = 3: RMS [deg] (saturated) "
        "| paper_sim1 arm: RMS [mrad] |",
        "|---|---|---|",
    ]
    labels = [label for label, _ in SENSORS]
    done = set()
    for label in labels:
        if label in done:
            continue
        rig, arm = runs[f"rig | {label}"], runs[f"arm | {label}"]
        if label.endswith(", suite"):
            twin = label.replace(", suite", ", mujoco")
            if runs[f"rig | {twin}"] == rig and runs[f"arm | {twin}"] == arm:
                done.add(twin)
                label = label.replace(", suite", " (suite or mujoco)")
        sat = rig["saturation_fraction"]
        cell = fmt(rig["rms_tracking_error"], deg) + (f" ({percent(sat)})" if sat else "")
        rows.append(f"| {label} | {cell} | {fmt(arm['rms_tracking_error'], 1e3)} |")
    return "\n".join(rows) + "\n\n" + _source("sensors", data)


def sensors_noisy(data: dict) -> str:
    """``heli_rho3`` against ``heli_rho3_noisy`` with the ideal and the cheap sensor."""
    from studies.sensors import NOISY, PLANTS

    deg = 180.0 / 3.141592653589793
    runs = _by_label(data)
    rows = [
        "| `heli_course`, RMS heading error [deg] (saturated) | light | nominal | heavy |",
        "|---|---|---|---|",
    ]
    for label, _ in NOISY:
        cells = []
        for plant in PLANTS:
            m = runs[f"noisy | {label} | {plant}"]
            sat = m["saturation_fraction"]
            cells.append(
                fmt(m["rms_tracking_error"], deg) + (f" ({percent(sat)})" if sat >= 0.01 else "")
            )
        rows.append(f"| {label} | " + " | ".join(cells) + " |")
    return "\n".join(rows) + "\n\n" + _source("sensors", data)


def rig_failures(data: dict) -> str:
    """The settings of ``heli_rho3`` that do not work on the rig (``heli_course``), in degrees."""
    from studies.rig_failures import COMMON, DESCRIPTION

    deg = 180.0 / 3.141592653589793
    rows = ["| settings | RMS [deg] | max [deg] | saturated |", "|---|---|---|---|"]
    for run in data["runs"]:
        m = run["metrics"]
        settings = " ".join(o for o in run["overrides"] if o not in COMMON)
        rms = fmt(m["rms_tracking_error"], deg)
        if m["status"] == "diverged":
            rms = f"diverges at {fmt(m['diverged_at'])} s ({rms} until then)"
        elif m["status"] != "ok":
            rms = f"{m['status']} ({rms})"
        rows.append(
            f"| `{settings}` ({DESCRIPTION[run['label']]}) | {rms} "
            f"| {fmt(m['max_tracking_error'], deg)} | {percent(m['saturation_fraction'])} |"
        )
    return "\n".join(rows) + "\n\n" + _source("rig_failures", data)


#: block name -> (study, renderer)
BLOCKS: dict[str, tuple[str, Callable[[dict], str]]] = {
    "arm_table": ("arm_presets", arm_table),
    "arm_headline": ("arm_presets", arm_headline),
    "supervisor_cases": ("supervisor_cases", supervisor_cases),
    "rig_presets": ("rig_presets", rig_presets),
    "rig_failures": ("rig_failures", rig_failures),
    "sensors_table": ("sensors", sensors_table),
    "sensors_noisy": ("sensors", sensors_noisy),
}


class RenderError(ValueError):
    pass


def pages() -> list[Path]:
    return [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]


def render_text(text: str, rel: str, results: dict[str, dict]) -> str:
    """``text`` with each generated block replaced by its rendering."""
    out: list[str] = []
    lines = text.splitlines(keepends=True)
    i = 0
    while i < len(lines):
        match = OPEN.match(lines[i].rstrip("\n"))
        out.append(lines[i])
        i += 1
        if not match:
            continue
        name = match.group(1)
        if name not in BLOCKS:
            raise RenderError(
                f"{rel}:{i}: unknown results block {name!r}; known: {', '.join(BLOCKS)}"
            )
        end = next((j for j in range(i, len(lines)) if lines[j].strip() == CLOSE), None)
        if end is None:
            raise RenderError(f"{rel}:{i}: results block {name!r} has no closing {CLOSE}")
        study, renderer = BLOCKS[name]
        if study not in results:
            results[study] = _results.load(study)
        out.append(renderer(results[study]).rstrip("\n") + "\n")
        out.append(lines[end])
        i = end + 1
    return "".join(out)


def _write_atomic(path: Path, text: str) -> None:
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w") as fh:
            fh.write(text)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="fail on any stale block")
    args = parser.parse_args(argv)
    results: dict[str, dict] = {}
    changed: dict[Path, str] = {}
    try:
        for path in pages():
            rel = path.relative_to(ROOT).as_posix()
            text = path.read_text()
            new = render_text(text, rel, results)
            if new != text:
                changed[path] = new
    except (RenderError, _results.ResultsError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    for study, data in results.items():
        study_file = (STUDIES.get(study) or "").replace(".", "/") + ".py"
        warning = _results.staleness(study, data, study_file if study in STUDIES else None)
        if warning:
            print(f"warning: {warning}", file=sys.stderr)
    if args.check:
        for path in changed:
            print(
                f"error: {path.relative_to(ROOT)}: a generated block differs from its results "
                f"(hand edit or stale); run python studies/render.py",
                file=sys.stderr,
            )
        return 1 if changed else 0
    for path, text in changed.items():
        _write_atomic(path, text)
        print(f"rendered {path.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
