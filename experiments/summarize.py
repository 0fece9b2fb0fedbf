"""A markdown table of the runs of a sweep (or of any run dirs).

The same as the console script ``rhonn-summarize``: the entry point lives in
:mod:`rhonn_mj.cli.summarize`; this file keeps ``python experiments/summarize.py ...``
working in a clone.
"""

from rhonn_mj.cli.summarize import main, rows  # noqa: F401 (the module's names, as before)

if __name__ == "__main__":
    main()
