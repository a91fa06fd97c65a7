#!/usr/bin/env python3
"""fontTools cu2qu on whole glyphs of a font: stored TrueType points, time, the quadratics.

Usage: python3 examples/cu2qu_font.py FONT [OUT_JSON] [CHARS]

For every glyph of CHARS (default A-Z a-z 0-9; ALL: every glyph of the font) of FONT (OTF/TTF, read with fontTools) and every
tolerance of TOLERANCES (font units), each cubic segment goes through
fontTools.cu2qu.curve_to_quadratic(curve, tolerance) -- what fontmake does per segment -- and the
stored points are counted as TrueType stores them: per contour, every on-curve point of the
source (kept) plus every off-curve point cu2qu makes (its implied on-curve points are free).
Quadratic source segments count their own points. The time is that of the cu2qu calls alone
(best of 5). The splines go to OUT_JSON for `cargo run --release --example font_compare`.
"""
import json
import sys
import time

from fontTools.cu2qu import curve_to_quadratic
import fontTools.cu2qu.cu2qu as cu2qu_mod
from fontTools.pens.recordingPen import RecordingPen
from fontTools.ttLib import TTFont

TOLERANCES = [1.0, 0.1, 0.01]
CHARS = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789"


def contours_of(font, chars):
    gs = font.getGlyphSet()
    cmap = font.getBestCmap()
    out = []
    names = font.getGlyphOrder() if chars == "ALL" else [cmap[ord(ch)] for ch in chars]
    for name in names:
        pen = RecordingPen()
        gs[name].draw(pen)
        contour = []
        start = at = None
        for op, args in pen.value:
            if op == "moveTo":
                contour = []
                start = at = args[0]
            elif op == "lineTo":
                contour.append(("L", [at, args[0]]))
                at = args[0]
            elif op == "curveTo":
                contour.append(("C", [at, *args]))
                at = args[-1]
            elif op == "qCurveTo":
                contour.append(("Q", [at, *args]))
                at = args[-1]
            elif op in ("closePath", "endPath"):
                if at != start:
                    contour.append(("L", [at, start]))
                out.append((name, contour))
    return out


def main():
    path = sys.argv[1]
    out_path = sys.argv[2] if len(sys.argv) > 2 else "target/cu2qu_font.json"
    chars = sys.argv[3] if len(sys.argv) > 3 else CHARS
    font = TTFont(path)
    contours = contours_of(font, chars)
    cubics = [seg[1] for _, c in contours for seg in c if seg[0] == "C"]
    print(f"cu2qu compiled: {getattr(cu2qu_mod, 'COMPILED', 'unknown')}; {len(contours)} contours, {len(cubics)} cubic segments")
    result = {"contours": len(contours), "cubics": len(cubics)}
    for tol in TOLERANCES:
        best = float("inf")
        for _ in range(5):
            t = time.perf_counter()
            quads = [curve_to_quadratic(c, tol) for c in cubics]
            best = min(best, time.perf_counter() - t)
        stored = 0
        k = 0
        for _, c in contours:
            for kind, pts in c:
                if kind == "C":
                    stored += len(quads[k]) - 1
                    k += 1
                else:
                    stored += len(pts) - 1
        print(f"tol {tol:g}: {stored} stored points, {best / len(cubics) * 1e6:.2f} us per cubic segment")
        result[repr(tol)] = {"stored": stored, "us_per_segment": best / len(cubics) * 1e6,
                             "seconds": best}
    with open(out_path, "w") as f:
        json.dump(result, f)


if __name__ == "__main__":
    main()
