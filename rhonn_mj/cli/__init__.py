"""The entry points, one module each; installed as console scripts (``pyproject.toml``).

=====================  ============================  =====================================
console script         module                        in a clone, also
=====================  ============================  =====================================
``rhonn-run``          :mod:`rhonn_mj.cli.run`       ``python experiments/run.py``
``rhonn-compare``      :mod:`rhonn_mj.cli.compare`   ``python experiments/compare.py``
``rhonn-fleet``        :mod:`rhonn_mj.cli.fleet`     ``python experiments/fleet.py``
``rhonn-tune``         :mod:`rhonn_mj.cli.tune`      ``python experiments/tune.py``
``rhonn-equal-budget`` :mod:`rhonn_mj.cli.equal_budget` ``python experiments/equal_budget.py``
``rhonn-bench``        :mod:`rhonn_mj.cli.bench`     ``python experiments/bench.py``
``rhonn-summarize``    :mod:`rhonn_mj.cli.summarize` ``python experiments/summarize.py``
``rhonn-figures``      :mod:`rhonn_mj.cli.figures`   ``python experiments/figures.py``
=====================  ============================  =====================================

Each module's ``main()`` reads ``sys.argv``; ``python -m rhonn_mj.cli.<name>`` works too.
The Hydra ones read the shipped configs (:func:`rhonn_mj.resources.conf_dir`) and take a
user's config directory the same way (:mod:`rhonn_mj.cli.common`). Nothing else in the
package imports this one.

Importing it sets ``MUJOCO_GL=disable`` where it is not set and mujoco is not imported
yet (:data:`MUJOCO_GL_SET`): the suite draws nothing with MuJoCo's OpenGL (the 3D scene
is Rerun's), and without it ``import mujoco`` skips looking for an OpenGL library
(glfw), a tenth of a second of every start. A plug-in that renders with MuJoCo sets
``MUJOCO_GL`` itself (``egl``, ``osmesa``, ``glfw``).
"""

import os as _os
import sys as _sys

#: True if importing this package set ``MUJOCO_GL`` (the bench's yardstick runs without).
MUJOCO_GL_SET = "mujoco" not in _sys.modules and "MUJOCO_GL" not in _os.environ
if MUJOCO_GL_SET:
    _os.environ["MUJOCO_GL"] = "disable"
