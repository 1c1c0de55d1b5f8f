"""Count the cells of two cubes whose zone differs (node zones at the grid points).

A first-round cube (no ``p_exceed_upper``) is classified by its own rule: the mean over
realisations of the maximum roll against 15 / 25 deg and any capsize. A cube with exposure
probabilities is classified by :func:`polarguide.risk.zones.classify_probability` at its caution and
danger angles (a loading's ``max_roll_deg`` where the cube records one).

Run:  python scripts/compare_cube_zones.py OLD.nc NEW.nc [--by heading_deg]
(``--by DIM``: the changed cells per value of one of the cube's dimensions as well)
"""

from __future__ import annotations

import argparse
import json

import numpy as np

from polarguide.risk import zones
from polarguide.cube.io import DIMS, open_cube


def node_zones(ds):
    """Zone of every node, shape of the cube's DIMS."""
    ds = ds.transpose(*DIMS, ...)
    if "p_exceed_upper" not in ds:
        return zones.classify(ds["max_roll_deg"].values, ds["p_capsize"].values,
                              zones.Thresholds())
    thr = ds["threshold_deg"].values
    by_loading = json.loads(ds.attrs.get("max_roll_deg_by_loading", "{}"))
    caution = float(ds.attrs.get("caution_deg", zones.DEFAULT_CAUTION_DEG))
    out = np.empty(ds["max_roll_deg"].shape, np.int8)
    pu = ds["p_exceed_upper"].values
    for il, name in enumerate(ds["loading"].values):
        danger = float(by_loading.get(str(name), ds.attrs.get("danger_deg", 25.0)))
        rule = zones.Thresholds(caution_deg=min(caution, danger - 1e-6), danger_deg=danger,
                                p_limit=float(ds.attrs.get("p_limit", zones.DEFAULT_P_LIMIT)))
        ic = zones.threshold_index(thr, rule.caution_deg)
        idg = zones.threshold_index(thr, rule.danger_deg)
        out[il] = zones.classify_probability(pu[il, ..., ic], pu[il, ..., idg],
                                             ds["p_capsize"].values[il], rule)
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--by", choices=DIMS, help="also count the changes per value of DIM")
    a = ap.parse_args(argv)
    old, new = open_cube(a.old), open_cube(a.new)
    common = {d: np.intersect1d(old[d].values, new[d].values) for d in DIMS}
    zo = node_zones(old.sel(common))
    zn = node_zones(new.sel(common))
    changed = zo != zn
    print(f"cells compared: {zo.size}; zone changed: {int(changed.sum())} "
          f"({changed.mean():.1%})")
    names = zones.ZONE_NAMES
    for a_ in sorted(names):
        for b_ in sorted(names):
            n = int(((zo == a_) & (zn == b_)).sum())
            if n and a_ != b_:
                print(f"  {names[a_]:>12s} -> {names[b_]:<12s} {n}")
    for z in sorted(names):
        print(f"  {names[z]:>12s}: old {int((zo == z).sum())}  new {int((zn == z).sum())}")
    if a.by:
        axis = DIMS.index(a.by)
        other = tuple(i for i in range(changed.ndim) if i != axis)
        counts = changed.sum(axis=other)
        print(f"changed by {a.by}:")
        for value, n in zip(common[a.by], counts):
            print(f"  {value}: {int(n)} of {changed.size // changed.shape[axis]}")


if __name__ == "__main__":
    main()
