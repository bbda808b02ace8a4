"""``python -m jawopt``: the command line."""

import sys

from jawopt.cli import main

sys.exit(main())
