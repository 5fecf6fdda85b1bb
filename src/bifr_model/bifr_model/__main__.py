"""``python -m bifr_model …`` runs the command line (:mod:`bifr_model.cli`)."""

import sys

from .cli import main

if __name__ == '__main__':
    sys.exit(main())
