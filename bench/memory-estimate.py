#!/usr/bin/env python3
"""The memory check's estimate against the peak memory of real runs.

Runs sph-render (--steps 2) on every shipped scene and on taylor_green.toml at about 1 M
and 4 M particles (a smaller particles.spacing), each with and without --vtk-every 1, the
large ones also with --no-render, and prints for each run the estimate of the check that
refuses scenes too large for the machine (build/bench/sph_memory_estimate, the same code
as sph-render's: src/app/resources.cpp), the peak RSS run.json reports
(peak_resident_bytes), and their ratio. The estimate is meant to stay within 20 % of the
peak. The 4 M runs take a minute or two and about 2.5 GB.

Usage: bench/memory-estimate.py [--build DIR] [--quick] [--markdown] [--csv FILE]
  --build DIR  the build with src/app/sph-render and bench/sph_memory_estimate (default
               build/; configure with -DSPH_BUILD_BENCH=ON)
  --quick      the shipped scenes only
  --markdown   print the table as Markdown (docs/PERFORMANCE.md, "Memory")
  --csv FILE   also write the table as CSV
Exit status 1 when a run fails, or when an estimate is off by more than 20 %.
"""

import argparse
import csv
import os
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
from sphpy import (SCENES, cpu_model, read_summary, run_sph_render,  # noqa: E402
                   sph_render_command, sph_render_path)

LARGE = [("1M", "0.001075"), ("4M", "0.000537")]  # hex lattice: 1.155 / spacing^2 particles
TOLERANCE = 0.2
FIELDS = ["case", "particles", "render", "vtk", "estimate_bytes", "peak_bytes", "ratio"]


def cases(quick):
    """(label, scene, --set overrides, render, vtk) of every run."""
    out = []
    for scene in sorted(SCENES.glob("*.toml")):
        for vtk in (False, True):
            out.append((scene.stem, scene, [], True, vtk))
    if not quick:
        for label, spacing in LARGE:
            for render in (True, False):
                for vtk in (False, True):
                    out.append(("taylor_green " + label, SCENES / "taylor_green_plain.toml",
                                ["particles.spacing=" + spacing], render, vtk))
    return out


def estimate(tool, scene, sets, render, vtk):
    cmd = [tool, str(scene)]
    for s in sets:
        cmd += ["--set", s]
    if not render:
        cmd.append("--no-render")
    if vtk:
        cmd.append("--vtk")
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        sys.exit("memory-estimate: %s: exit %d\n%s" % (" ".join(cmd), proc.returncode, proc.stderr))
    return {k: int(v) for k, v in (line.split() for line in proc.stdout.splitlines())}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--markdown", action="store_true")
    ap.add_argument("--csv")
    args = ap.parse_args()
    binary = sph_render_path(args.build)
    tool = os.path.join(args.build, "bench", "sph_memory_estimate")
    for path in (binary, tool):
        if not os.access(path, os.X_OK):
            sys.exit("memory-estimate: no %s; build with -DSPH_BUILD_BENCH=ON first" % path)

    rows = []
    with tempfile.TemporaryDirectory(prefix="sph-memory-estimate.") as work:
        for label, scene, sets, render, vtk in cases(args.quick):
            out = os.path.join(work, "run")
            shutil.rmtree(out, ignore_errors=True)
            extra = ["--vtk-every", "1"] if vtk else []
            run_sph_render(sph_render_command(binary, scene, out, sets=sets, steps=2,
                                              render=render, extra=extra))
            peak = int(read_summary(out)["peak_resident_bytes"])
            est = estimate(tool, scene, sets, render, vtk)["peak"]
            rows.append({"case": label, "particles": read_summary(out)["particles"],
                         "render": "yes" if render else "no", "vtk": "yes" if vtk else "no",
                         "estimate_bytes": est, "peak_bytes": peak,
                         "ratio": "%.3f" % (est / peak)})
            if not args.markdown:
                r = rows[-1]
                print("%-20s %9d %6s %4s %10.1f %10.1f %6s" %
                      (r["case"], r["particles"], r["render"], r["vtk"], est / 1e6, peak / 1e6,
                       r["ratio"]), flush=True)

    if args.markdown:
        print("%s, %d CPUs; `bench/memory-estimate.py%s`, each run `--steps 2`.\n" %
              (cpu_model(), os.cpu_count(), " --quick" if args.quick else ""))
        print("| case | particles | frames | VTK | estimate | peak RSS | estimate / peak |")
        print("|---|---|---|---|---|---|---|")
        for r in rows:
            print("| %s | %d | %s | %s | %.0f MB | %.0f MB | %s |" %
                  (r["case"], r["particles"], r["render"], r["vtk"], r["estimate_bytes"] / 1e6,
                   r["peak_bytes"] / 1e6, r["ratio"]))
    if args.csv:
        with open(args.csv, "w", newline="") as f:
            f.write("# bench/memory-estimate.py; %s; %d CPUs\n" % (cpu_model(), os.cpu_count()))
            writer = csv.DictWriter(f, fieldnames=FIELDS)
            writer.writeheader()
            writer.writerows(rows)
    off = [r for r in rows if abs(float(r["ratio"]) - 1.0) > TOLERANCE]
    for r in off:
        print("memory-estimate: %s (frames %s, VTK %s): estimate / peak = %s, off by more than "
              "%d %%" % (r["case"], r["render"], r["vtk"], r["ratio"], TOLERANCE * 100),
              file=sys.stderr)
    return 1 if off else 0


if __name__ == "__main__":
    sys.exit(main())
