"""A battery of bad inputs to the tools, generated where it can be (issue 18): each of
the settings of ``compare`` (its grid), of a ``tuned.yaml``, of a fleet (``fleet.*``),
of ``--gather`` (each entry of a shard's files), of a tuning (``tune.*``) and of the
equal budget (``budget.*``) set to a bad value.

Each must fail before any simulation, with one line that names the setting or the file,
and with nothing written (a bad setting: status 2 at the entry points).
``python -m pytest tests/test_tools_bad_input_battery.py -q -s`` prints how many inputs
it tries (docs/reliability.md, "The tools' bad-input battery").
"""

from __future__ import annotations

import copy
import dataclasses
import json
import math
import shutil

import pytest
from conftest import compose_config, run_script
from hydra.errors import HydraException
from omegaconf import OmegaConf
from omegaconf.errors import OmegaConfBaseException

from rhonn_mj.config import FleetConfig
from rhonn_mj.runners import compare as compare_module
from rhonn_mj.runners import equal_budget as budget_module
from rhonn_mj.runners import fleet as fleet_module
from rhonn_mj.runners.compare import (
    CompareBudget,
    CompareCase,
    CompareConfig,
    CompareFamily,
    ComparePreset,
    run_comparison,
)
from rhonn_mj.runners.exit_status import SettingError

BAD_STRING = "bogus"
FREE_TEXT = {"name"}  # a case's name is a label: any text is fine

# --------------------------------------------------------------------------- compare


def _grid() -> CompareConfig:
    return CompareConfig(
        families={
            "rig": CompareFamily(
                unit="deg",
                plants=["heli_yaw"],
                cases=[CompareCase(name="c", experiment="heli_course", nominal_g=2.0)],
                controllers=[
                    ComparePreset(kind="adrc", preset="heli_adrc", overrides=["controller.b0=2.0"])
                ],
            )
        },
        sensors=["ideal"],
        overrides=["sim.duration=0.5"],
    )


def _bad_values(value):
    """Bad values for a leaf of the grid, by its type."""
    if isinstance(value, bool):
        return []
    if isinstance(value, int | float):
        return [math.nan, math.inf, -1.0, 0.0]
    if isinstance(value, str):
        return [BAD_STRING]
    if isinstance(value, list):
        if value and isinstance(value[0], str):
            return [[], [BAD_STRING], [*value, BAD_STRING]]
        return [[]]
    return []


def _bad_leaf(path, value):
    bad = _bad_values(value)
    if path[-1] == "overrides":  # no overrides is fine
        bad = [b for b in bad if b != []]
    return bad


def _compare_cases():
    """(path, bad value) for every leaf of the grid: a path of attribute names and
    list indices from the CompareConfig."""
    cases = []

    def walk(node, path):
        if dataclasses.is_dataclass(node):
            for f in dataclasses.fields(node):
                if f.name in ("budget", "resume", "tuned"):  # budget: equal budget's below
                    continue
                walk(getattr(node, f.name), (*path, f.name))
        elif isinstance(node, dict):
            for key, value in node.items():
                walk(value, (*path, key))
        elif isinstance(node, list) and node and dataclasses.is_dataclass(node[0]):
            cases.append((path, []))
            for i, value in enumerate(node):
                walk(value, (*path, i))
        elif path[-1] not in FREE_TEXT:
            for bad in _bad_leaf(path, node):
                cases.append((path, bad))

    walk(_grid(), ())
    cases.append((("tuned",), "/no/such/tuned.yaml"))
    return cases


def _set(grid, path, value):
    node = grid
    for key in path[:-1]:
        node = node[key] if isinstance(node, dict | list) else getattr(node, key)
    if isinstance(node, dict | list):
        node[path[-1]] = value
    else:
        setattr(node, path[-1], value)


def _name(path) -> str:
    return ".".join(f"[{p}]" if isinstance(p, int) else p for p in path).replace(".[", "[")


# nominal_g = 0 or a negative gain and a sim.duration of 0 are checked where they are
# used: a value that is not rejected before the run would be a row of status error
COMPARE = _compare_cases()


