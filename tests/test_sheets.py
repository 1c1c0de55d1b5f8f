"""Printed polar sheets: pages, text, reproducibility, vector output, fonts, options.

The poppler checks (pdftotext, pdfimages, pdffonts) skip with a stated reason when poppler-utils
is not installed; the rest runs everywhere. Manuals here use a reduced sea-state grid (2 Hs x
2 Tp) to keep the module within a few seconds; the page structure is the same as for the full grid.
"""

from __future__ import annotations

import argparse
import hashlib
import os
import re
import shutil
import struct
import subprocess
import sys
import zlib
from pathlib import Path

import numpy as np
import pytest

from polarguide.cli import main as cli_main
from polarguide.cli import sheets as sheets_cli
from polarguide.sheets import manual as manual_mod
from polarguide.sheets import polar as sheet_polar
from polarguide.sheets import selection
from polarguide.sheets import style
from polarguide.sheets import view as print_view

from polarguide.risk import zones
from polarguide.errors import CubeFileError, InputError

sys.path.insert(0, str(Path(__file__).resolve().parent))
from synthetic_cube import synthetic_cube, write_synthetic_cube  # noqa: E402

SHIP = "Demo post-Panamax container ship"
SMALL = dict(hs=[3.0, 7.0], tp=[9.0, 15.0])
PAIRS = [(3.0, 9.0), (7.0, 15.0)]


def _need(tool):
    if shutil.which(tool) is None:
        pytest.skip(f"{tool} not found: install poppler-utils (apt-get install poppler-utils) "
                    "for the PDF text/image/font checks")
    return tool


def _run(*cmd):
    return subprocess.run(cmd, check=True, capture_output=True, text=True).stdout


def _pdftotext(path, *opts):
    return _run(_need("pdftotext"), *opts, str(path), "-")


def _words(text):
    return " ".join(text.split())


def _page_count(path):
    return len(re.findall(rb"/Type /Page[^s]", Path(path).read_bytes()))


def _content_streams(path):
    data = Path(path).read_bytes()
    for m in re.finditer(rb"stream\n(.*?)endstream", data, re.S):
        try:
            yield zlib.decompress(m.group(1)).decode("latin1")
        except zlib.error:
            continue


@pytest.fixture(scope="module")
def cube_path(tmp_path_factory):
    return write_synthetic_cube(tmp_path_factory.mktemp("cube") / "synthetic.nc")


@pytest.fixture(scope="module")
def manual(cube_path, tmp_path_factory):
    """Both loadings, two GMs (2 x 2 sheets), two sea-state pairs on each, colour."""
    out = tmp_path_factory.mktemp("manual") / "manual.pdf"
    return manual_mod.make_manual(cube_path, out, gms=[1.0, 2.5], sea_states=PAIRS)


@pytest.fixture(scope="module")
def mono(cube_path, tmp_path_factory):
    out = tmp_path_factory.mktemp("mono") / "mono.pdf"
    return manual_mod.make_manual(cube_path, out, loadings=["full load"], gms=[1.0],
                              monochrome=True, date="2027-02-03", **SMALL)


# ---- structure and content --------------------------------------------------------------------
@pytest.mark.regression
def test_page_count_cover_index_and_one_page_per_sheet(manual):
    # cover + index + 2 loadings x 2 GMs
    assert manual.pages == 6
    assert _page_count(manual.path) == 6
    assert manual.bytes == manual.path.stat().st_size
    assert [s[2] for s in manual.sheets] == [3, 4, 5, 6]
    assert [s[:2] for s in manual.sheets] == [("full load", 1.0), ("full load", 2.5),
                                              ("light load", 1.0), ("light load", 2.5)]
    if shutil.which("pdfinfo"):
        info = _run("pdfinfo", str(manual.path))
        assert re.search(r"Pages:\s+6", info)
        assert "A4" in info


