"""Every controller tuned with the same budget, for the comparison.

The same as the console script ``rhonn-equal-budget``: the entry point lives in
:mod:`rhonn_mj.cli.equal_budget`; this file keeps ``python experiments/equal_budget.py``
working in a clone.
"""

from rhonn_mj.cli.equal_budget import main

if __name__ == "__main__":
    main()