@pytest.mark.parametrize(("path", "bad"), COMPARE, ids=[f"{_name(p)}={b!r}" for p, b in COMPARE])
def test_a_bad_comparison_setting_is_named_before_any_run(tmp_path, monkeypatch, path, bad):
    built = []
    monkeypatch.setattr(compare_module, "build", lambda *a, **k: built.append(a))
    grid = _grid()
    _set(grid, path, copy.deepcopy(bad))
    out = tmp_path / "out"
    with pytest.raises(ValueError) as info:
        run_comparison(grid, compose=lambda o: compose_config(*o), out_dir=out, quiet=True)
    message = str(info.value)
    assert "\n" not in message
    last = [p for p in path if not isinstance(p, int)][-1]
    assert last in message or (isinstance(bad, str) and bad in message), message
    assert not out.exists() and not built


def test_the_compare_entry_point_exits_2_with_one_line(tmp_path):
    proc = run_script(
        "compare.py", f"hydra.run.dir={tmp_path / 'out'}", "sensors=[ideal,sonar]", cwd=tmp_path
    )
    assert proc.returncode == 2, proc.stderr
    assert proc.stderr.startswith("error: compare.sensors: no sensor preset 'sonar'")
    assert "Traceback" not in proc.stderr
    assert not list((tmp_path / "out").glob("comparison*"))


# --------------------------------------------------------------------------- tuned.yaml

TUNED = {
    "n_trials": 7,
    "sensor": "ideal",
    "families": {
        "rig": [
            {
                "kind": "adrc",
                "preset": "heli_adrc",
                "tune": "heli_adrc",
                "experiment": "heli_course",
                "objective": 0.01,
                "overrides": ["controller.observer_bandwidth=60.0"],
            }
        ]
    },
}
REQUIRED = {"n_trials", "sensor", "families", "kind", "preset", "experiment", "overrides"}
BAD_ENTRY = {
    "kind": ["pid", 5],
    "preset": ["nosuch", 5],
    "overrides": ["controller.observer_bandwidth=60", [5], ["observer_bandwidth"]],
}


def _tuned_cases():
    cases = []
    for key in ("n_trials", "sensor", "families"):
        cases.append((f"{key} removed", (key,), None, key))
        cases.append((f"{key} mistyped", (key,), "rename", key + "x"))
    for bad in (0, -1, "seven", 2.5):
        cases.append((f"n_trials={bad!r}", ("n_trials",), bad, "n_trials"))
    cases.append(("sensor=5", ("sensor",), 5, "sensor"))
    cases.append(("families=[]", ("families",), [], "families"))
    cases.append(("families.boat", ("families",), {"boat": TUNED["families"]["rig"]}, "boat"))
    for key in TUNED["families"]["rig"][0]:
        path = ("families", "rig", 0, key)
        if key in REQUIRED:
            cases.append((f"entry {key} removed", path, None, key))
        cases.append((f"entry {key} mistyped", path, "rename", key + "x"))
        for bad in BAD_ENTRY.get(key, []):
            cases.append((f"entry {key}={bad!r}", path, bad, key))
    cases.append(
        (
            "entry overrides key mistyped",
            ("families", "rig", 0, "overrides"),
            ["controller.observer_bandwith=60.0"],
            "observer_bandwith",
        )
    )
    return cases


TUNED_CASES = _tuned_cases()


@pytest.mark.parametrize(
    ("label", "path", "bad", "named"), TUNED_CASES, ids=[c[0] for c in TUNED_CASES]
)
def test_a_bad_tuned_file_is_named_with_its_file_before_any_run(
    tmp_path, monkeypatch, label, path, bad, named
):
    built = []
    monkeypatch.setattr(compare_module, "build", lambda *a, **k: built.append(a))
    data = copy.deepcopy(TUNED)
    node = data
    for key in path[:-1]:
        node = node[key]
    if bad is None:
        del node[path[-1]]
    elif bad == "rename":
        node[path[-1] + "x"] = node.pop(path[-1])
    else:
        node[path[-1]] = bad
    tuned = tmp_path / "tuned.yaml"
    tuned.write_text(OmegaConf.to_yaml(OmegaConf.create(data)))
    grid = _grid()
    grid.tuned = str(tuned)
    out = tmp_path / "out"
    with pytest.raises(ValueError) as info:
        run_comparison(grid, compose=lambda o: compose_config(*o), out_dir=out, quiet=True)
    message = str(info.value)
    assert message.startswith("tuned: ") and str(tuned) in message and "\n" not in message
    assert named in message, message
    assert not out.exists() and not built


