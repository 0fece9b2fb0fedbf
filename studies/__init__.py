"""Studies: one script per claim of the documentation, each writing ``results/<name>.json``.

A study runs experiments through the public API (:mod:`rhonn_mj`), keeps the numbers the
docs show, and writes them with their provenance (:func:`studies._results.write`). The
renderer (``python studies/render.py``) turns results files into the generated blocks
of README.md and docs/. ``python -m studies`` runs every study and says how long each took.
"""

#: study name -> module (``studies.<module>``), in the order ``python -m studies`` runs them
STUDIES = {
    "arm_presets": "studies.arm_presets",
    "supervisor_cases": "studies.supervisor_cases",
    "rig_presets": "studies.rig_presets",
    "rig_failures": "studies.rig_failures",
    "sensors": "studies.sensors",
}
