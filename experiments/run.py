"""Run one experiment (or a sweep with -m): ``python experiments/run.py experiment=NAME``.

The same as the console script ``rhonn-run``: the entry point lives in
:mod:`rhonn_mj.cli.run`; this file keeps ``python experiments/run.py ...`` working in
a clone.
"""

from rhonn_mj.cli.run import main

if __name__ == "__main__":
    main()