# --------------------------------------------------------------------------- fleet

FLEET_BASE = (
    "experiment=heli_course",
    "controller=heli_pid",
    "sim.duration=0.5",
    "metrics.t_start=0.2",
    "recording=off",
)
FLEET_BAD = {int: ["-1", "nan", "0"], float: ["-1", "nan", "inf", "0", "0.5"]}
FLEET_EXTRA = [
    ("vary", "[bogus]"),
    ("vary", "[yaw_inertia,yaw_inertia,bogus]"),
    ("shard", "4"),
    ("num_shards", "17"),
]


def _fleet_cases():
    cases = []
    defaults = FleetConfig()
    for f in dataclasses.fields(FleetConfig):
        value = getattr(defaults, f.name)
        kind = float if f.name in ("spread", "m_e") else type(value)
        for bad in FLEET_BAD.get(kind, []):
            cases.append((f.name, bad))
    cases += FLEET_EXTRA
    valid = {  # values that are no error: a fleet of another seed, all CPUs, ...
        ("seed", "0"),
        ("nthread", "0"),
        ("shard", "0"),
        ("m_e", "0.5"),  # M_e = 0.5 rad
    }
    return [c for c in cases if c not in valid]


FLEET_CASES = _fleet_cases()


@pytest.mark.parametrize(
    ("key", "bad"), FLEET_CASES, ids=[f"fleet.{k}={b}" for k, b in FLEET_CASES]
)
def test_a_bad_fleet_setting_is_named_before_any_plant(tmp_path, monkeypatch, key, bad):
    def no(*args, **kwargs):
        raise AssertionError("a plant was built or simulated")

    monkeypatch.setattr(fleet_module, "build_plants", no)
    monkeypatch.setattr(fleet_module, "simulate_fleet", no)
    try:
        cfg = compose_config(*FLEET_BASE, f"fleet.{key}={bad}")
    except (HydraException, OmegaConfBaseException) as exc:  # rejected when composed
        assert key in str(exc)
        return
    with pytest.raises(SettingError) as info:
        fleet_module.run_fleet(cfg, out_dir=tmp_path / "out", quiet=True)
    message = str(info.value)
    assert f"fleet.{key}" in message and "\n" not in message, message
    assert not (tmp_path / "out").exists()


# --------------------------------------------------------------------------- gather


@pytest.fixture(scope="module")
def shards(tmp_path_factory):
    base = tmp_path_factory.mktemp("shards")
    for i in range(2):
        cfg = compose_config(*FLEET_BASE, "fleet.nsim=2", f"fleet.shard={i}", "fleet.num_shards=2")
        fleet_module.run_fleet(cfg, out_dir=base / f"s{i}", quiet=True)
    return base


def _shard_entries():
    """Every entry of a shard's fleet.json (top level, shard, meta) the gathering reads."""
    top = ["runs", "shard", "meta"]
    shard = ["index", "num_shards"]
    meta = ["config_digest", "loop_wall_s", "sim_steps", "compiled"]
    cases = [("fleet.json", (k,)) for k in top]
    cases += [("fleet.json", ("shard", k)) for k in shard]
    cases += [("fleet.json", ("meta", k)) for k in meta]
    return cases


GATHER_CASES = [(f, p, "removed") for f, p in _shard_entries()]
GATHER_CASES += [(f, p, "null") for f, p in _shard_entries()]
GATHER_CASES += [
    ("fleet.json", (), "truncated"),
    ("fleet.json", (), "not json"),
    ("fleet.json", (), "missing"),
    ("fleet.npz", (), "truncated"),
    ("fleet.npz", (), "not npz"),
    ("fleet.npz", (), "missing"),
    ("fleet.npz", (), "an array missing"),
    ("dir", (), "missing"),
]


