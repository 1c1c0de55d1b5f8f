"""Import the KCS hull from ``../shared/ships/kcs`` for the validation (not kept in the repository).

    python validation/ships/make_kcs.py      # writes validation/ships/kcs/ (git-ignored)

The KRISO Container Ship's public surface grid (the Tokyo 2005 CFD workshop's; Lpp 230 m, B
32.2 m, T 10.8 m) is read where the shared folder holds it and imported by the project's own
grid importer (:func:`polarguide.ship.gridimport.import_grid`), with the particulars of its
README: deck 19.0 m above the keel, service speed 24 kn, the loading "design" at T 10.8 m with
KG 14.35 m (GM about 0.60 m) and a roll radius of gyration of 13.36 m (0.41 B), as used in
roll studies of this hull. The grid's files are data of their owners and are not copied: the
imported ship files are written under ``validation/ships/kcs/``, which git ignores, and made
again by this script wherever ``../shared`` is present.
"""

from __future__ import annotations

import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
OUT = HERE / "kcs"
SHARED = HERE.parents[1].parent / "shared" / "ships" / "kcs"
FILES = ("kcs_bow2.dat", "kcs_stn2.dat")


def main() -> int:
    from polarguide.ship.gridimport import import_grid

    files = [SHARED / f for f in FILES]
    missing = [str(f) for f in files if not f.is_file()]
    if missing:
        print(f"make_kcs: the KCS grid is not here: {', '.join(missing)}", file=sys.stderr)
        return 2
    path = import_grid(files, 230.0, name="kcs", out_dir=OUT, x_aft=True, deck_z_m=19.0,
                       service_speed_kn=24.0, draft_m=10.8, kg_m=14.35, kxx_m=13.36)
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
