"""``python -m itsph``: the ``itsph`` command (itsph.cli)."""
import sys

from .cli import main

sys.exit(main())
