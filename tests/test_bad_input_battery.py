"""A battery of bad inputs generated from the schema: every number set to NaN and to inf,
every ``kind`` to an unknown name, on the arm and on the helicopter rig.

Each must fail before the first step, with nothing written, and with a message that
names the setting (its last key at least). ``python -m pytest
tests/test_bad_input_battery.py -q`` prints how many inputs were tried (README,
"Reliability").
"""

from __future__ import annotations

import pytest
from conftest import compose_config
from hydra.errors import HydraException
from omegaconf import OmegaConf
from omegaconf.errors import OmegaConfBaseException

from rhonn_mj.runners.exit_status import SettingError
from rhonn_mj.runners.experiment import run

BASES = {"arm": ("experiment=paper_sim2",), "rig": ("experiment=heli_course",)}
SKIP = ("hydra", "fleet")  # fleet.* on a single run is refused as unused (test_reliability)


def _leaves(node, prefix=""):
    if isinstance(node, dict):
        for key, value in node.items():
            yield from _leaves(value, f"{prefix}.{key}" if prefix else key)
    else:
        yield prefix, node


def _cases():
    cases = []
    for base, overrides in BASES.items():
        cfg = OmegaConf.to_container(compose_config(*overrides), resolve=False)
        for key, value in _leaves(cfg):
            if key.startswith(SKIP):
                continue
            if isinstance(value, bool) or value is None:
                continue
            if isinstance(value, int | float):
                cases += [(base, f"{key}={bad}", key) for bad in ("nan", "inf")]
            elif (
                isinstance(value, list) and value and all(isinstance(v, int | float) for v in value)
            ):
                cases.append((base, f"{key}=[{','.join(['nan'] * len(value))}]", key))
            elif key.endswith(".kind") or key == "controller.kind":
                cases.append((base, f"{key}=bogus", key))
    return cases


CASES = _cases()


def test_the_battery_is_large():
    assert len(CASES) > 100


@pytest.mark.parametrize(("base", "override", "key"), CASES, ids=[c[1] for c in CASES])
def test_bad_input_is_named_before_any_step(tmp_path, base, override, key):
    try:
        cfg = compose_config(*BASES[base], override, "recording=off")
    except (HydraException, OmegaConfBaseException) as exc:  # rejected when composed
        assert key.rsplit(".", 1)[-1] in str(exc)
        return
    with pytest.raises(SettingError) as info:
        run(cfg, out_dir=tmp_path, quiet=True)
    assert key.rsplit(".", 1)[-1] in str(info.value), str(info.value)
    assert not any(tmp_path.iterdir())
