"""``python -m litterlab``: the ``litterlab`` command (:func:`litterlab.cli.main`)."""

import sys

from .cli import main

sys.exit(main())