@pytest.mark.regression
def test_text_content(manual, cube_path):
    text = _pdftotext(manual.path)
    flat = _words(text)
    for needle in (SHIP, "GM 1.00 m", "GM 2.50 m", "full load", "light load", "Hs 3 m",
                   "Hs 7 m", "Tp 9 s", "Tp 15 s", "4 kn", "24 kn", "head seas", "following seas",
                   "beam", "quartering", "Index of sheets", "2026-01-01",
                   "caution: max roll 15-25 deg", "danger: max roll 25 deg or more",
                   "Hs 7 m, Tp 9 s not selected"):
        assert needle in flat, needle
    # the supporting-tool statement of MSC.1/Circ.1228 on the cover, and the footer of every page
    assert _words(style.SUPPORTING_TOOL) in flat
    assert flat.count(style.FOOTER_NOTE) == 6
    # provenance: the cube file's own SHA-256 and the ship hash from the attrs
    assert hashlib.sha256(Path(cube_path).read_bytes()).hexdigest() in flat
    assert "0" * 64 in flat
    # each sheet page names its loading and GM
    page5 = _words(_pdftotext(manual.path, "-f", "5", "-l", "5"))
    assert "Sheet 3: light load, GM 1.00 m" in page5
    assert "page 5 of 6" in page5


@pytest.mark.regression
def test_every_page_is_vector(manual, mono):
    for res in (manual, mono):
        out = _run(_need("pdfimages"), "-list", str(res.path)).strip().splitlines()
        assert len(out) == 2, out          # only the two header lines: no raster image


@pytest.mark.regression
def test_fonts_embedded_truetype(manual):
    out = _run(_need("pdffonts"), str(manual.path)).strip().splitlines()[2:]
    assert out, "no fonts listed"
    for row in out:
        assert "TrueType" in row and "Type 3" not in row, row
        cols = row.split()
        assert "yes" in cols[-5:-3], row    # emb = yes (and subset)


@pytest.mark.equivalence
def test_byte_identical_for_same_input(cube_path, tmp_path):
    """Same cube and options -> same bytes: in this process and in a fresh one with another
    hash seed (no date, producer or id from the environment)."""
    args = dict(loadings=["light load"], gms=[2.0], sea_states=[(7.0, 15.0)])
    a = manual_mod.make_manual(cube_path, tmp_path / "a.pdf", **args)
    b = manual_mod.make_manual(cube_path, tmp_path / "b.pdf", **args)
    code = ("import sys; from polarguide import sheets; "
            f"sheets.make_manual({str(cube_path)!r}, sys.argv[1], loadings=['light load'], "
            "gms=[2.0], sea_states=[(7.0, 15.0)])")
    env = {**os.environ, "PYTHONHASHSEED": "12345", "SOURCE_DATE_EPOCH": "1"}
    subprocess.run([sys.executable, "-c", code, str(tmp_path / "c.pdf")], check=True, env=env)
    ref = a.path.read_bytes()
    assert b.path.read_bytes() == ref
    assert (tmp_path / "c.pdf").read_bytes() == ref
    assert b"CreationDate" not in ref and b"Producer" not in ref


@pytest.mark.regression
def test_monochrome_is_grey_with_hatches(manual, mono):
    assert mono.pages == 3

    def fills(res):
        cols = set()
        for s in _content_streams(res.path):
            for m in re.finditer(r"([\d.]+) ([\d.]+) ([\d.]+) (?:rg|RG)\b", s):
                cols.add(tuple(round(float(v), 3) for v in m.groups()))
        return cols

    grey = fills(mono)
    assert grey and all(r == g == b for r, g, b in grey), grey - {c for c in grey
                                                                  if c[0] == c[1] == c[2]}
    assert any(len(set(c)) > 1 for c in fills(manual))      # the colour print has colours
    # hatch patterns present (the second cue) in both
    for res in (manual, mono):
        assert b"/PatternType 1" in res.path.read_bytes()
    text = _words(_pdftotext(mono.path))
    assert "head seas" in text
    # an explicit date replaces the cube's creation date (never the wall clock)
    assert "Date: 2027-02-03" in text and "2026-01-01" not in text.replace(
        "Cube created 2026-01-01", "")


