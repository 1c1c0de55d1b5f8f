"""Surface-grid import (`polarguide ship import-grid`): reading, cutting, the KCS validation.

The KCS grid is read from ../shared/ships/kcs beside the clone (never copied into the repo); the
KCS tests skip when it is absent. The README there quotes an integration of the grid itself, made
outside this package: volume 52,037.7 m^3, LCB 3.404 m aft of midship, KB 5.907 m, BMt 9.041 m,
KMt 14.947 m, waterplane area 6,153.7 m^2 (Lpp 230 m, T 10.8 m even keel). Of these only the LCB
(-1.48 % Lpp) is also a published particular; the published volume (52,030 m^3) is of the model,
not of this grid.

Bounds: the imported grid integrates to within 0.03 % (volume, waterplane) and 2 mm (LCB, KB, BM,
KM) of the README's figures for every file set (measured: volume -0.029 %, waterplane -0.036 %,
LCB -1.9 mm, BM -2.0 mm, KM -1.3 mm, KB -0.3 mm); the bounds below are 2-3 times that.
"""

from __future__ import annotations

import argparse
import csv
import json
from pathlib import Path

import numpy as np
import pytest

import polarguide
from polarguide.errors import InputError, ShipFileError
from polarguide.cli import main as cli_main
from polarguide.cli.ship import add_subparser as add_ship_subparser
from polarguide.ship import hydrostatics as hydro
from polarguide.ship.gridimport import (import_grid, read_tecplot_points,
                                   station_positions)

REPO = Path(__file__).resolve().parents[1]
KCS_DIR = REPO.parent / "shared" / "ships" / "kcs"
KCS_SKIP = "../shared/ships/kcs not present: KCS validation needs the shared folder beside the clone"

LPP, DEPTH, DRAFT, KG, KXX = 230.0, 19.0, 10.8, 14.35, 13.36
GRID_INTEGRALS = dict(volume_m3=52037.7, lcb_aft_of_midship_m=3.404, kb_m=5.907, bm_m=9.041,
                 km_m=14.947, waterplane_area_m2=6153.7)


def kcs_files(*names):
    if not KCS_DIR.is_dir() or not all((KCS_DIR / n).is_file() for n in names):
        pytest.skip(KCS_SKIP)
    return [KCS_DIR / n for n in names]


def import_kcs(out_dir, names=("kcs_bow2.dat", "kcs_stn2.dat"), **kw):
    args = dict(name="kcs", out_dir=out_dir, x_aft=True, deck_z_m=DEPTH, service_speed_kn=24.0,
                draft_m=DRAFT, kg_m=KG, kxx_m=KXX)
    args.update(kw)
    return import_grid(kcs_files(*names), LPP, **args)


# ----------------------------------------------------------------------------------------------
# independent hydrostatics: shoelace areas of the section polygons clipped at the waterline,
# waterline crossings of the polygon edges, trapezoid rule over the stations


def _clip_below(py, pz, level):
    """Sutherland-Hodgman clip of a closed polygon to z <= level."""
    out_y, out_z = [], []
    n = len(py)
    for i in range(n):
        y0, z0, y1, z1 = py[i], pz[i], py[(i + 1) % n], pz[(i + 1) % n]
        in0, in1 = z0 <= level, z1 <= level
        if in0:
            out_y.append(y0)
            out_z.append(z0)
        if in0 != in1:
            t = (level - z0) / (z1 - z0)
            out_y.append(y0 + t * (y1 - y0))
            out_z.append(level)
    return np.array(out_y), np.array(out_z)


def _waterline_intervals(py, pz, level):
    """Sorted y where the polygon edges cross z = level, paired into wetted intervals."""
    z1, y1 = np.roll(pz, -1), np.roll(py, -1)
    c = (pz <= level) != (z1 <= level)
    t = (level - pz[c]) / (z1[c] - pz[c])
    ys = np.sort(py[c] + t * (y1[c] - py[c]))
    return ys.reshape(-1, 2) if len(ys) % 2 == 0 else np.empty((0, 2))


