# SPDX-License-Identifier: MIT
"""``python -m terrawheel``: the command line."""

import sys

from .cli import main

sys.exit(main())
