"""The packages of the wheel (everything else is in pyproject.toml): specdesc, experiments, and the config
tree, which the repository keeps at the top level (conf/) and the wheel carries as the package
experiments.conf, so that the installed ``specdesc run`` finds every group and preset wherever it runs."""

from setuptools import find_packages, setup

setup(
    packages=find_packages(include=["specdesc*", "experiments*"]) + ["experiments.conf"],
    package_dir={"experiments.conf": "conf"},
    package_data={"experiments.conf": ["*.yaml", "**/*.yaml"]},
)
