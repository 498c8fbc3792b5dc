"""``python -m fuzzywing`` runs the command line."""

import sys

from fuzzywing.cli import main

sys.exit(main())
