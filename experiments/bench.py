"""Speed of the closed loop against bare MuJoCo stepping, and the start-up, as one JSON line.

The same as the console script ``rhonn-bench``: the entry point lives in
:mod:`rhonn_mj.cli.bench` (its docstring says what is measured); this file keeps
``python experiments/bench.py ...`` working in a clone.
"""

from rhonn_mj.cli.bench import cli

if __name__ == "__main__":
    cli()
