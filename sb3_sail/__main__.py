"""``python -m sb3_sail``: the ``sb3-sail`` command."""

import sys

from sb3_sail.experiments.cli import main

if __name__ == "__main__":
    sys.exit(main())
