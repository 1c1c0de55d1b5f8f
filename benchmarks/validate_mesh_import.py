"""Validation of ``polarguide ship import-mesh`` (figures quoted in the README).

1. A Wigley hull ``y = (B/2) (1 - (2 xi/L)^2) (1 - (zeta/T)^2)`` (xi from midship, zeta the
   depth below the waterline; vertical topsides above it) meshed from its formula, written as a
   binary STL, imported, and its hydrostatics at the draft T compared with the closed forms
   (independent): V = 4/9 L B T, KB = 5/8 T, BM = 3 B^2 / (35 T).
2. The demo ship (data/ships/demo) written to STL from its offsets (stations resampled along
   their contour, both sides, with a transom and deck), imported, and its hydrostatics compared
   with the demo's own at both loadings' drafts.

    python benchmarks/validate_mesh_import.py
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import numpy as np


def wigley_mesh(lpp=100.0, breadth=10.0, draft=6.25, depth=10.0, nx=121, nz=61):
    """Vertices and triangles of both sides of a Wigley hull with vertical topsides (open)."""
    xi = 0.5 * lpp * (1 - np.cos(np.linspace(0, np.pi, nx)))      # 0..L, dense at the ends
    zs = np.concatenate([draft * (1 - np.cos(np.linspace(0, 0.5 * np.pi, nz))),
                         np.linspace(draft, depth, 9)[1:]])
    X, Z = np.meshgrid(xi, zs, indexing="ij")
    u = (2 * X / lpp - 1)
    depthf = np.clip((draft - Z) / draft, 0, None)
    Y = 0.5 * breadth * (1 - u ** 2) * (1 - depthf ** 2)
    return _sides(X, Y, Z)


def _sides(X, Y, Z):
    """Both sides of a structured (station, point) surface as vertices and triangles."""
    ni, nj = X.shape
    verts = []
    faces = []
    for sgn in (1.0, -1.0):
        base = len(verts) and sum(len(v) for v in verts)
        v = np.column_stack([X.ravel(), sgn * Y.ravel(), Z.ravel()])
        verts.append(v)
        idx = np.arange(ni * nj).reshape(ni, nj) + base
        a, b, c, d = idx[:-1, :-1], idx[1:, :-1], idx[1:, 1:], idx[:-1, 1:]
        f = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3),
                            np.stack([a, c, d], -1).reshape(-1, 3)])
        faces.append(f if sgn > 0 else f[:, ::-1])
    return np.concatenate(verts), np.concatenate(faces)


def offsets_mesh(csv_path, n_points=120):
    """Mesh of a ship's offsets: every station resampled to ``n_points`` along its contour."""
    data = np.loadtxt(csv_path, delimiter=",", skiprows=1)
    xs = np.unique(data[:, 0])
    X, Y, Z = [], [], []
    for x in xs:
        st = data[data[:, 0] == x]
        y, z = st[:, 1], st[:, 2]
        s = np.concatenate([[0], np.cumsum(np.hypot(np.diff(y), np.diff(z)))])
        # keep every original point (corners) and fill in evenly along the arc
        t = np.union1d(s, np.linspace(0, s[-1], n_points))
        t = t[:n_points] if t.size >= n_points else np.interp(
            np.linspace(0, t.size - 1, n_points), np.arange(t.size), t)
        X.append(np.full(n_points, x))
        Y.append(np.interp(t, s, y))
        Z.append(np.interp(t, s, z))
    return _sides(np.array(X), np.array(Y), np.array(Z))


def write_stl(path, verts, faces):
    import trimesh

    trimesh.Trimesh(verts, faces, process=False).export(str(path))


def wigley_check(tmp, lpp=100.0, breadth=10.0, draft=6.25, depth=10.0):
    from polarguide.ship import hydrostatics as H
    from polarguide.ship.meshimport import import_mesh
    from polarguide.ship.model import read_offsets

    v, f = wigley_mesh(lpp, breadth, draft, depth)
    p = Path(tmp) / "wigley.stl"
    write_stl(p, v, f)
    toml = import_mesh(p, name="wigley", out_dir=tmp, lpp_m=lpp, x_ap_m=0.0, overwrite=True)
    hull = read_offsets(toml.parent / "wigley_offsets.csv", lpp, depth, breadth)
    up = H.upright_particulars(hull, draft)
    exact = {"volume_m3": 4 / 9 * lpp * breadth * draft, "kb_m": 5 / 8 * draft,
             "bm_m": 3 * breadth ** 2 / (35 * draft)}
    got = {"volume_m3": up.volume_m3, "kb_m": up.kb_m, "bm_m": up.bm_m}
    return exact, got


def demo_check(tmp, n_points=120):
    from polarguide.ship import hydrostatics as H
    from polarguide.ship.meshimport import import_mesh
    from polarguide.ship.model import load_ship, read_offsets

    demo = load_ship("demo")
    csv = Path(demo.path).parent / "demo_offsets.csv"
    v, f = offsets_mesh(csv, n_points)
    p = Path(tmp) / "demo.stl"
    write_stl(p, v, f)
    toml = import_mesh(p, name="demo_mesh", out_dir=tmp, lpp_m=demo.lpp_m, x_ap_m=0.0,
                       deck_z_m=demo.depth_m, overwrite=True)
    hull = read_offsets(toml.parent / "demo_mesh_offsets.csv", demo.lpp_m, demo.depth_m,
                        demo.breadth_m + 1.0)
    rows = []
    for ld in demo.loadings:
        a = H.upright_particulars(demo.hull, ld.draft_m)
        b = H.upright_particulars(hull, ld.draft_m)
        rows.append((ld.name, ld.draft_m, a, b))
    return rows


def main() -> int:
    worst = 0.0
    with tempfile.TemporaryDirectory() as tmp:
        exact, got = wigley_check(tmp)
        print("Wigley hull L 100 m, B 10 m, T 6.25 m (closed forms, independent):")
        for k in exact:
            e = 100 * (got[k] - exact[k]) / exact[k]
            worst = max(worst, abs(e))
            print(f"  {k:10s} closed form {exact[k]:10.4f}  imported {got[k]:10.4f}  {e:+.3f} %"
                  f"  (goal 0.5 %)")
        print("Demo ship, offsets -> STL -> import-mesh, against the demo's own hydrostatics:")
        for name, d, a, b in demo_check(tmp):
            for k in ("volume_m3", "lcb_m", "kb_m", "bm_m", "waterplane_area_m2"):
                va, vb = getattr(a, k), getattr(b, k)
                e = 100 * (vb - va) / va
                worst = max(worst, abs(e))
                print(f"  {name:10s} T {d:5.2f} m {k:20s} demo {va:12.3f}  imported "
                      f"{vb:12.3f}  {e:+.3f} %")
    print(f"largest deviation {worst:.3f} % (goal 0.5 %)")
    return 0 if worst <= 0.5 else 1


if __name__ == "__main__":
    sys.exit(main())
