"""Screenshots of the bridge page in day, dusk and night at 1280 x 800 and 1920 x 1080.

Serves the shipped demo cube (or ``--cube``) on 127.0.0.1, opens it in Debian chromium
(``/usr/bin/chromium`` through Playwright; no browser download), puts the own ship in danger
(a point found in the cube) so that the zone colours are on screen, and writes
``<palette>_<width>x<height>.png`` into OUT_DIR. For each palette and size it prints the
smallest text contrast measured in the browser (computed styles of every visible text element,
shadow roots included, and Bokeh's canvas text colours against the figure background; see
:mod:`polarguide.dashboard.audit`) and whether the page needs a horizontal scroll.

Run:  python scripts/screenshots.py OUT_DIR [--cube CUBE.nc]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

CHROMIUM = "/usr/bin/chromium"
SIZES = ((1280, 800), (1920, 1080))
PALETTES = ("day", "dusk", "night")


def danger_point(guide):
    """(GM, Hs, Tp, course, speed) with the own ship in danger, waves from 000; or None."""
    from polarguide.risk.zones import DANGER

    ld = guide.loadings[0]
    thr = guide.thresholds(ld)
    for gm in guide.gm_m[:3]:
        for hs in guide.hs_m[len(guide.hs_m) // 2:]:
            for tp in guide.tp_s:
                s = guide.query(ld, gm, hs, tp, thr)
                for v in (6.0, 9.0, 12.0):
                    for mu in (180.0, 0.0):
                        if int(s.zone_at(v, mu)) == DANGER:
                            return float(gm), float(hs), float(tp), (
                                0.0 if mu == 180.0 else 180.0), v
    return None


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("out_dir", help="folder for the PNG files (created)")
    ap.add_argument("--cube", default="demo", help="cube file or shipped cube name")
    args = ap.parse_args(argv)
    from playwright.sync_api import sync_playwright

    import panel as pn

    from polarguide.cube.query import load_guide
    from polarguide.dashboard import audit, serve
    from polarguide.dashboard.theme import THEMES

    out = Path(args.out_dir)
    out.mkdir(parents=True, exist_ok=True)
    guide = load_guide(args.cube)
    pt = danger_point(guide)
    url = serve(args.cube, port=0, address="127.0.0.1", threaded=True).url
    rows = []
    try:
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path=CHROMIUM, args=[
                "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage"])
            page = browser.new_page(viewport={"width": SIZES[0][0], "height": SIZES[0][1]})
            errors = []
            page.on("pageerror", lambda exc: errors.append(str(exc)))
            page.goto(url)
            page.wait_for_function(
                "() => window.Bokeh && Bokeh.documents.length > 0 && Bokeh.documents[0]"
                ".get_model_by_name('polar-meta') && Bokeh.documents[0].get_model_by_name("
                "'polar-meta').data.rev[0] > 0")
            if pt is not None:
                for css, v in zip(("pg-gm-input", "pg-hs-input", "pg-tp-input",
                                   "pg-course-input", "pg-speed-input"), pt):
                    box = page.locator(f".{css} input")
                    box.fill(str(v))
                    box.press("Enter")
                page.wait_for_function("() => Bokeh.documents[0].get_model_by_name("
                                       "'polar-meta').data.own_zone[0] === 'danger'")
            for w, h in SIZES:
                page.set_viewport_size({"width": w, "height": h})
                for name in PALETTES:
                    page.locator(f".pg-palette button:has-text('{name}')").click()
                    page.wait_for_function(
                        "(bg) => Bokeh.documents[0].get_model_by_name('polar-figure')"
                        ".background_fill_color === bg", arg=THEMES[name].background)
                    time.sleep(1.0)
                    page.evaluate("() => window.scrollTo(0, 0)")
                    path = out / f"{name}_{w}x{h}.png"
                    page.screenshot(path=str(path))
                    items = page.evaluate(audit.JS_CONTRAST)
                    lo, n = audit.summary(items)
                    lay = page.evaluate(audit.JS_LAYOUT)
                    scroll = lay["scroll_width"] > lay["client_width"]
                    worst = audit.worst(items, 1)[0] if items else {}
                    rows.append((name, w, h, lo, n, scroll, len(lay["cut"]), path.name,
                                 worst.get("text", "")))
            browser.close()
    finally:
        pn.state.kill_all_servers()
    print(f"{'palette':8} {'size':>10} {'min contrast':>13} {'texts':>6} {'h-scroll':>9} "
          f"{'cut':>4}  file  (lowest: text)")
    for name, w, h, lo, n, scroll, cut, fn, txt in rows:
        print(f"{name:8} {w:>5}x{h:<4} {lo:>12.2f}:1 {n:>6} {'yes' if scroll else 'no':>9} "
              f"{cut:>4}  {fn}  ({txt[:40]!r})")
    if errors:
        print(f"page errors: {errors}")
    bad = [r for r in rows if r[3] < audit.MIN_CONTRAST or r[5] or r[6]]
    return 1 if bad or errors else 0


if __name__ == "__main__":
    sys.exit(main())
