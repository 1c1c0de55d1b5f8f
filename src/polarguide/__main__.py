"""``python -m polarguide``."""

import sys

from polarguide.cli import main

sys.exit(main())
