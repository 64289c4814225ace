"""``python -m agent.cli``: the ``nao3d`` command line."""

import sys

from agent.cli import main

sys.exit(main())