@pytest.mark.regression
def test_selection_reduces_pages(cube_path, tmp_path):
    one = manual_mod.make_manual(cube_path, tmp_path / "one.pdf", loadings="light load", gms=[1.5],
                             sea_states=[(7.0, 15.0)])
    assert one.pages == 3 and _page_count(one.path) == 3
    assert one.sheets == (("light load", 1.5, 3),)
    text = _words(_pdftotext(one.path))
    assert "Hs 7 m, Tp 15 s" in text
    assert "Hs 3 m, Tp 9 s" not in text
    assert "full load" not in text.replace("full load:", "")


@pytest.mark.regression
def test_many_sea_states_continue_on_further_pages(cube_path, monkeypatch):
    ds = synthetic_cube()
    sel = selection.select(ds, ["full load"], [1.0])
    monkeypatch.setattr(manual_mod, "MAX_COLS", 3)             # the split, whatever the layout
    monkeypatch.setattr(manual_mod, "MAX_ROWS", 4)
    n_index, plan = manual_mod._plan(sel)
    assert n_index == 1 and len(plan) == 1                     # 3 Hs x 4 Tp fit on one page
    monkeypatch.setattr(manual_mod, "MAX_ROWS", 2)
    n_index, plan = manual_mod._plan(sel)
    assert [(p[4], p[5]) for p in plan] == [(1, 2), (2, 2)]    # part 1 of 2, part 2 of 2
    assert plan[0][3] == (9.0, 11.0) and plan[1][3] == (13.0, 15.0)


@pytest.mark.regression
def test_safe_everywhere_only_when_every_cell_is_computed_and_safe():
    sp, hd = [0.0, 12.0, 24.0], [0.0, 90.0, 180.0]
    safe = np.zeros((2, 2), int)
    assert manual_mod._safe_everywhere(sp, hd, safe)
    caution = safe.copy()
    caution[1, 0] = zones.CAUTION
    assert not manual_mod._safe_everywhere(sp, hd, caution)
    # cells the cube does not cover (headings short of 0 deg, speeds above zero) are not safe
    assert not manual_mod._safe_everywhere(sp, [30.0, 90.0, 180.0], safe)
    assert not manual_mod._safe_everywhere([6.0, 12.0, 24.0], hd, safe)


@pytest.mark.regression
def test_a_sea_state_safe_everywhere_is_a_disc_that_says_so(cube_path, tmp_path):
    ds = selection._open(cube_path)[0]
    thr = selection._loading_thresholds(ds, "full load", zones.Thresholds())
    gm, kinds = None, {}
    for gm in ds["gm_m"].values[::-1]:
        kinds = {}
        for hs in ds["hs_m"].values:
            for tp in ds["tp_s"].values:
                sp, hd, z, _ = selection._sheet_data(ds, "full load", gm, hs, tp, thr)
                kinds.setdefault(manual_mod._safe_everywhere(sp, hd, z), (float(hs), float(tp)))
        if len(kinds) == 2:
            break
    assert set(kinds) == {True, False}, kinds       # the synthetic cube holds both kinds
    res = manual_mod.make_manual(cube_path, tmp_path / "m.pdf", loadings="full load",
                                 gms=[float(gm)], sea_states=[kinds[True], kinds[False]])
    sheet = _words(_pdftotext(res.path, "-f", "3", "-l", "3"))
    assert sheet.count("SAFE at every computed speed (0 to 24 kn) and wave heading") == 1
    assert sheet.count("head seas 180°") == 1        # one labelled polar: the other sea state
    assert "plain disc" in sheet                     # and the key says what the disc means
    assert "safe: max roll below 15 deg" in sheet and "safe: safe" not in sheet   # the legend


