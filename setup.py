"""The build's one dynamic part (everything else is in pyproject.toml): the package list.

``conf/`` and ``models/`` stay at the top of the repository and ship inside the wheel as
``rhonn_mj/conf`` and ``rhonn_mj/models`` (``[tool.setuptools.package-dir]`` maps them,
``package-data`` takes every file under them). Setuptools' package discovery does not
find mapped packages, so they are added here to the ``rhonn_mj`` packages it finds; a
new subpackage needs no edit (tests/test_packaging.py checks the wheel).
"""

from setuptools import find_packages, setup

setup(
    packages=[
        *find_packages(include=["rhonn_mj", "rhonn_mj.*"]),
        "rhonn_mj.conf",
        "rhonn_mj.models",
    ]
)
