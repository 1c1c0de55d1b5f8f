"""Measurements of the served page in a browser: text contrast, layout, light areas.

JavaScript sources evaluated by Playwright (``page.evaluate``) in the browser tests and in
``scripts/screenshots.py``. Everything is computed from what the browser renders: the computed
styles of every element (the DOM and the shadow roots Panel and Bokeh put their widgets in) and,
for text Bokeh draws on a canvas, the text colours the figure is configured with against the
figure's background.

Contrast is the WCAG 2 ratio ``(L1 + 0.05) / (L2 + 0.05)`` of relative luminances; 7:1 is the
enhanced level (WCAG 2.x success criterion 1.4.6).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from collections.abc import Iterable
    from typing import Any

MIN_CONTRAST = 7.0
"""Smallest contrast of any visible text against its background. [-]"""

_COMMON = r"""
const _probe = document.createElement('span');
function rgba(c) {
  if (c === null || c === undefined) return null;
  if (typeof c === 'object' && 'value' in c) c = c.value;
  if (Array.isArray(c)) return [c[0], c[1], c[2], c.length > 3 ? c[3] : 1];
  if (typeof c === 'number') {            // BokehJS packs colours as RGBA uint32
    return [(c >>> 24) & 255, (c >>> 16) & 255, (c >>> 8) & 255, (c & 255) / 255];
  }
  if (typeof c !== 'string') return null;
  let m = c.match(/rgba?\(([^)]*)\)/);
  if (!m) {
    _probe.style.color = '';
    _probe.style.color = c;
    if (!_probe.isConnected) document.body.appendChild(_probe);
    m = getComputedStyle(_probe).color.match(/rgba?\(([^)]*)\)/);
    if (!m) return null;
  }
  const p = m[1].split(/[\s,\/]+/).filter(s => s.length).map(Number);
  return [p[0], p[1], p[2], p.length > 3 ? p[3] : 1];
}
function lum(c) {
  const f = v => { v /= 255; return v <= 0.04045 ? v / 12.92 : Math.pow((v + 0.055) / 1.055, 2.4); };
  return 0.2126 * f(c[0]) + 0.7152 * f(c[1]) + 0.0722 * f(c[2]);
}
function ratio(a, b) {
  const x = lum(a), y = lum(b);
  return (Math.max(x, y) + 0.05) / (Math.min(x, y) + 0.05);
}
function over(top, base) {
  const a = top[3];
  return [top[0] * a + base[0] * (1 - a), top[1] * a + base[1] * (1 - a),
          top[2] * a + base[2] * (1 - a), 1];
}
function up(el) {
  if (el.assignedSlot) return el.assignedSlot;
  if (el.parentElement) return el.parentElement;
  const r = el.getRootNode && el.getRootNode();
  return r && r.host ? r.host : null;
}
function background(el) {
  const layers = [];
  for (let e = el; e; e = up(e)) {
    const c = rgba(getComputedStyle(e).backgroundColor);
    if (c && c[3] > 0) { layers.push(c); if (c[3] >= 1) break; }
  }
  let base = rgba(getComputedStyle(document.documentElement).backgroundColor);
  if (!base || base[3] < 1) base = [255, 255, 255, 1];
  for (let i = layers.length - 1; i >= 0; i--) base = over(layers[i], base);
  return base;
}
function opacity(el) {
  let o = 1;
  for (let e = el; e; e = up(e)) o *= Number(getComputedStyle(e).opacity);
  return o;
}
function* walk(root) {
  const stack = [root];
  while (stack.length) {
    const n = stack.pop();
    if (n.nodeType === 1) {
      yield n;
      if (n.shadowRoot) stack.push(n.shadowRoot);
    }
    for (let i = n.childNodes.length - 1; i >= 0; i--) {
      if (n.childNodes[i].nodeType === 1) stack.push(n.childNodes[i]);
    }
  }
}
function ownText(el) {
  let t = '';
  for (const c of el.childNodes) if (c.nodeType === 3) t += c.textContent;
  if (el.tagName === 'INPUT' && !['checkbox', 'radio', 'hidden'].includes(el.type)) t += el.value || '';
  if (el.tagName === 'SELECT') t += (el.selectedOptions[0] || {}).text || '';
  return t.trim();
}
function visible(el) {
  const r = el.getBoundingClientRect();
  if (r.width < 1 || r.height < 1) return false;
  const s = getComputedStyle(el);
  if (s.visibility === 'hidden' || s.display === 'none') return false;
  for (let e = el; e; e = up(e)) {
    const st = getComputedStyle(e);
    if (st.display === 'none' || Number(st.opacity) === 0) return false;
  }
  return true;
}
"""

JS_CONTRAST = "() => {" + _COMMON + r"""
  const items = [];
  for (const el of walk(document)) {
    if (['SCRIPT', 'STYLE', 'OPTION', 'TITLE', 'NOSCRIPT'].includes(el.tagName)) continue;
    const text = ownText(el);
    if (!text || !visible(el)) continue;
    const bg = background(el);
    let fg = rgba(getComputedStyle(el).color);
    const o = opacity(el) * fg[3];
    fg = over([fg[0], fg[1], fg[2], o], bg);
    const r = el.getBoundingClientRect();
    items.push({where: 'dom', text: text.slice(0, 60), tag: el.tagName,
                cls: (el.className && el.className.baseVal === undefined ? el.className : ''),
                ratio: ratio(fg, bg), fg: fg.slice(0, 3), bg: bg.slice(0, 3),
                x: r.x, y: r.y, w: r.width, h: r.height});
  }
  // text Bokeh draws on canvases: the configured colours against the figure's background
  for (const doc of (window.Bokeh ? Bokeh.documents : [])) {
    for (const m of doc._all_models.values()) {
      if (!('background_fill_color' in m && 'renderers' in m && 'toolbar' in m)) continue;
      const bg = rgba(m.border_fill_color) || [255, 255, 255, 1];
      const fbg = over(rgba(m.background_fill_color) || bg, bg);
      const check = (what, color, alpha, base) => {
        const c = rgba(color);
        if (!c) return;
        const a = (alpha === undefined || alpha === null ? 1 : (typeof alpha === 'object' ? alpha.value : alpha)) * c[3];
        const fg = over([c[0], c[1], c[2], a], base);
        items.push({where: 'canvas', text: what, figure: m.name || '', ratio: ratio(fg, base),
                    fg: fg.slice(0, 3), bg: base.slice(0, 3)});
      };
      if (m.title && m.title.text) check('title ' + m.title.text.slice(0, 40), m.title.text_color, m.title.text_alpha, bg);
      for (const side of ['left', 'right', 'above', 'below', 'center']) {
        for (const obj of (m[side] || [])) {
          if ('major_label_text_color' in obj && obj.visible) {
            check('axis labels', obj.major_label_text_color, obj.major_label_text_alpha, bg);
            if (obj.axis_label) check('axis title', obj.axis_label_text_color, obj.axis_label_text_alpha, bg);
          }
          if ('label_text_color' in obj && 'items' in obj && obj.visible && obj.items.length) {
            check('legend', obj.label_text_color, obj.label_text_alpha, over(rgba(obj.background_fill_color) || fbg, fbg));
          }
        }
      }
      for (const r of m.renderers) {
        const g = r.glyph;
        if (!g || !('text_color' in g) || !r.visible) continue;
        const src = r.data_source;
        let n = 0;
        if (src && src.data) {
          const col = (g.text && g.text.field) ? src.data[g.text.field] : null;
          n = col ? Array.from(col).filter(s => s && String(s).trim()).length : 0;
        }
        if (!n) continue;
        const alpha = g.text_alpha && g.text_alpha.field ? Math.max(...Array.from(src.data[g.text_alpha.field] || [1])) : g.text_alpha;
        check('canvas text ' + (r.name || (g.text && g.text.field) || ''), g.text_color, alpha, fbg);
      }
    }
  }
  return items;
}"""
"""Every visible text item: ``{where, text, ratio, fg, bg, ...}`` (``where`` dom or canvas)."""

JS_LAYOUT = "() => {" + _COMMON + r"""
  const vw = document.documentElement.clientWidth;
  const cut = [];
  for (const el of walk(document)) {
    if (!ownText(el) || !visible(el)) continue;
    const r = el.getBoundingClientRect();
    if (r.right > vw + 1 || r.left < -1) cut.push({text: ownText(el).slice(0, 60), left: r.left, right: r.right});
    // text clipped inside its own box (overflow hidden, content wider than the box)
    const s = getComputedStyle(el);
    if ((s.overflowX === 'hidden' || s.overflow === 'hidden' || s.textOverflow === 'ellipsis') &&
        el.scrollWidth > el.clientWidth + 2 && el.tagName !== 'INPUT' && el.tagName !== 'SELECT') {
      cut.push({text: ownText(el).slice(0, 60), clipped: [el.scrollWidth, el.clientWidth]});
    }
  }
  const polar = document.querySelector('.pg-polar');
  const pr = polar ? polar.getBoundingClientRect() : null;
  return {scroll_width: document.documentElement.scrollWidth, client_width: vw,
          body_scroll_width: document.body.scrollWidth, cut: cut,
          polar_width: pr ? pr.width : 0, polar_height: pr ? pr.height : 0};
}"""
"""Horizontal overflow and text cut off at the current viewport size."""

JS_LIGHT_AREAS = "() => {" + _COMMON + r"""
  const big = [];
  for (const el of walk(document)) {
    if (!visible(el)) continue;
    const c = rgba(getComputedStyle(el).backgroundColor);
    if (!c || c[3] === 0) continue;
    const r = el.getBoundingClientRect();
    const area = r.width * r.height;
    const L = lum(over(c, background(up(el) || document.documentElement)));
    if (area > 2000 && L > 0.05) big.push({tag: el.tagName, cls: String(el.className).slice(0, 60), L: L, area: area});
  }
  for (const doc of (window.Bokeh ? Bokeh.documents : [])) {
    for (const m of doc._all_models.values()) {
      if ('background_fill_color' in m && 'renderers' in m && 'toolbar' in m) {
        for (const k of ['background_fill_color', 'border_fill_color']) {
          const c = rgba(m[k]);
          if (c && lum(c) > 0.05) big.push({tag: 'figure ' + (m.name || ''), cls: k, L: lum(c), area: -1});
        }
      }
    }
  }
  return big;
}"""
"""Elements larger than 2000 px² with a background brighter than relative luminance 0.05."""


def worst(items: Iterable[dict[str, Any]], n: int = 5) -> list[dict[str, Any]]:
    """The ``n`` items of lowest contrast, for messages."""
    return sorted(items, key=lambda d: d["ratio"])[:n]


def summary(items: list[dict[str, Any]]) -> tuple[float, int]:
    """``(minimum ratio, number of items)``."""
    return (min((d["ratio"] for d in items), default=float("inf")), len(items))