@pytest.mark.equivalence
def test_a_long_manual_is_the_same_from_one_or_two_processes(cube_path, tmp_path, monkeypatch):
    """A manual longer than one run of pages renders its runs in worker processes and joins
    them: the same bytes for one or two processes, the same pages and words as one piece."""
    kw = dict(loadings=["full load"], gms=[1.0, 1.5, 2.0], sea_states=PAIRS)
    monkeypatch.setattr(manual_mod, "CHUNK_PAGES", 2)            # 3 sheet pages: two runs
    monkeypatch.setattr(manual_mod, "_usable_cores", lambda: 2)
    two = manual_mod.make_manual(cube_path, tmp_path / "two.pdf", **kw)
    monkeypatch.setattr(manual_mod, "_usable_cores", lambda: 1)
    one = manual_mod.make_manual(cube_path, tmp_path / "one.pdf", **kw)
    monkeypatch.setattr(manual_mod, "CHUNK_PAGES", 100)
    whole = manual_mod.make_manual(cube_path, tmp_path / "whole.pdf", **kw)
    joined = two.path.read_bytes()
    assert joined == one.path.read_bytes()
    assert b"Producer" not in joined and b"CreationDate" not in joined
    assert two.pages == whole.pages == _page_count(two.path) == 5
    text = _pdftotext(two.path)
    assert _words(text) == _words(_pdftotext(whole.path))
    assert [f"page {k} of 5" in _words(_pdftotext(two.path, "-f", str(k), "-l", str(k)))
            for k in range(1, 6)] == [True] * 5
    for row in _run(_need("pdffonts"), str(two.path)).strip().splitlines()[2:]:
        assert "TrueType" in row and "yes" in row.split()[-5:-3], row


# ---- geometry: head seas up, port half mirrored --------------------------------------------
@pytest.mark.regression
def test_screen_intervals_head_up_and_mirrored():
    assert sheet_polar.screen_intervals(172.5, 180.0) == [(-7.5, 7.5)]        # head seas: top
    assert sheet_polar.screen_intervals(0.0, 7.5) == [(172.5, 187.5)]         # following: bottom
    assert sheet_polar.screen_intervals(82.5, 97.5) == [(82.5, 97.5), (262.5, 277.5)]   # beam
    assert sheet_polar.screen_intervals(0.0, 180.0) == [(0.0, 360.0)]


@pytest.mark.regression
def test_polar_cells_place_zones_where_the_cube_says():
    speed = np.arange(0.0, 25.0, 4.0)
    heading = np.arange(0.0, 181.0, 15.0)
    z = np.zeros((speed.size, heading.size), dtype=np.int8)
    z[3, -1] = zones.DANGER          # 12 kn in head seas
    z[5, 6] = zones.CAUTION          # 20 kn in beam seas (mu = 90)
    cells, r_max = sheet_polar.polar_cells(speed, heading, z)
    assert r_max == pytest.approx(26.0)
    (danger,) = cells[zones.DANGER]
    th = np.rad2deg(danger.vertices[:, 0])
    assert th.min() == pytest.approx(-7.5) and th.max() == pytest.approx(7.5)
    assert set(np.round(danger.vertices[:, 1], 6)) == {10.0, 14.0}
    caution = cells[zones.CAUTION]
    assert len(caution) == 2                                   # starboard and mirrored port
    centres = sorted(float(np.rad2deg(p.vertices[:2, 0]).mean()) for p in caution)
    assert centres == pytest.approx([90.0, 270.0])
    # a cube covering only part of 0..180 leaves NO_DATA, never a blank looking safe
    cells, _ = sheet_polar.polar_cells(speed, heading[6:], z[:, 6:])
    assert zones.NO_DATA in cells
    cells, _ = sheet_polar.polar_cells(speed[1:], heading, z[1:])    # lowest speed 4 kn
    (disc,) = cells[zones.NO_DATA]
    assert set(np.round(disc.vertices[:, 1], 6)) == {0.0, 2.0}


# ---- bad input --------------------------------------------------------------------------------
@pytest.mark.regression
@pytest.mark.parametrize("kw, field, value", [
    (dict(loadings=["ful load"]), "--loading", "ful load"),
    (dict(gms=[1.7]), "--gm", "1.7"),
    (dict(hs=[4.0]), "--hs", "4.0"),
    (dict(tp=[10.0]), "--tp", "10.0"),
    (dict(sea_states=[(3.0, 10.0)]), "--sea-state", "10.0"),
    (dict(sea_states=[(3.0, 9.0)], hs=[3.0]), "--sea-state", "3.0"),
    (dict(gms=[]), "--gm", "[]"),
    (dict(date="2026-13-40"), "--date", "2026-13-40"),
])
def test_bad_selection_raises_input_error(cube_path, tmp_path, kw, field, value):
    with pytest.raises(selection.SheetsInputError) as exc:
        manual_mod.make_manual(cube_path, tmp_path / "x.pdf", **kw)
    assert isinstance(exc.value, InputError)
    msg = str(exc.value)
    assert field in msg and value in msg, msg
    assert not (tmp_path / "x.pdf").exists()


