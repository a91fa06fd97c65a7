#!/usr/bin/env python3
"""fontTools cu2qu (compiled) on every cubic of a font, CPU time per cubic segment.

Usage: python3 examples/cu2qu_cpu.py FONT [REPS] [TOL]

The cubic segments of every glyph (read as examples/cu2qu_font.py reads them) go through
curve_to_quadratic(curve, TOL) REPS times (default 20, TOL 1 font unit); prints the mean process
CPU time per segment (time.process_time: waiting on a loaded machine does not count), to set
beside `examples/prof_font`'s CPU time for `font-quadratic` segment mode.
"""
import importlib.util
import os
import sys
import time

from fontTools.cu2qu import curve_to_quadratic
from fontTools.ttLib import TTFont

here = os.path.dirname(os.path.abspath(__file__))
spec = importlib.util.spec_from_file_location("cu2qu_font", os.path.join(here, "cu2qu_font.py"))
cu2qu_font = importlib.util.module_from_spec(spec)
spec.loader.exec_module(cu2qu_font)

font = TTFont(sys.argv[1])
reps = int(sys.argv[2]) if len(sys.argv) > 2 else 20
tol = float(sys.argv[3]) if len(sys.argv) > 3 else 1.0
contours = cu2qu_font.contours_of(font, "ALL")
cubics = [seg[1] for _, c in contours for seg in c if seg[0] == "C"]
t = time.process_time()
for _ in range(reps):
    quads = [curve_to_quadratic(c, tol) for c in cubics]
cpu = time.process_time() - t
print(f"T = {tol:g}: {len(cubics)} cubics, {cpu / (reps * len(cubics)) * 1e6:.2f} us of CPU time per cubic (mean of {reps})")
