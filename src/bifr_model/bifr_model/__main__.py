"""``python -m bifr_model …`` runs the command line (:mod:`bifr_model.cli`)."""

import sys

from .cli import main

sys.exit(main())
