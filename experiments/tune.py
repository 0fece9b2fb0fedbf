"""Tune a controller with a fixed budget: ``python experiments/tune.py -m tune=heli_adrc``.

The same as the console script ``rhonn-tune``: the entry point lives in
:mod:`rhonn_mj.cli.tune`; this file keeps ``python experiments/tune.py ...`` working in
a clone.
"""

from rhonn_mj.cli.tune import main

if __name__ == "__main__":
    main()