@pytest.mark.regression
def test_missing_or_corrupt_cube(tmp_path):
    with pytest.raises(CubeFileError, match="not found"):
        manual_mod.make_manual(tmp_path / "nope.nc", tmp_path / "x.pdf")
    bad = tmp_path / "bad.nc"
    bad.write_bytes(b"not netcdf")
    with pytest.raises(CubeFileError, match="bad.nc"):
        manual_mod.make_manual(bad, tmp_path / "x.pdf")


@pytest.mark.regression
def test_atomic_write_leaves_nothing_on_failure(cube_path, tmp_path, monkeypatch):
    def boom(*a, **k):
        raise RuntimeError("drawing failed")

    monkeypatch.setattr(manual_mod, "_draw_cover", boom)
    with pytest.raises(RuntimeError):
        manual_mod.make_manual(cube_path, tmp_path / "x.pdf", gms=[1.0], loadings=["full load"])
    assert list(tmp_path.iterdir()) == []


# ---- PNG and command line ---------------------------------------------------------------------
def _png_size(path):
    head = Path(path).read_bytes()[:24]
    assert head[:8] == b"\x89PNG\r\n\x1a\n"
    return struct.unpack(">II", head[16:24])


@pytest.mark.regression
def test_png_export(cube_path, tmp_path):
    (png,) = manual_mod.make_sheet_png(cube_path, "full load", 2.0, tmp_path / "s.png", dpi=40,
                                   monochrome=True, **SMALL)
    w, h = _png_size(png)
    assert (w, h) == (int(8.27 * 40), int(11.69 * 40))
    with pytest.raises(selection.SheetsInputError, match="--gm"):
        manual_mod.make_sheet_png(cube_path, "full load", 2.2, tmp_path / "t.png")


def _cli(argv):
    parser = argparse.ArgumentParser(prog="polarguide")
    sheets_cli.add_subparser(parser.add_subparsers(dest="command"))
    args = parser.parse_args(argv)
    return args.func(args)


@pytest.mark.regression
def test_cli_list_forms():
    parser = argparse.ArgumentParser(prog="polarguide")
    sheets_cli.add_subparser(parser.add_subparsers(dest="command"))
    a = parser.parse_args(["sheets", "c.nc", "--loading", "full load", "light load",
                           "--gm", "1.5,2", "--gm", "2.5", "--hs", "3", "5", "--out", "m.pdf"])
    assert a.loading == ["full load", "light load"]
    assert sheets_cli._joined(a.gm, "--gm") == [1.5, 2.0, 2.5]
    assert sheets_cli._joined(a.hs, "--hs") == [3.0, 5.0]
    assert a.tp is None and a.cube == "c.nc"


@pytest.mark.regression
def test_cli_writes_pdf_and_pngs(cube_path, tmp_path, capsys):
    import json

    rc = _cli(["sheets", str(cube_path), "--loading", "full load", "--gm", "1.5,2",
               "--hs", "3", "--tp", "9", "--out", str(tmp_path / "m.pdf"),
               "--png", str(tmp_path / "s.png"), "--png-dpi", "30", "--json"])
    assert rc == 0
    rep = json.loads(capsys.readouterr().out)
    assert rep["pages"] == 4 and rep["sheets"] == 2
    assert [r["page"] for r in rep["index"]] == [3, 4]
    assert [Path(p).name for p in rep["png"]] == ["s_full-load_gm1.5.png",
                                                   "s_full-load_gm2.png"]
    assert _page_count(tmp_path / "m.pdf") == 4


@pytest.mark.regression
@pytest.mark.parametrize("argv, needle", [
    (["--loading", "nope"], "--loading"),
    (["--gm", "1.2"], "--gm"),
    (["--hs", "x"], "--hs"),
    (["--sea-state", "3"], "--sea-state"),
    (["--caution-deg", "30"], "--caution-deg"),
    ([], "--out"),
])
def test_cli_bad_input_one_message_exit_2(cube_path, tmp_path, capsys, argv, needle):
    out = ["--out", str(tmp_path / "m.pdf")] if argv else []     # [] -> the missing --out
    rc = cli_main(["sheets", str(cube_path), *argv, *out])
    err = capsys.readouterr().err
    assert rc == 2
    assert needle in err and "Traceback" not in err
    assert len(err.strip().splitlines()) == 1


