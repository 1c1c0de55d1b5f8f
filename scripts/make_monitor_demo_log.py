"""Write data/monitor/demo_parametric_roll.csv: a simulated motion log for trying the monitor.

The demo ship at full load with GM 1.0 m in head seas (Hs 12 m, Tp 12 s, 0 kn, sea seed 4),
1.5-DOF roll with quasi-static pitch and heave of the same sea (support.monitor_synthetic),
sensor noise added: quiet rolling first, then a parametric-roll episode. SIMULATED, not a
recording of any ship.

    python scripts/make_monitor_demo_log.py
    polarguide monitor data/monitor/demo_parametric_roll.csv --ship demo --loading "full load" --gm 1.0
    polarguide serve --monitor data/monitor/demo_parametric_roll.csv
"""

from pathlib import Path

import numpy as np

import sys as _sys
from pathlib import Path as _Path

# test-only references (scipy kernels, synthetic monitor records) live in tests/support
_sys.path.insert(0, str(_Path(__file__).resolve().parents[1] / "tests"))
from support import monitor_synthetic as Y
from polarguide.ship.model import load_ship

OUT = Path(__file__).resolve().parents[1] / "data" / "monitor" / "demo_parametric_roll.csv"


def main():
    ship = load_ship("demo")
    r = Y.irregular_records(ship, "full load", 1.0, 12.0, 12.0, 0.0, 180.0, [4], 1800.0)[0]
    r = r.with_noise(np.random.default_rng(4), roll_offset_deg=0.2)
    OUT.parent.mkdir(parents=True, exist_ok=True)
    with open(OUT, "w") as f:
        f.write("# SIMULATED motion log (scripts/make_monitor_demo_log.py): demo ship, full load, "
                "GM 1.0 m, head seas Hs 12 m Tp 12 s, 0 kn, 1.5-DOF roll, quasi-static pitch "
                "and heave, sensor noise\n")
        f.write("t_s,roll_deg,pitch_deg,heave_m\n")
        np.savetxt(f, np.column_stack([r.t_s, np.degrees(r.roll_rad), np.degrees(r.pitch_rad),
                                       r.heave_m]), delimiter=",", fmt="%.3f")
    print(f"wrote {OUT}: max roll {np.degrees(np.abs(r.roll_rad)).max():.1f} deg")


if __name__ == "__main__":
    main()
