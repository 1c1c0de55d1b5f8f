"""Write the demo voyage's synthetic wave forecast (data/voyage/demo_forecast.nc).

The forecast is synthetic: smooth analytic fields (polarguide.voyage.synthetic.storm_fields) of
a wind sea and a westerly swell over the North Atlantic, not the output of any wave model. Run
from the repository root:

    python scripts/make_demo_voyage.py [--grib]

``--grib`` also writes the same fields as GRIB2 (ECMWF parameter set) with ecCodes.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from polarguide.voyage import synthetic
from polarguide.voyage.route import parse_time

OUT = Path(__file__).resolve().parents[1] / "data" / "voyage"
RUN = "2027-01-10T00:00:00Z"
HOURS = np.arange(0, 217, 6)            # 9 days: the demo voyage outlasts it by about 16 h
LAT = (36.0, 56.0)
LON = (-76.0, -2.0)
STEP_DEG = 1.0


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--grib", action="store_true", help="also write demo_forecast.grib2")
    args = ap.parse_args(argv)
    lat, lon = synthetic.grid_axes(LAT, LON, STEP_DEG)
    sea = synthetic.storm_fields(parse_time(RUN), HOURS, lat, lon)
    p = synthetic.write_netcdf(sea, OUT / "demo_forecast.nc",
                               institution="polarguide synthetic demo forecast",
                               title="SYNTHETIC wave forecast for the polarguide demo voyage "
                                     "(analytic fields, not a real forecast)")
    print(f"wrote {p} ({p.stat().st_size / 1024:.0f} KiB)")
    if args.grib:
        g = synthetic.write_grib(sea, OUT / "demo_forecast.grib2", "ecmwf", 2)
        print(f"wrote {g} ({g.stat().st_size / 1024:.0f} KiB)")


if __name__ == "__main__":
    main()
