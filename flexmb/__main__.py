"""``python -m flexmb``: the command line (see ``flexmb.cli``)."""
import sys

from .cli import main

sys.exit(main())
