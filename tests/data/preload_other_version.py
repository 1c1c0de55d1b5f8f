"""Dask worker preload for the cluster tests: the worker reports another polarguide version.

``dask worker --preload tests/data/preload_other_version.py ...`` imports this before the worker
starts, so that ``polarguide.__version__`` in that worker process reads :data:`OTHER_VERSION`.
"""

import polarguide

OTHER_VERSION = "0.0.0+other"

polarguide.__version__ = OTHER_VERSION