def independent_hydrostatics(hull, draft_m):
    area, mz, wl_b, wl_i = [], [], [], []
    for py, pz in zip(hull.poly_y, hull.poly_z):
        cy, cz = _clip_below(py, pz, draft_m)
        if len(cy) < 3:
            area.append(0.0), mz.append(0.0)
        else:
            y1, z1 = np.roll(cy, -1), np.roll(cz, -1)
            cross = cy * z1 - y1 * cz
            area.append(0.5 * cross.sum())
            mz.append(((cz + z1) * cross).sum() / 6.0)
        iv = _waterline_intervals(py, pz, draft_m)
        wl_b.append(float((iv[:, 1] - iv[:, 0]).sum()))
        wl_i.append(float(((iv[:, 1] ** 3 - iv[:, 0] ** 3) / 3.0).sum()))
    x = hull.x
    area, mz, wl_b, wl_i = map(np.asarray, (area, mz, wl_b, wl_i))
    vol = np.trapezoid(area, x)
    kb = np.trapezoid(mz, x) / vol
    bm = np.trapezoid(wl_i, x) / vol
    return dict(volume_m3=vol, lcb_m=np.trapezoid(area * x, x) / vol, kb_m=kb, bm_m=bm,
                km_m=kb + bm, waterplane_area_m2=np.trapezoid(wl_b, x))


# ----------------------------------------------------------------------------------------------
# KCS validation


@pytest.fixture(scope="module")
def kcs_ship(tmp_path_factory):
    path = import_kcs(tmp_path_factory.mktemp("kcs"))
    return polarguide.load_ship(path)


def assert_matches_grid_integrals(h, bm=True):
    """The README's grid integration, to 2-3 times the measured agreement (module docstring)."""
    ref = GRID_INTEGRALS
    assert h["volume_m3"] == pytest.approx(ref["volume_m3"], rel=6e-4)
    assert h["lcb_m"] == pytest.approx(LPP / 2 - ref["lcb_aft_of_midship_m"], abs=0.005)
    assert h["km_m"] == pytest.approx(ref["km_m"], abs=0.003)
    assert h["kb_m"] == pytest.approx(ref["kb_m"], abs=0.001)
    if bm:
        assert h["bm_m"] == pytest.approx(ref["bm_m"], abs=0.005)
        assert h["waterplane_area_m2"] == pytest.approx(ref["waterplane_area_m2"], rel=8e-4)


@pytest.mark.independent
def test_kcs_independent_integration_matches_readme_integration(kcs_ship):
    """The imported KCS grid, integrated by this file's own polygon code, against the grid
    integration quoted in ../shared/ships/kcs/README.md."""
    assert_matches_grid_integrals(independent_hydrostatics(kcs_ship.hull, DRAFT))


@pytest.mark.independent
def test_kcs_hydrostatics_module_matches_readme_integration_and_independent(kcs_ship):
    """The hydrostatics module on the imported KCS against the README's grid integration, and
    against this file's own polygon integration to round-off."""
    ld = kcs_ship.loading("design")
    u = hydro.upright_particulars(kcs_ship.hull, ld.draft_m, ld.trim_m, lpp_m=kcs_ship.lpp_m)
    got = {k: getattr(u, k) if not isinstance(u, dict) else u[k]
           for k in ("volume_m3", "lcb_m", "kb_m", "bm_m", "km_m", "waterplane_area_m2")}
    assert_matches_grid_integrals(got)
    # the test's own polygon integration above agrees with the module to round-off (measured 1e-15
    # relative): both integrate the same sections exactly, so any real difference is a defect
    ind = independent_hydrostatics(kcs_ship.hull, DRAFT)
    for k in ("volume_m3", "waterplane_area_m2"):
        assert got[k] == pytest.approx(ind[k], rel=1e-10), k
    for k in ("lcb_m", "kb_m", "bm_m", "km_m"):
        assert got[k] == pytest.approx(ind[k], abs=1e-8), k
    # GM of the roll-study loading: README KMt 14.947 - KG 14.35 = 0.597 m ("about 0.60 m");
    # measured 0.596 m
    assert got["km_m"] - KG == pytest.approx(0.597, abs=0.003)


