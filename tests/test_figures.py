"""experiments/figures.py draws the paper's figures from run directories."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import matplotlib.image as mpimg
import numpy as np
import pytest
from test_experiment import _compose

from rhonn_mj.runners.experiment import run

ROOT = Path(__file__).resolve().parents[1]
_spec = importlib.util.spec_from_file_location("figures", ROOT / "experiments/figures.py")
figures = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(figures)


@pytest.fixture(scope="module")
def two_runs(tmp_path_factory):
    dirs = []
    for preset in ("paper_sim1", "paper_sim2"):
        out = tmp_path_factory.mktemp(preset)
        run(
            _compose(
                f"experiment={preset}", "sim.duration=1.0", "metrics.t_start=0.5", "recording=off"
            ),
            out_dir=out,
            quiet=True,
        )
        dirs.append(out)
    return dirs


def test_figures_of_two_runs_are_nontrivial_pngs(two_runs, tmp_path):
    paths = figures.main(
        [*map(str, two_runs), "--out", str(tmp_path / "figs"), "--labels", "nominal", "supervised"]
    )
    names = sorted(p.name for p in paths)
    assert names == ["observer_error_x1.png", "observer_error_x2.png", "tracking.png"]
    for p in paths:
        assert p.stat().st_size > 20_000, p
        image = mpimg.imread(p)
        assert image.shape[0] > 400 and image.shape[1] > 1000
        assert np.std(image[..., :3]) > 0.05  # not a blank canvas


def test_labels_default_to_the_run_directory_and_must_match(two_runs, tmp_path):
    assert figures.run_label(two_runs[0]) == two_runs[0].name
    with pytest.raises(ValueError, match="labels"):
        figures.make_figures(two_runs, tmp_path, labels=["only one"])
