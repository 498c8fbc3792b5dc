"""Alpha-cut sweep of an example (a thin wrapper of ``fuzzywing sweep`` for scripted runs).

    python scripts/alpha_sweep.py example1 --out results/sweep1 [--resume] [--scheduler ADDR]
"""

import sys

from fuzzywing.cli import main

if __name__ == "__main__":
    sys.exit(main(["sweep", *sys.argv[1:]]))