@pytest.mark.regression
def test_kcs_ship_file(kcs_ship):
    s = kcs_ship
    assert s.lpp_m == LPP and s.depth_m == DEPTH and s.service_speed_kn == 24.0
    assert s.breadth_m == pytest.approx(32.2, abs=0.01)
    assert "kcs_bow2.dat" in s.description and "kcs_stn2.dat" in s.description
    ld = s.loading("design")
    assert (ld.draft_m, ld.trim_m, ld.kg_m, ld.kxx_m) == (DRAFT, 0.0, KG, KXX)
    x = s.hull.x
    assert 60 <= len(x) <= 110
    assert np.all(np.diff(x) > 0)
    # the stern overhang aft of the AP and the bulb ahead of the FP, within 5 % Lpp
    assert -0.05 * LPP <= x[0] < -5.0 and LPP + 6.0 < x[-1] <= 1.05 * LPP
    assert {0.0, LPP / 2, LPP} <= set(np.round(x, 4))
    dx = np.diff(x)
    assert dx[0] < 0.5 * np.median(dx) and dx[-1] < 0.5 * np.median(dx)
    for y, z in zip(s.hull.half_y, s.hull.half_z):
        assert y[0] == 0.0 and np.all(y >= 0) and np.all(np.diff(z) >= 0)
        assert z[-1] <= DEPTH
    # midship: flat bottom on the baseline, wall side continued vertically to the deck
    i = int(np.argmin(np.abs(x - LPP / 2)))
    y, z = s.hull.half_y[i], s.hull.half_z[i]
    assert z[0] == pytest.approx(0.0, abs=1e-3) and z[-1] == DEPTH
    assert y[-1] == pytest.approx(16.1, abs=0.01)
    assert y[-2] == y[-1] and z[-2] == pytest.approx(15.0, abs=0.01)  # top of the grid
    # the FP station: bulb, then the stem from the design waterline up
    i = int(np.argmin(np.abs(x - LPP)))
    y, z = s.hull.half_y[i], s.hull.half_z[i]
    assert y[np.searchsorted(z, 7.0)] > 1.0          # the bulb
    assert np.interp(10.0, z, y) < 0.05              # the gap above it
    # the aftmost station: overhang above the design waterline only
    assert s.hull.half_z[0][0] > DRAFT


@pytest.mark.regression
def test_kcs_offsets_csv_format(tmp_path):
    path = import_kcs(tmp_path)
    csv_path = tmp_path / "kcs_offsets.csv"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["kcs.toml", "kcs_offsets.csv"]
    rows = list(csv.reader(csv_path.read_text().splitlines()))
    assert rows[0] == ["x", "y", "z"]
    xs = [float(r[0]) for r in rows[1:]]
    starts = [xs[0]] + [b for a, b in zip(xs, xs[1:]) if b != a]
    assert starts == sorted(set(starts))   # contiguous stations, increasing x
    assert path.read_text().count("[[loading]]") == 1


@pytest.mark.independent
@pytest.mark.parametrize("names", [
    ("kcs_bow1.dat", "kcs_stn1.dat", "kcs_bow2.dat", "kcs_stn2.dat"),
    ("kcs_bow1.dat", "kcs_stn1.dat"),
], ids=["all-four", "below-waterline"])
def test_kcs_other_file_sets_agree(tmp_path, names):
    """Merging all four files, or only the files up to the waterline plus the deck continuation,
    gives the same underwater hull."""
    s = polarguide.load_ship(import_kcs(tmp_path, names=names))
    assert_matches_grid_integrals(independent_hydrostatics(s.hull, DRAFT))
    assert max(z[-1] for z in s.hull.half_z) == DEPTH


