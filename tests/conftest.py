"""Shared test helpers: compose the suite's Hydra config; run experiments/run.py."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir

from rhonn_mj.config import register_configs

ROOT = Path(__file__).resolve().parents[1]


def compose_config(*overrides: str, config_name: str = "config"):
    """The composed config of ``conf/<config_name>.yaml`` with ``overrides``."""
    register_configs()
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base=None):
        return compose(config_name, overrides=list(overrides))


def run_script(script: str, *args: str, cwd: Path, timeout: float = 300):
    """``python experiments/<script> ARGS`` as a user runs it."""
    return subprocess.run(
        [sys.executable, str(ROOT / "experiments" / script), *args],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=timeout,
    )


@pytest.fixture
def compose_cfg():
    return compose_config
