"""Saving a report figure together with the facts a reader's eye checks:
whether any text (title, label, tick, legend) is cut off by the figure's
edge, and the smallest legend font in pixels of the PNG. Both are written
into the PNG's own text chunks, where tests/python/test_report.py reads them
and scales the legend size by the width the browser shows the image at.

Every experiment script saves its figures with `save(fig, path, dpi)`.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from matplotlib.legend import Legend
from matplotlib.text import Text

# PNG text chunk keys (tests/python/test_report.py reads them).
CUT_OFF = "actuator-fmus:text-cut-off"
LEGEND_PX = "actuator-fmus:min-legend-font-px"
TOLERANCE_PX = 0.5  # antialiasing: a glyph touching the edge is not cut off


def _drawn_texts(fig):
    """Every non-empty visible Text artist the figure draws: tick labels only
    for ticks inside the view interval (matplotlib keeps, and skips drawing,
    labels of ticks outside it)."""
    undrawn = set()
    for ax in fig.axes:
        for axis in (ax.xaxis, ax.yaxis):
            if not (ax.axison and axis.get_visible()):  # ax.axis("off"): no ticks, no axis label
                undrawn.update(id(t) for t in axis.findobj(Text))
                continue
            lo, hi = sorted(axis.get_view_interval())
            eps = 1e-9 * max(abs(hi - lo), 1e-300)
            for tick in axis.get_major_ticks() + axis.get_minor_ticks():
                loc = tick.get_loc()
                if loc is None or not lo - eps <= loc <= hi + eps:
                    undrawn.update({id(tick.label1), id(tick.label2)})
    return [t for t in fig.findobj(Text, include_self=False)
            if t.get_visible() and t.get_text().strip() and id(t) not in undrawn]


def check(fig, dpi: float) -> dict:
    """{"cut_off": [(text, [x0, y0, x1, y1])...], "min_legend_px": float | None} at `dpi`."""
    fig.set_dpi(dpi)
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    width, height = fig.bbox.width, fig.bbox.height
    cut = []
    for t in _drawn_texts(fig):
        b = t.get_window_extent(renderer)
        if b.x0 < -TOLERANCE_PX or b.y0 < -TOLERANCE_PX or b.x1 > width + TOLERANCE_PX or b.y1 > height + TOLERANCE_PX:
            cut.append((t.get_text(), [round(float(v), 1) for v in (b.x0, b.y0, b.x1, b.y1)]))
    sizes = [t.get_fontsize() * dpi / 72.0 for leg in fig.findobj(Legend) for t in leg.get_texts()
             if t.get_visible() and t.get_text().strip()]
    return {"cut_off": cut, "min_legend_px": min(sizes) if sizes else None, "width_px": width}


def save(fig, path: Path | str, dpi: float) -> dict:
    """fig.savefig(path, dpi=dpi) with the check's result in the PNG's text chunks."""
    result = check(fig, dpi)
    legend = "" if result["min_legend_px"] is None else f"{result['min_legend_px']:.3f}"
    fig.savefig(path, dpi=dpi, metadata={CUT_OFF: json.dumps(result["cut_off"]), LEGEND_PX: legend})
    for text, box in result["cut_off"]:
        print(f"warning: {Path(path).name}: text {text!r} is cut off by the figure's edge (box {box} px in "
              f"{fig.bbox.width:.0f} x {fig.bbox.height:.0f})", file=sys.stderr)
    return result
