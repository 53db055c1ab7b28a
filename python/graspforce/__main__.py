"""`python -m graspforce`: the command line of graspforce.cli."""

import sys

from .cli import main

sys.exit(main())
