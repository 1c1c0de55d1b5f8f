"""Voyage screening: the wave forecast along a planned route, step by step, against the cube.

* :mod:`.route`: RTZ 1.0-1.2 and CSV routes, great-circle and rhumb-line legs, schedules, the
  ship's position, course and speed in time;
* :mod:`.forecast`: GRIB 1/2 (cfgrib, ecCodes) and CF netCDF wave forecasts per wave system,
  period kinds, interpolation to the ship ("no forecast" outside, never safe);
* :mod:`.assess`: the zone of every step from the cube, the bridge page's rule, and the changes
  that clear each step in caution or danger (speed on the leg, course offset, later departure);
* :mod:`.report`: table, JSON, CSV, netCDF and the printed voyage page;
* :mod:`.cli`: ``polarguide voyage``;
* :mod:`.synthetic`: synthetic forecasts and their GRIB/netCDF writers (demo, tests).

The dashboard's Voyage tab is :mod:`polarguide.dashboard.voyage_tab`.
"""
