"""Many plants, one controller setting: a robustness sweep, and the gathering of its shards.

The same as the console script ``rhonn-fleet``: the entry point lives in
:mod:`rhonn_mj.cli.fleet`; this file keeps ``python experiments/fleet.py ...`` working in
a clone.
"""

from rhonn_mj.cli.fleet import main

if __name__ == "__main__":
    main()
