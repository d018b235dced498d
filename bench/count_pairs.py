#!/usr/bin/env python3
"""Neighbours inside the kernel's support in a particle dump: what a pair sweep computes.

Reads an sph-render particle dump (particles/particles_NNNNNN.csv: x, y first) of a run in
the periodic unit box and counts, with scipy's periodic k-d tree, the pairs closer than 2h:
the pair interactions a sweep evaluates once each (docs/performance/notes.md turns the
sweeps' times into pair interactions per second with it). Pairs at exactly 2h add zero and
are not counted.

Usage: bench/count_pairs.py DUMP.csv H [--box LX LY]
"""
import argparse

import numpy as np
from scipy.spatial import cKDTree


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dump")
    ap.add_argument("h", type=float, help="smoothing length (run.json's scene)")
    ap.add_argument("--box", type=float, nargs=2, default=[1.0, 1.0])
    args = ap.parse_args()
    xy = np.loadtxt(args.dump, delimiter=",", skiprows=1, usecols=(0, 1), ndmin=2)
    tree = cKDTree(xy, boxsize=args.box)
    ordered = tree.count_neighbors(tree, 2.0 * args.h * (1.0 - 1e-9)) - len(xy)  # self excluded
    print("%s: %d particles, %.2f neighbours inside 2h, %.2f pairs per particle (each once)"
          % (args.dump, len(xy), ordered / len(xy), ordered / 2.0 / len(xy)))


if __name__ == "__main__":
    main()
