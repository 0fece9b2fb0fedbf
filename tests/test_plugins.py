"""Controllers from outside the package (docs/own_controller.md).

The example package ``examples/pd_controller`` (a PD in numpy, kind ``pd``, and the same
PD with a numba kernel, kind ``pd_numba``) is found the two ways a user registers one:
its entry points (a real ``.dist-info`` with the example's own ``entry_points``, written
to a directory on the Python path, which ``importlib.metadata`` reads as an installed
package) and the dotted paths of ``RHONN_MJ_CONTROLLERS``. It runs through the entry
points as a user runs them, with its own config directory (presets, a compare grid, a
tune preset), and nothing of ``rhonn_mj`` or ``conf/`` names it. A plug-in that breaks
the contract is refused in one line naming it and what is missing, exit status 2.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
import tomllib
from pathlib import Path

import numpy as np
import pytest
from conftest import ROOT, compose_config

from rhonn_mj.control import registry
from rhonn_mj.control.registry import (
    CONTROLLERS,
    ENV_VAR,
    PluginError,
    controller_class,
    make_controller,
)
from rhonn_mj.runners.experiment import build
from rhonn_mj.sim.protocols import (
    CompiledController,
    Controller,
    contract_problems,
    kernel_of,
)

EXAMPLE = ROOT / "examples" / "pd_controller"
CONF = EXAMPLE / "conf"
DOTTED = "pd=pd_controller.pd:PDController,pd_numba=pd_controller.pd:CompiledPDController"
SHORT = ["experiment=paper_sim1", "sim.duration=1", "metrics.t_start=0.5"]
NOTE = "has no compiled step"


@pytest.fixture
def plugins(monkeypatch, tmp_path):
    """``RHONN_MJ_CONTROLLERS`` set to what the test gives, the example and ``tmp_path``
    importable; the registry reads it again, and forgets it after the test."""

    def use(value: str, **modules: str) -> None:
        for name, source in modules.items():
            (tmp_path / f"{name}.py").write_text(textwrap.dedent(source))
        monkeypatch.setenv(ENV_VAR, value)
        registry.discover(refresh=True)

    monkeypatch.syspath_prepend(str(EXAMPLE))
    monkeypatch.syspath_prepend(str(tmp_path))
    yield use
    monkeypatch.undo()
    registry.discover(refresh=True)
    for name in [m for m in sys.modules if m.startswith("bad_ctrl")]:
        del sys.modules[name]


def _installed(site: Path, name: str, entry_points: dict[str, str]) -> Path:
    """A ``.dist-info`` of distribution ``name`` declaring ``entry_points`` (kind ->
    target) in the plug-in group, in ``site``: on the path, an installed package."""
    info = site / f"{name.replace('-', '_')}-0.1.0.dist-info"
    info.mkdir(parents=True)
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {name}\nVersion: 0.1.0\n")
    lines = "".join(f"{kind} = {target}\n" for kind, target in entry_points.items())
    (info / "entry_points.txt").write_text(f"[{registry.ENTRY_POINT_GROUP}]\n{lines}")
    return site


def _env(route: str, tmp_path: Path, dotted: str = DOTTED) -> dict:
    """The environment of a user's process: the example importable, registered by its
    entry points (``route="entry_point"``: a ``.dist-info`` of the example's
    pyproject.toml) or by ``RHONN_MJ_CONTROLLERS``."""
    env = {k: v for k, v in os.environ.items() if k != ENV_VAR}
    paths = [str(EXAMPLE)]
    if route == "entry_point":
        project = tomllib.loads((EXAMPLE / "pyproject.toml").read_text())["project"]
        group = project["entry-points"][registry.ENTRY_POINT_GROUP]
        paths.append(str(_installed(tmp_path / "site", project["name"], group)))
    else:
        env[ENV_VAR] = dotted
    env["PYTHONPATH"] = os.pathsep.join([*paths, env.get("PYTHONPATH", "")]).rstrip(os.pathsep)
    return env


def _script(name: str, *args: str, cwd: Path, env: dict, timeout: float = 600):
    return subprocess.run(
        [sys.executable, str(ROOT / "experiments" / name), *args],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        timeout=timeout,
    )


def _errors(stderr: str) -> list[str]:
    return [line for line in stderr.splitlines() if line.startswith("error")]


# --------------------------------------------------------------------------- the contract


def test_every_built_in_controller_meets_the_contract():
    for cls in CONTROLLERS.values():
        assert contract_problems(cls) == [], cls
    pid = make_controller({"kind": "pid"}, relative_degree=2, dt=1e-3, u_limits=(-30.0, 30.0))
    assert isinstance(pid, Controller) and isinstance(pid, CompiledController)
    assert kernel_of(pid) is not None


def test_the_registry_reads_no_plugin_until_asked():
    code = (
        "import sys; import rhonn_mj.control.registry as r; "
        "print(r._found is None); r.controller_class('pid'); "
        "print('pd_controller' in sys.modules); r.controller_class('pd'); "
        "print('pd_controller' in sys.modules)"
    )
    out = subprocess.run(
        [sys.executable, "-c", code],
        env=_env("dotted", Path()),
        capture_output=True,
        text=True,
        check=True,
    )
    assert out.stdout.split() == ["True", "False", "True"]


def test_the_example_registers_and_builds(plugins):
    plugins(DOTTED)
    assert registry.kinds()[-2:] == ["pd", "pd_numba"]
    for kind, compiled in (("pd", False), ("pd_numba", True)):
        cls = controller_class(kind)
        assert cls.__module__ == "pd_controller.pd" and contract_problems(cls) == []
        c = make_controller({"kind": kind}, relative_degree=2, dt=1e-3, u_limits=(-30.0, 30.0))
        assert isinstance(c, Controller)
        assert (kernel_of(c) is not None) is compiled
    with pytest.raises(ValueError, match="controller.bandwidth"):  # its own checks, named
        make_controller(
            {"kind": "pd", "bandwidth": -1.0}, relative_degree=2, dt=1e-3, u_limits=(-1, 1)
        )


def test_the_example_compiled_is_its_python_loop_bit_for_bit(plugins):
    plugins(DOTTED)
    search = f"hydra.searchpath=[file://{CONF}]"
    runs = {}
    for kind in ("pd", "pd_numba"):
        setup = build(compose_config(*SHORT, f"controller={kind}", "recording=off", search))
        runs[kind] = [setup.simulate(compiled=c) for c in (None, False)]
    fast, python = runs["pd_numba"]
    assert (fast.loop, python.loop) == ("compiled", "python")
    for name in ("y", "x_true", "outputs"):
        assert np.array_equal(getattr(fast, name), getattr(python, name)), name
    numpy_pd = runs["pd"][0]
    assert numpy_pd.loop == "python" and numpy_pd.status == "ok"
    # the numpy class and the kernel are one law: the same run to rounding
    assert np.allclose(numpy_pd.outputs, fast.outputs, rtol=0, atol=1e-9)
    assert abs(fast.tracking_error[-500:]).max() < 0.01  # it tracks: within 10 mrad


_BAD = """
import os
from dataclasses import dataclass
from rhonn_mj.control.base import ControllerConfig

