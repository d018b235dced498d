#!/usr/bin/env python3
"""What a frame's PNG encoding costs, by PNG filter and zlib level.

Reads PNG frames (default: one frame of the default scene, rendered here by sph-render),
applies the PNG row filters "none", "sub" and "up" to their RGB rows as libpng does
(filter type byte first), deflates each with zlib (Python's zlib module: the same libz
that libpng links) at levels 1, 3 and 6, and prints the size and the best of five times of
each. write_png's choice (src/render/png_io.hpp: "up" at level 1) comes from this table.

Usage: bench/png-cost.py [--build DIR] [FRAME.png ...]
  --build DIR  the build whose src/app/sph-render renders the default frame (default build/)
Needs python3-numpy and python3-pil (or matplotlib's PIL).
"""

import argparse
import os
import subprocess
import sys
import tempfile
import time
import zlib

import numpy as np
from PIL import Image

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def filtered(rows, name):
    """The filtered scanlines of an (h, 3w) int16 array, each with its filter byte."""
    h, width = rows.shape
    if name == "none":
        d, code = rows, 0
    elif name == "sub":
        d, code = (rows - np.hstack([np.zeros((h, 3), np.int16), rows[:, :-3]])) % 256, 1
    else:  # up
        d, code = (rows - np.vstack([np.zeros((1, width), np.int16), rows[:-1]])) % 256, 2
    return np.hstack([np.full((h, 1), code, np.int16), d]).astype(np.uint8).tobytes()


def default_frame(build, work):
    render = os.path.join(build, "src", "app", "sph-render")
    out = os.path.join(work, "run")
    subprocess.run([render, os.path.join(ROOT, "assets", "scenes", "taylor_green.toml"),
                    "--out", out, "--t-end", "1", "--no-plot", "--quiet"], check=True)
    frames = sorted(os.listdir(os.path.join(out, "frames")))
    return os.path.join(out, "frames", frames[-1])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", default=os.path.join(ROOT, "build"))
    parser.add_argument("frames", nargs="*")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as work:
        frames = args.frames or [default_frame(args.build, work)]
        print("%-24s %-5s %5s %9s %9s" % ("frame", "filter", "level", "KiB", "ms"))
        for path in frames:
            rgb = np.asarray(Image.open(path).convert("RGB")).astype(np.int16)
            rows = rgb.reshape(rgb.shape[0], -1)
            for name in ("none", "sub", "up"):
                raw = filtered(rows, name)
                for level in (1, 3, 6):
                    best = float("inf")
                    for _ in range(5):
                        start = time.perf_counter()
                        packed = zlib.compress(raw, level)
                        best = min(best, time.perf_counter() - start)
                    print("%-24s %-5s %5d %9.0f %9.2f" % (os.path.basename(path)[-24:], name, level,
                                                          len(packed) / 1024, best * 1e3))
    return 0


if __name__ == "__main__":
    sys.exit(main())
