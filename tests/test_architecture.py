"""The boundaries of the README's diagram, checked on the source (not only promised).

- the controllers (``rhonn_mj/control``) import neither mujoco, nor rerun, nor hydra,
  nor the plant, recording or runner packages;
- only the recording (``rhonn_mj/recording``) imports rerun;
- only the plant side (``rhonn_mj/plant``) imports mujoco (the fleet runner too runs on
  the plant side's batch plant, behind the plant's surface), and the benchmark
  (``rhonn_mj/cli/bench.py``) that times bare stepping;
- nothing but the entry points (``rhonn_mj/cli``) imports them;
- only the oracle (``rhonn_mj/control/oracle``) receives the truth: no other controller
  module mentions it, and only controllers that declare ``needs_truth`` live there;
- the Gymnasium environments (``rhonn_mj/envs``) sit on the plant side and the runners'
  build, never the recording; only they import gymnasium (an optional extra), and
  nothing else of the package imports them;
- ``import rhonn_mj`` (the public API, exported lazily) and ``import rhonn_mj.envs`` (the
  registered ids) load no simulator, Hydra, numba or scipy.
"""

from __future__ import annotations

import ast
import inspect
import subprocess
import sys
from pathlib import Path

import pytest

from rhonn_mj.control.registry import CONTROLLERS

PACKAGE = Path(__file__).resolve().parents[1] / "rhonn_mj"
MODULES = sorted(PACKAGE.rglob("*.py"))


def _imports(path: Path) -> set[str]:
    """Every module ``path`` imports, anywhere in it (lazy imports included)."""
    names = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module:
            names.add(node.module)
    return names


def _importers(top: str) -> set[str]:
    return {
        str(p.relative_to(PACKAGE))
        for p in MODULES
        if any(m == top or m.startswith(top + ".") for m in _imports(p))
    }


def test_the_modules_are_found():
    assert len(MODULES) > 20 and (PACKAGE / "control" / "registry.py") in MODULES


def test_only_the_recording_imports_rerun():
    assert _importers("rerun") and all(p.startswith("recording/") for p in _importers("rerun"))


def test_only_the_plant_side_imports_mujoco():
    assert _importers("mujoco")
    # and the benchmark, which times bare mj_step against the loop
    assert {p for p in _importers("mujoco") if not p.startswith("plant/")} == {"cli/bench.py"}


def test_only_the_entry_points_import_the_entry_points():
    assert _importers("rhonn_mj.cli") and all(
        p.startswith("cli/") for p in _importers("rhonn_mj.cli")
    )


@pytest.mark.parametrize(
    "forbidden",
    ["mujoco", "rerun", "hydra", "rhonn_mj.plant", "rhonn_mj.recording", "rhonn_mj.runners"],
)
def test_controllers_import_no_simulator_recorder_or_runner(forbidden):
    offenders = {p for p in _importers(forbidden) if p.startswith("control/")}
    assert not offenders, f"{forbidden} imported by {sorted(offenders)}"


def test_the_loop_and_results_are_plain_numpy():
    for top in ("mujoco", "rerun", "hydra"):
        assert not {p for p in _importers(top) if p.startswith("sim/")}, top


def test_only_the_oracle_receives_the_truth():
    for kind, cls in CONTROLLERS.items():
        module = cls.__module__
        takes_truth = "truth" in inspect.signature(cls.__init__).parameters
        assert cls.needs_truth == takes_truth, kind
        assert cls.needs_truth == module.startswith("rhonn_mj.control.oracle"), kind
        assert list(inspect.signature(cls.step).parameters) == ["self", "t", "y", "reference"]
    assert any(cls.needs_truth for cls in CONTROLLERS.values())
    for path in (PACKAGE / "control").rglob("*.py"):
        rel = path.relative_to(PACKAGE / "control")
        if rel.parts[0] in ("oracle", "registry.py"):
            continue
        tree = ast.parse(path.read_text())
        words = {n.id for n in ast.walk(tree) if isinstance(n, ast.Name)}
        words |= {n.attr for n in ast.walk(tree) if isinstance(n, ast.Attribute)}
        words |= {n.arg for n in ast.walk(tree) if isinstance(n, ast.arg)}
        words.discard("needs_truth")  # the declaration every controller makes (False)
        assert not {w for w in words if "truth" in w or w.startswith("true_")}, rel


def test_importing_every_controller_loads_no_simulator():
    code = (
        "import sys, rhonn_mj.control.registry, rhonn_mj.sim.loop, rhonn_mj.sim.metrics; "
        "print(sorted(m for m in ('mujoco', 'rerun', 'hydra') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_only_the_envs_import_gymnasium_and_nothing_imports_the_envs():
    assert _importers("gymnasium")
    assert {p for p in _importers("gymnasium") if not p.startswith("envs/")} == set()
    assert {p for p in _importers("rhonn_mj.envs") if not p.startswith("envs/")} == set()


@pytest.mark.parametrize("forbidden", ["rerun", "rhonn_mj.recording"])
def test_the_envs_do_not_record(forbidden):
    assert not {p for p in _importers(forbidden) if p.startswith("envs/")}, forbidden


@pytest.mark.parametrize("module", ["rhonn_mj", "rhonn_mj.envs"])
def test_importing_the_api_loads_no_simulator(module):
    heavy = ("mujoco", "rerun", "hydra", "numba", "scipy", "omegaconf")
    code = f"import sys, {module}; print(sorted(m for m in {heavy!r} if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_the_public_api_names_resolve():
    import rhonn_mj

    assert rhonn_mj.__all__ and set(rhonn_mj.__all__) <= set(dir(rhonn_mj))
    for name in rhonn_mj.__all__:
        assert getattr(rhonn_mj, name) is not None, name
    with pytest.raises(AttributeError, match="no_such_name"):
        rhonn_mj.no_such_name  # noqa: B018


EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


@pytest.mark.parametrize(
    "forbidden",
    ["mujoco", "rerun", "hydra", "rhonn_mj.plant", "rhonn_mj.recording", "rhonn_mj.runners"],
)
def test_example_controllers_keep_the_controller_boundary(forbidden):
    """A plug-in controller (examples/*) obeys the boundary of rhonn_mj/control."""
    sources = sorted(EXAMPLES.rglob("*.py"))
    assert sources
    offenders = [
        str(p.relative_to(EXAMPLES))
        for p in sources
        if any(m == forbidden or m.startswith(forbidden + ".") for m in _imports(p))
    ]
    assert not offenders, f"{forbidden} imported by {offenders}"


def test_the_studies_use_the_public_api_only():
    """``studies/`` (one script per claim of the docs) runs experiments through ``rhonn_mj``'s
    public API: no simulator, recorder, Hydra or package internals of its own."""
    studies = sorted((PACKAGE.parent / "studies").glob("*.py"))
    assert studies
    for path in studies:
        names = _imports(path)
        inner = {n for n in names if n.startswith("rhonn_mj.")}
        heavy = {n for n in names if n.split(".")[0] in ("mujoco", "rerun", "hydra", "numba")}
        assert not inner and not heavy, (path.name, inner | heavy)
