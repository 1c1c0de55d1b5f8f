"""On board: the ship's own motion sensors.

* :mod:`.sources`: CSV logs and live NMEA 0183 (UDP, serial) with data-quality counts;
* :mod:`.spectral`: the roll period (Welch) with its uncertainty and the GM it implies;
* :mod:`.detector`: the parametric-roll onset detector and its alarm logic;
* :mod:`.engine`: :class:`MotionMonitor`, which joins them on a stream of samples;
* :mod:`.synthetic` and :mod:`.evaluate`: simulated records and the detector's measurement.

The monitor knows no cube; the dashboard draws only what :class:`MotionMonitor` returns.
"""

from polarguide.monitor.engine import MotionMonitor, run_monitor  # noqa: F401

__all__ = ["MotionMonitor", "run_monitor"]
