"""The paper's figures from finished runs, as PNG.

The same as the console script ``rhonn-figures``: the entry point lives in
:mod:`rhonn_mj.cli.figures`; this file keeps ``python experiments/figures.py ...``
working in a clone.
"""

from rhonn_mj.cli.figures import cli, main, make_figures, run_label

__all__ = ["main", "make_figures", "run_label"]

if __name__ == "__main__":
    cli()