@pytest.mark.regression
def test_read_kcs_blocks():
    bow1, bow2 = kcs_files("kcs_bow1.dat", "kcs_bow2.dat")
    (b,) = read_tecplot_points(bow1)
    assert b.shape == (61, 80, 3)
    assert b[0, :, 1].max() == 0.0               # k = 0 is the keel/stem line on the centre plane
    assert b[-1, :, 2].max() == 0.0              # k = 60 the design waterline
    bulb, main_ = read_tecplot_points(bow2)
    assert bulb.shape[0] * bulb.shape[1] == 31 * 41 and main_.shape == (61, 80, 3)
    assert bulb[..., 0].max() < -0.49 and main_[..., 2].max() == pytest.approx(0.018261)
    # the fast index of the bulb block is the one with 31 points (rows without jumps)
    assert bulb.shape == (41, 31, 3)
    assert np.linalg.norm(np.diff(bulb, axis=1), axis=-1).max() < 0.005


@pytest.mark.equivalence
def test_zone_headers_give_the_layout(tmp_path):
    stn2 = kcs_files("kcs_stn2.dat")[0]
    lines = stn2.read_text().splitlines()
    f = tmp_path / "stn2_zones.dat"
    f.write_text("\n".join(['TITLE = "KCS stern"', 'VARIABLES = "x", "y", "z"',
                            "ZONE T=\"stern\", I=31, J=41, F=POINT", *lines[:1271],
                            "ZONE I=80, J=61, DATAPACKING=POINT", *lines[1271:]]) + "\n")
    a = read_tecplot_points(stn2)
    b = read_tecplot_points(f)
    assert [x.shape for x in b] == [(41, 31, 3), (61, 80, 3)]
    for u, v in zip(a, b):
        np.testing.assert_array_equal(u, v)


# ----------------------------------------------------------------------------------------------
# synthetic grid (no shared data needed): a Wigley hull against its exact volume


def wigley_grid(path, n_girth=31, n_len=61, lpp=100.0, breadth=10.0, draft=6.25, zones=False,
                skew=0.0):
    """Wigley hull y = B/2 (1 - (2x/L)^2)(1 - (z/T)^2) (1 + skew 2x/L), in Lpp units, x forward
    from midship, z = 0 at the waterline."""
    x = np.linspace(-0.5, 0.5, n_len)
    zeta = np.linspace(-1.0, 0.0, n_girth)
    lines = [f"ZONE I={n_len}, J={n_girth}"] if zones else []
    for zz in zeta:
        for xx in x:
            y = 0.5 * breadth / lpp * (1 - (2 * xx) ** 2) * (1 - zz ** 2) * (1 + skew * 2 * xx)
            lines.append(f"{xx:.8e} {y:.8e} {zz * draft / lpp:.8e}")
    path.write_text("\n".join(lines) + "\n")
    return path


@pytest.mark.independent
@pytest.mark.parametrize("zones", [False, True])
def test_wigley_hull_volume(tmp_path, zones):
    """A Wigley hull grid against its closed forms: V = 4/9 L B T, A_W = 2/3 L B, LCB at
    midship."""
    f = wigley_grid(tmp_path / "wigley.dat", zones=zones)
    path = import_grid([f], 100.0, name="wigley", out_dir=tmp_path / "out", deck_z_m=10.0,
                       service_speed_kn=15.0, draft_m=6.25, kg_m=5.0, kxx_m=4.0)
    s = polarguide.load_ship(path)
    h = independent_hydrostatics(s.hull, 6.25)
    exact_volume = 4.0 / 9.0 * 100.0 * 10.0 * 6.25
    # the 61 x 31 grid's polygon sections miss the exact integrals by the discretisation only
    # (measured: volume -0.067 %, waterplane -0.041 %, LCB -6 mm); bounds about twice that
    assert h["volume_m3"] == pytest.approx(exact_volume, rel=1.5e-3)
    assert h["lcb_m"] == pytest.approx(50.0, abs=0.015)
    assert h["waterplane_area_m2"] == pytest.approx(2.0 / 3.0 * 100.0 * 10.0, rel=1e-3)
    assert s.breadth_m == pytest.approx(10.0, abs=1e-3) and s.depth_m == 10.0
    # the wall above the waterline continues vertically
    i = int(np.argmin(np.abs(s.hull.x - 50.0)))
    assert s.hull.half_z[i][-1] == 10.0 and s.hull.half_y[i][-1] == pytest.approx(5.0, abs=1e-3)