def _spoil(d, name, path, how):
    import numpy as np

    p = d / name
    if name == "dir":
        shutil.rmtree(d)
    elif how == "missing":
        p.unlink()
    elif how == "truncated":
        p.write_bytes(p.read_bytes()[: p.stat().st_size // 2])
    elif how in ("not json", "not npz"):
        p.write_text("<html>\n")
    elif how == "an array missing":
        with np.load(p) as data:
            arrays = {k: data[k] for k in data.files if k != "y"}
        np.savez(p, **arrays)
    else:
        doc = json.loads(p.read_text())
        node = doc
        for key in path[:-1]:
            node = node[key]
        if how == "removed":
            del node[path[-1]]
        else:
            node[path[-1]] = None
        p.write_text(json.dumps(doc))


@pytest.mark.parametrize(
    ("name", "path", "how"),
    GATHER_CASES,
    ids=[f"{n}:{'.'.join(p) or '-'}:{h}" for n, p, h in GATHER_CASES],
)
def test_gather_names_the_bad_shard_in_one_line_exit_2(tmp_path, shards, capsys, name, path, how):
    from rhonn_mj.cli.fleet import gather_main

    for i in range(2):
        shutil.copytree(shards / f"s{i}", tmp_path / f"s{i}")
    _spoil(tmp_path / "s1", name, path, how)
    code = gather_main([str(tmp_path / "s0"), str(tmp_path / "s1"), "--out", str(tmp_path / "all")])
    err = capsys.readouterr().err
    assert code == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: gather: "), err
    assert str(tmp_path / "s1") in lines[0] or "shards 0..1" in lines[0], lines[0]
    assert not (tmp_path / "all").exists()


# --------------------------------------------------------------------------- tune

TUNE_CASES = [
    ("plants", "[]"),
    ("plants", "[bogus]"),
    ("plants", "[heli_yaw,bogus]"),
    ("seeds", "[]"),
    ("seeds", "[-1]"),
    ("seeds", "[nan]"),
    ("objective", "bogus"),
    ("penalty", "nan"),
    ("penalty", "inf"),
    ("penalty", "-1"),
    ("penalty", "5"),
]


@pytest.mark.parametrize(("key", "bad"), TUNE_CASES, ids=[f"tune.{k}={b}" for k, b in TUNE_CASES])
def test_a_bad_tune_setting_is_named_before_any_trial(key, bad):
    from test_sweeps import _compose_tune, _composer

    from rhonn_mj.runners.tune import check_tune

    override = f"tune.{key}={bad}"
    try:
        cfg = _compose_tune("tune=heli_adrc", override)
    except (HydraException, OmegaConfBaseException) as exc:
        assert key in str(exc)
        return
    with pytest.raises(SettingError) as info:
        check_tune(cfg, _composer(), overrides=["tune=heli_adrc", override], space={})
    assert f"tune.{key}" in str(info.value), str(info.value)


# --------------------------------------------------------------------------- equal budget

BUDGET_CASES = [
    ("n_trials", 0),
    ("n_trials", -1),
    ("sensor", "bogus"),
    ("tune", {}),
    ("tune", {"boat": ["heli_adrc"]}),
    ("tune", {"rig": ["bogus"]}),
    ("tune", {"rig": ["heli_adrc", "bogus"]}),
]


@pytest.mark.parametrize(
    ("key", "bad"), BUDGET_CASES, ids=[f"budget.{k}={b}" for k, b in BUDGET_CASES]
)
def test_a_bad_budget_setting_is_named_before_any_tuning(tmp_path, monkeypatch, key, bad):
    def no(*args, **kwargs):
        raise AssertionError("a tuning ran")

    monkeypatch.setattr(budget_module.subprocess, "run", no)
    budget = CompareBudget(n_trials=2, sensor="encoder", tune={"rig": ["heli_adrc"]})
    setattr(budget, key, bad)
    with pytest.raises(ValueError) as info:
        budget_module.run_budget(
            budget, {"rig": CompareFamily()}, out_dir=tmp_path / "out", quiet=True
        )
    message = str(info.value)
    assert f"budget.{key}" in message and "\n" not in message, message
    assert not (tmp_path / "out").exists()


# --------------------------------------------------------------------------- the count

COUNT = (
    len(COMPARE)
    + 1
    + len(TUNED_CASES)
    + len(FLEET_CASES)
    + len(GATHER_CASES)
    + len(TUNE_CASES)
    + len(BUDGET_CASES)
)


def test_the_battery_is_counted():
    parts = dict(
        compare=len(COMPARE) + 1,
        tuned_yaml=len(TUNED_CASES),
        fleet=len(FLEET_CASES),
        gather=len(GATHER_CASES),
        tune=len(TUNE_CASES),
        equal_budget=len(BUDGET_CASES),
    )
    print(f"\nthe tools' bad-input battery: {COUNT} inputs ({parts})")
    assert sum(parts.values()) == COUNT > 100