@pytest.mark.regression
def test_cli_missing_cube(tmp_path, capsys):
    rc = cli_main(["sheets", str(tmp_path / "none.nc"), "--out", str(tmp_path / "m.pdf")])
    err = capsys.readouterr().err
    assert rc == 2 and "not found" in err and "Traceback" not in err


# ----------------------------------------------------------------------------------------------
# paper equals screen
def _dashboard_cell_zones(dash):
    """The dashboard polar's cell zones as codes, shape (n_speed - 1, n_heading - 1)."""
    from polarguide.dashboard.polar import ZONE_CODE

    names = list(dash.polar.cells.data["zone"])
    half = len(names) // 2                       # the right half; the left one mirrors it
    g = dash.guide
    return np.array([ZONE_CODE[n] for n in names[:half]]).reshape(
        g.speed_kn.size - 1, g.heading_deg.size - 1)


@pytest.mark.equivalence
@pytest.mark.parametrize("layout", ["max_roll", "probability"])
def test_sheet_cells_equal_the_dashboard_cells(layout, tmp_path, monkeypatch):
    pytest.importorskip("panel")
    from polarguide.cube import query
    from polarguide.dashboard.app import BridgeDashboard

    ds = synthetic_cube(layout=layout, max_roll_by_loading={"light load": 20.0})
    path = write_synthetic_cube(tmp_path / "c.nc", layout=layout,
                                max_roll_by_loading={"light load": 20.0})
    guide = query.load_guide(path)
    cube = selection._open(path)[0]
    checked = 0
    for ld, gm, hs, tp in (("full load", 1.5, 7.0, 11.0), ("full load", 1.0, 5.0, 15.0),
                           ("light load", 2.0, 7.0, 13.0), ("light load", 2.5, 3.0, 9.0)):
        dash = BridgeDashboard(guide, initial={"loading": ld, "gm_m": gm, "hs_m": hs,
                                               "tp_s": tp, "course_deg": 0.0,
                                               "wave_from_deg": 0.0, "speed_kn": 8.0})
        screen = _dashboard_cell_zones(dash)
        thr = selection._loading_thresholds(cube, ld, zones.Thresholds())
        paper = selection.sheet_cell_zones(cube, ld, gm, hs, tp, thr)
        np.testing.assert_array_equal(paper, screen, err_msg=f"{ld} {gm} {hs} {tp}")
        assert dash.thresholds.danger_deg == thr.danger_deg
        # and the sheet draws each cell in that zone: the zone path holding the cell centre
        paths, _ = sheet_polar.polar_cells(guide.speed_kn, guide.heading_deg, paper)
        sp, hd = guide.speed_kn, guide.heading_deg
        for i in range(sp.size - 1):
            for j in range(hd.size - 1):
                r = 0.5 * (sp[i] + sp[i + 1])
                screen_deg = 180.0 - 0.5 * (hd[j] + hd[j + 1])
                pt = (np.deg2rad(screen_deg), r)
                drawn = [z for z, ps in paths.items() if any(p.contains_point(pt) for p in ps)]
                assert drawn == [int(paper[i, j])], (i, j, drawn, paper[i, j])
        # "print this view" draws the same cells
        seen = {}
        real = sheet_polar.draw_polar
        monkeypatch.setattr(print_view, "draw_polar", lambda ax, s_, h_, z, **kw: (
            seen.setdefault("z", np.asarray(z)), real(ax, s_, h_, z, **kw))[-1])
        dash._print_view_pdf()
        np.testing.assert_array_equal(seen["z"], screen)
        monkeypatch.setattr(print_view, "draw_polar", real)
        checked += int((screen != zones.SAFE).sum())
    assert checked > 20                      # the comparison saw zones other than safe
    assert ds.attrs.get("max_roll_deg_by_loading")