@pytest.mark.equivalence
def test_x_forward_and_origin_at_ap(tmp_path):
    """The same hull given with x forward from midship and with x aft from the AP."""
    f = wigley_grid(tmp_path / "w.dat", lpp=100.0, skew=0.3)   # fuller forward
    g = tmp_path / "w_ap.dat"
    pts = np.loadtxt(f)
    pts[:, 0] = -(pts[:, 0] + 0.5)       # origin at the AP, x positive aft
    np.savetxt(g, pts)
    a = polarguide.load_ship(import_grid([f], 100.0, name="a", out_dir=tmp_path, deck_z_m=8.0,
                                         service_speed_kn=10.0, draft_m=5.0, kg_m=4.0,
                                         kxx_m=3.0))
    b = polarguide.load_ship(import_grid([g], 100.0, name="b", out_dir=tmp_path, deck_z_m=8.0,
                                         x_aft=True, x_origin="ap", service_speed_kn=10.0,
                                         draft_m=5.0, kg_m=4.0, kxx_m=3.0))
    ha, hb = independent_hydrostatics(a.hull, 5.0), independent_hydrostatics(b.hull, 5.0)
    # the same points in other axes: identical sections (measured difference 0), so round-off only
    assert hb["volume_m3"] == pytest.approx(ha["volume_m3"], rel=1e-10)
    assert hb["lcb_m"] == pytest.approx(ha["lcb_m"], abs=1e-8)
    assert ha["lcb_m"] > 52.0             # forward of midship, as built


@pytest.mark.regression
def test_station_positions():
    x = station_positions(-6.0, 237.0, 230.0, 81)
    assert -6.0 < x[0] < -5.99 and 236.99 < x[-1] < 237.0
    assert {0.0, 115.0, 230.0} <= set(x)
    assert np.all(np.diff(x) > 0)


# ----------------------------------------------------------------------------------------------
# bad input


@pytest.mark.regression
@pytest.mark.parametrize("text, needle", [
    ("0.1 0.2 0.3\n0.1 0.2\n", "line 2"),
    ("0.1 0.2 0.3\n0.1 abc 0.3\n", "'abc'"),
    ("0.1 0.2 0.3\n0.1 nan 0.3\n", "non-finite"),
    ("0.1 0.2 0.3 0.4\n", "line 1"),
    ("", "no grid points"),
    ("0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 0 1\n", "structured"),
    ("ZONE I=3, J=2\n0 0 0\n1 0 0\n2 0 0\n0 1 0\n", "declares"),
    ("ZONE I=3, J=2, F=BLOCK\n", "POINT"),
])
def test_malformed_file_names_file_and_line(tmp_path, text, needle):
    f = tmp_path / "broken.dat"
    f.write_text(text)
    with pytest.raises(InputError) as exc:
        read_tecplot_points(f)
    assert "broken.dat" in str(exc.value) and needle in str(exc.value)
    with pytest.raises(InputError, match="broken.dat"):
        import_grid([f], 230.0, name="x", out_dir=tmp_path / "out")
    assert not (tmp_path / "out" / "x.toml").exists()


@pytest.mark.regression
def test_missing_file(tmp_path):
    with pytest.raises(InputError, match="nothere.dat.*not found"):
        read_tecplot_points(tmp_path / "nothere.dat")


@pytest.mark.regression
def test_bad_parameters(tmp_path):
    f = wigley_grid(tmp_path / "w.dat")
    with pytest.raises(InputError, match="--deck-z"):
        import_grid([f], 100.0, name="w", out_dir=tmp_path, deck_z_m=3.0)
    with pytest.raises(InputError, match="--kg"):
        import_grid([f], 100.0, name="w", out_dir=tmp_path, draft_m=5.0, kxx_m=3.0)
    with pytest.raises(InputError, match="--name"):
        import_grid([f], 100.0, name="../w", out_dir=tmp_path)
    with pytest.raises(InputError, match="scale"):
        import_grid([f], float("nan"), name="w", out_dir=tmp_path)
    with pytest.raises(InputError, match="x origin"):  # origin at the AP: half the hull aft of it
        import_grid([f], 100.0, name="w", out_dir=tmp_path, x_origin="ap")
    with pytest.raises(InputError, match="must reach the AP"):  # half a hull only
        g = tmp_path / "fore.dat"
        pts = np.loadtxt(f).reshape(31, 61, 3)[:, 30:]
        np.savetxt(g, pts.reshape(-1, 3))
        import_grid([g], 100.0, name="w", out_dir=tmp_path)
    with pytest.raises(InputError, match="does not validate.*kxx"):  # kxx > B
        import_grid([f], 100.0, name="w", out_dir=tmp_path, deck_z_m=8.0,
                    service_speed_kn=10.0, draft_m=5.0, kg_m=4.0, kxx_m=30.0)
    assert not list(tmp_path.glob("w*.toml")) and not list(tmp_path.glob(".w-import-*"))


