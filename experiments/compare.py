"""Every controller on the same plants and sensors.

The same as the console script ``rhonn-compare``: the entry point lives in
:mod:`rhonn_mj.cli.compare`; this file keeps ``python experiments/compare.py ...`` working in
a clone.
"""

from rhonn_mj.cli.compare import main

if __name__ == "__main__":
    main()
