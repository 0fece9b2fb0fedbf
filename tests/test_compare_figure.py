"""The comparison figure draws from the CSV's rows alone; one colour per controller kind."""

from __future__ import annotations

import csv

import pytest

from rhonn_mj import palette
from rhonn_mj.runners import compare_figure
from rhonn_mj.runners.compare import COLUMNS

ROWS = [
    # family, sensor, case, plant, controller, preset, oracle, status, rms [rad], tracking
    ("arm", "ideal", "sim1", "arm", "rhonn", "rhonn", False, "ok", 0.002, ""),
    ("arm", "ideal", "sim1", "arm", "pid", "pid", False, "ok", 0.001, ""),
    ("arm", "ideal", "sim1", "arm", "computed_torque", "computed_torque", True, "ok", 1e-5, ""),
    ("arm", "cheap", "sim1", "arm", "rhonn", "rhonn", False, "diverged", None, ""),
    ("arm", "cheap", "sim1", "arm", "pid", "pid", False, "ok", 0.5, "poor"),
    ("arm", "cheap", "sim1", "arm", "computed_torque", "computed_torque", True, "ok", 1e-5, ""),
]


@pytest.fixture
def tiny_csv(tmp_path):
    path = tmp_path / "comparison.csv"
    with path.open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=COLUMNS)
        writer.writeheader()
        for fam, sensor, case, plant, kind, preset, oracle, status, rms, tracking in ROWS:
            writer.writerow(
                {k: "" for k in COLUMNS}
                | dict(family=fam, sensor=sensor, case=case, plant=plant, controller=kind)
                | dict(preset=preset, oracle=oracle, status=status, tracking=tracking)
                | dict(rms_tracking_error="" if rms is None else rms, unit="rad")
            )
    return path


def test_the_figure_is_drawn_from_a_csv(tiny_csv, tmp_path):
    out = tmp_path / "figure.png"
    assert compare_figure.main([str(tiny_csv), "--out", str(out)]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and out.stat().st_size > 10_000
    assert sorted(p.name for p in tmp_path.iterdir()) == ["comparison.csv", "figure.png"]


def test_the_winner_is_the_best_non_oracle_cell_and_units_are_named(tiny_csv, tmp_path):
    import matplotlib.pyplot as plt

    rows = compare_figure.load_rows(tiny_csv)
    seen = {}
    real_close = plt.close
    plt.close = lambda fig: seen.setdefault("fig", fig)  # keep the figure to read it
    try:
        compare_figure.draw(rows, tmp_path / "f.png", {"arm": "mrad"})
    finally:
        plt.close = real_close
    fig = seen["fig"]
    texts = [t for ax in fig.axes for t in ax.texts]
    bold = [t.get_text() for t in texts if t.get_fontweight() == "bold"]
    assert "1" in bold and "2" not in bold  # pid's 1 mrad wins over rhonn's 2 mrad
    assert "0.01" not in bold  # the oracle (0.01 mrad) is never the winner
    assert "arm: RMS tracking error [mrad]" in [t.get_text() for t in texts]
    assert "diverged" in [t.get_text() for t in texts]
    labels = {t.get_text(): t.get_color() for t in fig.axes[0].get_yticklabels()}
    assert labels["rhonn"] == palette.color("rhonn") and labels["pid"] == palette.color("pid")
    real_close(fig)


def test_one_colour_per_kind_and_a_stable_one_for_a_user_s_kind():
    shipped = list(palette.CONTROLLER_COLORS.values())
    assert len(set(shipped)) == len(shipped)
    assert palette.color("my_lqr") == palette.color("my_lqr")
    assert palette.color("my_lqr") not in shipped
    assert palette.rgb("rhonn") == (0x00, 0x72, 0xB2)


def test_a_missing_or_foreign_csv_is_named(tmp_path, capsys):
    assert compare_figure.main([str(tmp_path / "none.csv")]) == 2
    assert "no such comparison CSV" in capsys.readouterr().err
    other = tmp_path / "other.csv"
    other.write_text("a,b\n1,2\n")
    assert compare_figure.main([str(other)]) == 2
    assert "not a comparison CSV" in capsys.readouterr().err
    assert not (tmp_path / "comparison.png").exists()


def test_the_tracking_figures_take_the_run_s_kind_for_its_colour(tmp_path):
    from rhonn_mj.cli.figures import run_kind

    (tmp_path / "a").mkdir()
    (tmp_path / "a" / "metrics.json").write_text('{"controller": "pid"}')
    (tmp_path / "b" / ".hydra").mkdir(parents=True)
    (tmp_path / "b" / ".hydra" / "config.yaml").write_text("controller:\n  kind: adrc\n")
    (tmp_path / "c").mkdir()
    assert [run_kind(tmp_path / d) for d in "abc"] == ["pid", "adrc", None]