@pytest.mark.regression
def test_existing_file_needs_overwrite(tmp_path):
    f = wigley_grid(tmp_path / "w.dat")
    import_grid([f], 100.0, name="w", out_dir=tmp_path / "o")
    with pytest.raises(InputError, match="exists"):
        import_grid([f], 100.0, name="w", out_dir=tmp_path / "o")
    import_grid([f], 100.0, name="w", out_dir=tmp_path / "o", overwrite=True)
    assert sorted(p.name for p in (tmp_path / "o").iterdir()) == ["w.toml", "w_offsets.csv"]


@pytest.mark.regression
def test_without_speed_and_loading_the_file_says_what_is_missing(tmp_path):
    f = wigley_grid(tmp_path / "w.dat")
    path = import_grid([f], 100.0, name="w", out_dir=tmp_path, deck_z_m=8.0)
    text = path.read_text()
    assert "# service_speed_kn" in text and "# [[loading]]" in text
    with pytest.raises(ShipFileError, match="service_speed_kn"):
        polarguide.load_ship(path)


# ----------------------------------------------------------------------------------------------
# command line


@pytest.mark.regression
def test_cli_main_kcs(tmp_path, capsys):
    files = [str(p) for p in kcs_files("kcs_bow2.dat", "kcs_stn2.dat")]
    rc = cli_main(["ship", "import-grid", *files, "--scale", "230", "--x-aft", "--deck-z", "19.0", "--name", "kcs",
               "--out", str(tmp_path), "--service-speed-kn", "24", "--draft", "10.8",
               "--kg", "14.35", "--kxx", "13.36", "--json"])
    assert rc == 0
    info = json.loads(capsys.readouterr().out)
    assert info["toml"] == str(tmp_path / "kcs.toml") and info["complete"] is True
    assert info["breadth_m"] == pytest.approx(32.2, abs=0.01) and info["depth_m"] == 19.0
    s = polarguide.load_ship(tmp_path / "kcs.toml")
    assert s.loading("design").kg_m == KG


@pytest.mark.regression
def test_cli_bad_input_is_one_message(tmp_path, capsys):
    f = tmp_path / "broken.dat"
    f.write_text("0.1 0.2 0.3\n0.4 0.5\n")
    rc = cli_main(["ship", "import-grid", str(f), "--scale", "230", "--name", "b", "--out", str(tmp_path)])
    assert rc == 2
    err = capsys.readouterr().err
    assert "broken.dat" in err and "line 2" in err and "Traceback" not in err
    assert err.count("\n") == 1


@pytest.mark.regression
def test_add_subparser_wires_into_argparse(tmp_path, capsys):
    f = wigley_grid(tmp_path / "w.dat")
    parser = argparse.ArgumentParser(prog="polarguide")
    add_ship_subparser(parser.add_subparsers(dest="command"))
    args = parser.parse_args(["ship", "import-grid", str(f), "--scale", "100", "--deck-z", "8",
                              "--name", "w", "--out", str(tmp_path / "o")])
    assert args.func(args) == 0
    assert (tmp_path / "o" / "w.toml").exists() and (tmp_path / "o" / "w_offsets.csv").exists()
    out = capsys.readouterr()
    assert "wrote" in out.out and "service_speed_kn" in out.err
    with pytest.raises(SystemExit):
        parser.parse_args(["ship", "import-grid", str(f), "--name", "w", "--out", "x"])  # no --scale
