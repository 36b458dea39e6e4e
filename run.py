"""Hydra entry point of a checkout: ``python run.py descriptor=lesi dataset=tosca task=retrieval``.

Thin on purpose: :mod:`experiments.app` is the application (installed, the same is ``specdesc run``);
the library (``specdesc``) knows nothing of Hydra.
"""

import sys

if __name__ == "__main__":
    try:  # Ctrl-C while the application is still being imported ends in one line too
        from experiments.app import main

        code = main(sys.argv[1:], prog="run.py")
    except KeyboardInterrupt:
        print("specdesc: interrupted", file=sys.stderr)
        code = 130
    sys.exit(code)
