"""Hydra entry point of a checkout: ``python run.py descriptor=lesi dataset=tosca task=retrieval``.

Thin on purpose: :mod:`experiments.app` is the application (installed, the same is ``specdesc run``);
the library (``specdesc``) knows nothing of Hydra.
"""

import sys

if __name__ == "__main__":
    from experiments.app import main

    sys.exit(main(sys.argv[1:], prog="run.py"))
