#!/usr/bin/env python3
"""End-to-end speed of sph-render on the default scene.

Runs `sph-render --no-render` on assets/scenes/taylor_green_plain.toml (summation density,
isothermal EOS, no viscosity, leapfrog, diagnostics.csv row at every step) for each
particle count and thread count, each in its own process, and reads from its run.json the
time-step loop's particle-steps per second (neighbour search, reordering, density, forces,
integration and diagnostics; start-up and the first and last particle dumps excluded) and
the process's peak resident memory. Each case is run --repeat times, in rounds over all the
cases: the fastest run gives the speed figure (a load spike on a shared machine only ever
slows a run down), the median is printed beside it, and the peak memory is the largest of
the runs.

Usage: bench/end_to_end.py [--build DIR] [--out FILE.csv] [--particles 10000,40000,...]
                           [--threads 1,2] [--repeat N] [--work W] [--quick]
  --particles  nominal counts N: the lattice spacing is 1/sqrt(N) (hex lattice: about
               1.155 N particles; the CSV holds the actual count)
  --work W     particle-steps per run (default 2e7): steps = clamp(W / N, 10, 2000)
  --quick      10000 and 40000 particles, work 2e6, one repeat (the test suite's check)
Prints one line per case and writes the CSV (default bench/results/end_to_end.csv).
"""

import argparse
import csv
import os
import shutil
import statistics
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
from sphpy import (SCENES, cpu_model, read_summary, run_sph_render,  # noqa: E402
                   sph_render_command, sph_render_path)
FIELDS = [
    "nominal_particles", "particles", "threads", "steps", "repeats",
    "best_particle_steps_per_second", "median_particle_steps_per_second",
    "best_ns_per_particle_step", "median_ns_per_particle_step",
    "peak_resident_bytes", "peak_bytes_per_particle", "wall_seconds_best", "pair_sweeps",
]


def parse_list(text):
    return [int(float(v)) for v in text.split(",") if v.strip()]


def run_case(render, scene, nominal, threads, steps, work_dir):
    spacing = 1.0 / round(nominal ** 0.5)
    out = os.path.join(work_dir, "run")
    shutil.rmtree(out, ignore_errors=True)
    cmd = sph_render_command(render, scene, out, sets=["particles.spacing=%.17g" % spacing],
                             steps=steps, threads=threads, force=False)
    try:
        run_sph_render(cmd)
    except RuntimeError as e:
        sys.exit("end_to_end: %s" % e)
    summary = read_summary(out)
    if summary.get("status") != "completed" or summary.get("steps") != steps:
        sys.exit("end_to_end: run did not complete %d steps: %s" % (steps, summary.get("status")))
    if summary.get("threads") != threads:
        sys.exit("end_to_end: asked for %d threads, the run used %s (at most one per 1024 "
                 "particles)" % (threads, summary.get("threads")))
    return summary, cmd


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--out", default=os.path.join(ROOT, "bench", "results", "end_to_end.csv"))
    ap.add_argument("--particles", default="10000,40000,160000,640000,1000000")
    ap.add_argument("--threads", default="1,2")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--work", type=float, default=2e7)
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args()
    if args.quick:
        args.particles, args.work, args.repeat = "10000,40000", 2e6, 1
    if args.repeat < 1:
        sys.exit("end_to_end: --repeat must be >= 1")

    render = str(sph_render_path(args.build))
    if not os.access(render, os.X_OK):
        sys.exit("end_to_end: no %s; build first (scripts/build.sh)" % render)
    scene = str(SCENES / "taylor_green_plain.toml")
    counts, thread_counts = parse_list(args.particles), parse_list(args.threads)
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)

    print("end_to_end: %s, %d CPUs; %s" % (cpu_model(), os.cpu_count(), render))
    print("%10s %8s %7s %6s %14s %14s %12s %10s" %
          ("N nominal", "N", "threads", "steps", "best Mps/s", "median Mps/s",
           "ns/p-step", "B/particle"))
    rows = []
    example = None
    started = time.time()
    load_at_start = " ".join("%.2f" % v for v in os.getloadavg())
    cases = [(nominal, int(min(2000, max(10, round(args.work / nominal)))), threads)
             for nominal in counts for threads in thread_counts]
    results = {case: [] for case in cases}
    with tempfile.TemporaryDirectory(prefix="sph-end-to-end.") as work_dir:
        # Round by round over all the cases, not one case's repeats in a row: a slow spell of
        # a shared machine then costs one run of several cases, not every run of one.
        for _ in range(args.repeat):
            for case in cases:
                nominal, steps, threads = case
                summary, cmd = run_case(render, scene, nominal, threads, steps, work_dir)
                example = example or cmd
                results[case].append(summary)
    for case in cases:
        nominal, steps, threads = case
        runs = results[case]
        rates = [r["particle_steps_per_second"] for r in runs]
        walls = [r["wall_seconds"] for r in runs]
        peak = max(int(r["peak_resident_bytes"]) for r in runs)
        particles = int(runs[0]["particles"])
        best, median = max(rates), statistics.median(rates)
        rows.append({
            "nominal_particles": nominal, "particles": particles, "threads": threads,
            "steps": steps, "repeats": args.repeat,
            "best_particle_steps_per_second": "%.6g" % best,
            "median_particle_steps_per_second": "%.6g" % median,
            "best_ns_per_particle_step": "%.6g" % (1e9 / best),
            "median_ns_per_particle_step": "%.6g" % (1e9 / median),
            "peak_resident_bytes": peak,
            "peak_bytes_per_particle": "%.6g" % (peak / particles),
            "wall_seconds_best": "%.6g" % min(walls),
            "pair_sweeps": runs[0].get("pair_sweeps", "unknown"),
        })
        print("%10d %8d %7d %6d %14.3f %14.3f %12.1f %10.0f" %
              (nominal, particles, threads, steps, best / 1e6, median / 1e6, 1e9 / best,
               peak / particles), flush=True)
    with open(args.out, "w", newline="") as f:
        f.write("# sph2d end-to-end benchmark (bench/end_to_end.py); %s; %d CPUs; %s UTC; load "
                "average at the start %s\n" %
                (cpu_model(), os.cpu_count(), time.strftime("%Y-%m-%d %H:%M:%S", time.gmtime()),
                 load_at_start))
        f.write("# one case: %s\n" % " ".join(os.path.relpath(c, ROOT) if c.startswith(ROOT)
                                               else c for c in example))
        writer = csv.DictWriter(f, fieldnames=FIELDS)
        writer.writeheader()
        writer.writerows(rows)
    print("end_to_end: %d cases in %.0f s; wrote %s" % (len(rows), time.time() - started, args.out))


if __name__ == "__main__":
    main()