@dataclass
class PDConfig(ControllerConfig):
    kind: str = "pd"
    bandwidth: float = 1.0
    b0: float = 1.0
    derivative_filter: float = 1.0

class NoStep:                       # no step(), no Config
    kind = "pd"
    nominal_gain = None
    def reset(self): ...

class Complete:                     # the contract, as far as a class shows it
    kind = "pd"
    Config = PDConfig
    nominal_gain = None
    def __init__(self, config, *, relative_degree, dt, u_limits, nsim=1): ...
    def reset(self): ...
    def step(self, t, y, reference): ...

@dataclass
class OtherConfig(ControllerConfig):
    kind: str = "other"

class OtherKind(Complete):          # registered under another name than its kind
    kind = "other"
    Config = OtherConfig

class WrongSchema(Complete):        # Config.kind defaults to "pd", the class is "pd2"
    kind = "pd2"

class OldConstructor(Complete):     # the constructor lacks the loop's arguments
    def __init__(self, config, dt): ...

class NoOutputs(Complete):          # builds, but gives the loop no outputs
    pass

def make_pd():
    return None
"""

BAD_CASES = {
    "module": ("pd=bad_ctrl_nothing.here:PD", "cannot import module 'bad_ctrl_nothing.here'"),
    "attribute": ("pd=bad_ctrl:Nope", "module 'bad_ctrl' has no 'Nope'"),
    "function": ("pd=bad_ctrl:make_pd", "missing a class (it is a function)"),
    "module object": ("pd=bad_ctrl:os", "missing a class (it is a module)"),
    "parts": ("pd=bad_ctrl:NoStep", "missing step(), Config"),
    "kind": ("pd=bad_ctrl:OtherKind", "the class's kind is 'other', not 'pd'"),
    "schema": ("pd2=bad_ctrl:WrongSchema", "missing Config.kind defaulting to 'pd2'"),
    "constructor": (
        "pd=bad_ctrl:OldConstructor",
        "missing a constructor (config, *, relative_degree, dt, u_limits, nsim)",
    ),
    "outputs": ("pd=bad_ctrl:NoOutputs", "the controller built has no signals, outputs"),
    "built in": ("pid=bad_ctrl:Complete", "the kind 'pid' is built in"),
    "form": ("bad_ctrl:Complete", "is not of the form kind=module:Class"),
    "twice": ("pd=bad_ctrl:NoStep,pd=bad_ctrl:OtherKind", "the kind 'pd' is declared twice"),
}


@pytest.mark.parametrize("case", list(BAD_CASES))
def test_a_bad_plugin_is_one_line_naming_it(plugins, case):
    value, expected = BAD_CASES[case]
    plugins(value, bad_ctrl=_BAD)
    kind = value.partition("=")[0] if "=" in value else "mine"  # a kind nobody declares
    with pytest.raises(PluginError) as info:
        make_controller({"kind": kind}, relative_degree=2, dt=1e-3, u_limits=(-1.0, 1.0))
    message = str(info.value)
    assert "\n" not in message and expected in message, message
    if case != "form":
        target = value.split(",")[-1].partition("=")[2]
        assert f"controller plug-in {kind!r} ({target})" in message, message
    if case not in ("built in",):  # a broken plug-in leaves the built-in kinds usable
        assert controller_class("pid") is CONTROLLERS["pid"]


def test_entry_points_are_found_and_the_variable_replaces_them(plugins, monkeypatch, tmp_path):
    site = _installed(tmp_path / "site", "broken-pd", {"pd": "bad_ctrl_nothing:PD"})
    monkeypatch.syspath_prepend(str(site))
    plugins("")
    with pytest.raises(PluginError, match=r"'pd' \(bad_ctrl_nothing:PD\).*broken-pd"):
        controller_class("pd")
    plugins("pd=pd_controller.pd:PDController")  # the process's own choice wins
    assert controller_class("pd").__qualname__ == "PDController"


def test_an_unknown_kind_lists_the_plugins(plugins):
    plugins(DOTTED)
    with pytest.raises(ValueError, match=r"known: rhonn, .*computed_torque, pd, pd_numba"):
        controller_class("pdd")


def test_a_tune_preset_is_found_in_the_user_config_dir():
    from rhonn_mj.cli.common import check_config_dirs
    from rhonn_mj.runners.exit_status import SettingError
    from rhonn_mj.runners.tune import check_preset

    for argv in (
        ["--config-dir", str(CONF), "tune=arm_pd"],
        [f"hydra.searchpath=[file://{CONF}]", "tune=arm_pd"],
    ):
        check_preset(argv, [ROOT / "conf", *check_config_dirs(argv)])
    with pytest.raises(SettingError, match="no preset 'arm_pd'"):
        check_preset(["tune=arm_pd"], ROOT / "conf")


def test_nothing_of_the_package_names_the_example():
    files = [*(ROOT / "rhonn_mj").rglob("*.py"), *(ROOT / "conf").rglob("*.yaml")]
    named = [f for f in files if "pd_controller" in f.read_text() or "pd_numba" in f.read_text()]
    assert named == []


# --------------------------------------------------------------------------- entry points


BROKEN = {
    "missing parts": ("pd=bad_ctrl:NoStep", "missing step(), Config"),
    "names nothing": ("pd=bad_ctrl_nothing:PD", "cannot import module 'bad_ctrl_nothing'"),
    "not a class": ("pd=bad_ctrl:make_pd", "missing a class (it is a function)"),
}
TOOLS = {
    "run.py": ["controller=pd", *SHORT, "recording=off"],
    "compare.py": ["--config-name", "compare_pd", "sensors=[ideal]"],
    "fleet.py": ["controller=pd", *SHORT, "recording=off", "fleet.nsim=2"],
    "tune.py": ["-m", "tune=arm_pd", "hydra.sweeper.n_trials=2", "sim.duration=1"],
}


@pytest.mark.parametrize(
    "tool, case",
    [("run.py", case) for case in BROKEN] + [(tool, "missing parts") for tool in TOOLS][1:],
)
def test_a_bad_plugin_exits_2_from_every_entry_point(tool, case, tmp_path):
    value, expected = BROKEN[case]
    if tool == "tune.py":  # its preset tunes pd_numba
        value = f"{value},pd_numba={value.partition('=')[2]}"
    (tmp_path / "bad_ctrl.py").write_text(textwrap.dedent(_BAD))
    env = _env("dotted", tmp_path, dotted=value)
    env["PYTHONPATH"] = os.pathsep.join([str(tmp_path), env["PYTHONPATH"]])
    out_dir = tmp_path / "out"
    dirs = [f"hydra.run.dir={out_dir}", f"hydra.sweep.dir={out_dir}"]
    proc = _script(tool, "--config-dir", str(CONF), *TOOLS[tool], *dirs, cwd=tmp_path, env=env)
    errors = _errors(proc.stderr)
    assert proc.returncode == 2, proc.stderr[-2000:]
    assert len(errors) == 1 and "controller plug-in 'pd" in errors[0], proc.stderr[-2000:]
    assert expected in errors[0] and "Traceback" not in proc.stderr
    written = {p.name for p in out_dir.rglob("*")} if out_dir.exists() else set()
    assert not written & {"metrics.json", "comparison.csv", "fleet.json", "trial.json"}


@pytest.mark.slow
def test_the_example_runs_through_run_compare_fleet_and_tune(tmp_path):
    """The example, registered by its entry points, with its own config directory."""
    env = _env("entry_point", tmp_path)
    cd = ["--config-dir", str(CONF)]

    def script(name, *args):
        proc = _script(name, *cd, *args, cwd=tmp_path, env=env)
        assert proc.returncode == 0, proc.stderr[-3000:]
        return proc

    # single runs: the numpy PD on the Python loop (said once), the numba PD compiled
    py = script("run.py", "controller=pd", *SHORT, "recording=off", f"hydra.run.dir={tmp_path}/pd")
    assert py.stderr.count(NOTE) == 1 and "'pd'" in py.stderr
    fast = script(
        "run.py", "controller=pd_numba", *SHORT, "recording=file", f"hydra.run.dir={tmp_path}/pdn"
    )
    assert NOTE not in fast.stderr
    m_py = json.loads((tmp_path / "pd" / "metrics.json").read_text())
    m_fast = json.loads((tmp_path / "pdn" / "metrics.json").read_text())
    assert (m_py["loop"], m_fast["loop"]) == ("python", "compiled")
    assert (m_py["controller"], m_fast["controller"]) == ("pd", "pd_numba")
    assert m_fast["status"] == "ok" and m_fast["rms_tracking_error"] < 0.01
    assert abs(m_py["rms_tracking_error"] - m_fast["rms_tracking_error"]) < 1e-9
    from recordings import read, temporal_rows  # the plug-in's signals, recorded

    chunks = read(tmp_path / "pdn" / "run.rrd")
    assert temporal_rows(chunks["/controller/observer"]) == m_fast["control_steps"] == 1000

    # figures from the recorded run: the PD's estimate of x2 against the truth
    figures = subprocess.run(
        [sys.executable, str(ROOT / "experiments" / "figures.py"), str(tmp_path / "pdn")]
        + ["--out", str(tmp_path / "fig")],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
    )
    assert figures.returncode == 0, figures.stderr
    assert (tmp_path / "fig" / "observer_error_x2.png").is_file()

    # the user's own compare grid (one case, one sensor of it): the plug-ins are rows
    cmp = script(
        "compare.py",
        "--config-name",
        "compare_pd",
        "sensors=[ideal]",
        "families.arm.cases=[{name:paper_sim1,experiment:paper_sim1}]",
        'overrides=["sim.duration=1","metrics.t_start=0.5"]',
        f"hydra.run.dir={tmp_path}/cmp",
    )
    assert cmp.stderr.count(NOTE) == 1  # once, for the numpy PD, over its runs
    rows = (tmp_path / "cmp" / "comparison.csv").read_text().splitlines()
    by_kind = {r.split(",")[0]: r for r in rows[1:]}
    assert set(by_kind) == {"pd", "pd_numba", "pid", "rhonn"}
    assert all(",ok," in r for r in rows[1:])
    assert "| pd_numba |" in (tmp_path / "cmp" / "comparison.md").read_text()

    # a fleet of the compiled PD and one of the numpy PD: the same numbers
    fleets = {}
    for kind in ("pd_numba", "pd"):
        script(
            "fleet.py",
            f"controller={kind}",
            *SHORT,
            "fleet.nsim=3",
            "fleet.vary=[yaw_damping]",
            "plant.yaw_damping=0.1",
            "recording=off",
            f"hydra.run.dir={tmp_path}/fleet_{kind}",
        )
        fleets[kind] = json.loads((tmp_path / f"fleet_{kind}" / "fleet.json").read_text())
    assert [fleets[k]["summary"]["compiled"] for k in ("pd_numba", "pd")] == [True, False]
    rms = {k: [r["rms_tracking_error"] for r in f["runs"]] for k, f in fleets.items()}
    assert len(rms["pd"]) == 3 and np.allclose(rms["pd"], rms["pd_numba"], rtol=0, atol=1e-9)

    # tuning with the user's tune preset: 2 trials
    script(
        "tune.py",
        "-m",
        "tune=arm_pd",
        "hydra.sweeper.n_trials=2",
        *SHORT[1:],
        f"hydra.sweep.dir={tmp_path}/tune",
    )
    trials = sorted((tmp_path / "tune").glob("*/trial.json"))
    assert len(trials) == 2
    for trial in trials:
        doc = json.loads(trial.read_text())
        assert doc["runs_not_ok"] == 0 and "controller.bandwidth" in doc["params"]
    assert "best_params" in (tmp_path / "tune" / "optimization_results.yaml").read_text()
