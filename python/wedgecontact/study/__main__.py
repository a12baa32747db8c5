"""``python -m wedgecontact.study``."""

import sys

from . import main

sys.exit(main())
