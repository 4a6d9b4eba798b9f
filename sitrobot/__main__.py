"""`python -m sitrobot` is the `sitrobot` command."""

import sys

from sitrobot.cli import main

sys.exit(main())
