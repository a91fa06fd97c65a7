#!/usr/bin/env python3
"""fontTools cu2qu on the glyph segments: counts, timings and the quadratic splines.

Usage: python3 examples/cu2qu_compare.py [SEGMENTS_JSON] [OUT_JSON]

Defaults: ../shared/data/glyphs/segments.json and target/cu2qu_splines.json. For every tolerance
(font units) it converts each cubic segment with fontTools.cu2qu.curve_to_quadratic(curve,
max_err), reports the number of quadratic pieces and the time per segment (best of 5 runs over all
segments), and writes the splines (on/off-curve point lists as cu2qu returns them: p0, off-curve
points..., p3, with implied on-curve mid points) so that `cargo run --release --example
quad_compare` can measure their true Hausdorff error with Conica's checker.
"""
import json
import sys
import time

from fontTools.cu2qu import curve_to_quadratic
import fontTools.cu2qu.cu2qu as cu2qu_mod

TOLERANCES = [1.0, 0.1, 0.01]

def main():
    seg_path = sys.argv[1] if len(sys.argv) > 1 else "../shared/data/glyphs/segments.json"
    out_path = sys.argv[2] if len(sys.argv) > 2 else "target/cu2qu_splines.json"
    segs = json.load(open(seg_path))["segments"]
    curves = [[(s["p"][0], s["p"][1]), (s["p"][2], s["p"][3]), (s["p"][4], s["p"][5]), (s["p"][6], s["p"][7])] for s in segs]
    print(f"cu2qu compiled: {getattr(cu2qu_mod, 'COMPILED', 'unknown')}, {len(curves)} segments")
    out = {}
    for tol in TOLERANCES:
        best = float("inf")
        for _ in range(5):
            t = time.perf_counter()
            res = [curve_to_quadratic(c, tol) for c in curves]
            best = min(best, time.perf_counter() - t)
        count = sum(len(r) - 2 for r in res)
        print(f"tol {tol:g}: {count} quadratics, {best / len(curves) * 1e6:.2f} us/segment")
        out[repr(tol)] = {"us_per_segment": best / len(curves) * 1e6,
                          "splines": [[list(p) for p in r] for r in res]}
    with open(out_path, "w") as f:
        json.dump(out, f)

if __name__ == "__main__":
    main()
