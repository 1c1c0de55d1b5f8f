"""polarguide: onboard operator guidance against parametric roll.

The stable API of interfaces section 6 is re-exported here.
"""

__version__ = "0.1.0"

from polarguide.errors import InputError  # noqa: E402
from polarguide.roll.mathieu import mathieu_unstable  # noqa: E402
from polarguide.ship.model import load_ship  # noqa: E402
from polarguide.sea.waves import encounter_frequency  # noqa: E402

__all__ = ["InputError", "encounter_frequency", "load_ship", "mathieu_unstable", "__version__"]
