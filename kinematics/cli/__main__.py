"""``python -m kinematics.cli``: the same as the ``kinematics`` command."""

import sys

from . import main

sys.exit(main())
