#!/usr/bin/env python3
"""docs/PERFORMANCE.md and its charts from the benchmark CSVs.

Reads bench/end_to_end.py's CSV and, when given, sph_bench's Google Benchmark CSV and
bench/peer_lammps.py's (sph2d and LAMMPS side by side); writes two charts (ns per
particle-step against N; thread scaling) and the document, whose every number is read from
those CSVs. The hand-written part is docs/performance/notes.md,
included at the end.

Usage: bench/performance_report.py --end-to-end FILE.csv [--parts FILE.csv]
                                   [--peer FILE.csv] [--out-dir docs] [--command TEXT]
       bench/performance_report.py --notes-only [--out-dir docs]
  --notes-only  replace only the notes at the end of OUT_DIR/PERFORMANCE.md with
                docs/performance/notes.md, leaving the generated part (its machine, date,
                commit and every measured figure) as the benchmark run wrote it
"""

import argparse
import csv
import io
import os
import platform
import shutil
import statistics
import subprocess
import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
from sphpy import read_csv  # noqa: E402

# The performance targets. Against LAMMPS only a ratio measured in the same command counts
# (bench/peer_lammps.py), never a figure from elsewhere.
TARGET_2T, TARGET_1T = 10e6, 5e6
RATIO_LIMIT, BYTES_LIMIT, SCALING_TARGET, PEER_TARGET = 1.3, 200.0, 1.8, 2.0
PEER_CASES = {
    "default": "taylor_green_plain.toml, spacing 0.0025 (hex, h/dx 1.5, summation, isothermal), "
               "diagnostics every 20 steps (LAMMPS's thermo interval)",
    "matched": "matched: square lattice, h/dx 1.3 (2h = 2.6 dx), continuity density, Tait, "
               "diagnostics every 20 steps",
}


def read_parts(path):
    """sph_bench --benchmark_out_format=csv: skips the context lines before the header."""
    with open(path) as f:
        lines = f.read().splitlines()
    start = next(i for i, ln in enumerate(lines) if ln.startswith("name,"))
    return list(csv.DictReader(io.StringIO("\n".join(lines[start:]))))


def fmt(v, digits=3):
    return "%.*g" % (digits, v)


def finish(fig, ax, ylabel, title, path):
    """The charts' common frame: N on a log axis, labels, grid, legend; saved and closed."""
    ax.set_xscale("log")
    ax.set_xlabel("particles N")
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def machine():
    model, mem, flags = "unknown CPU", 0.0, ""
    try:
        with open("/proc/cpuinfo") as f:
            text = f.read()
        model = next((ln.split(":", 1)[1].strip() for ln in text.splitlines()
                      if ln.startswith("model name")), model)
        simd = [x for x in ("avx512f", "avx2", "sse4_2") if " %s " % x in text]
        flags = ", widest SIMD: %s" % simd[0] if simd else ""
        with open("/proc/meminfo") as f:
            mem = int(f.readline().split()[1]) / 2 ** 20
    except OSError:
        pass
    gcc = subprocess.run(["g++", "--version"], stdout=subprocess.PIPE, text=True).stdout
    gcc = gcc.splitlines()[0] if gcc else "g++ unknown"
    return "%s, %d CPUs, %.0f GiB%s; %s; Linux %s" % (model, os.cpu_count(), mem, flags, gcc,
                                                      platform.release())


def commit():
    r = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"],
                       stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    return r.stdout.strip() or "unknown"


NOTES_HEADING = "## Notes (hand-written; `docs/performance/notes.md`)"


def replace_notes(out_dir):
    """The --notes-only mode: the generated part kept, the notes taken from the tree."""
    path = os.path.join(out_dir, "PERFORMANCE.md")
    if not os.path.isfile(path):
        sys.exit("performance_report: no %s to replace the notes of (run bench/performance.sh "
                 "first)" % path)
    with open(path) as f:
        text = f.read()
    cut = text.find(NOTES_HEADING)
    if cut < 0:
        sys.exit("performance_report: %s has no '%s' to replace" % (path, NOTES_HEADING))
    with open(os.path.join(ROOT, "docs", "performance", "notes.md")) as f:
        notes = f.read().rstrip()
    with open(path, "w") as f:
        f.write(text[:cut] + notes + "\n")
    print("performance_report: replaced the notes of %s" % path)


def main():
    if "--notes-only" in sys.argv[1:]:
        ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
        ap.add_argument("--notes-only", action="store_true")
        ap.add_argument("--out-dir", default=os.path.join(ROOT, "docs"))
        replace_notes(ap.parse_args().out_dir)
        return
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--end-to-end", required=True)
    ap.add_argument("--parts")
    ap.add_argument("--peer")
    ap.add_argument("--out-dir", default=os.path.join(ROOT, "docs"))
    ap.add_argument("--command", default="bench/performance.sh")
    args = ap.parse_args()

    rows, comments = read_csv(args.end_to_end, with_comments=True)
    for r in rows:
        for k in ("nominal_particles", "particles", "threads", "steps", "repeats",
                  "peak_resident_bytes"):
            r[k] = int(r[k])
        for k in ("best_particle_steps_per_second", "median_particle_steps_per_second",
                  "best_ns_per_particle_step", "median_ns_per_particle_step",
                  "peak_bytes_per_particle"):
            r[k] = float(r[k])
    peer_rows, peer_comments = [], []
    if args.peer:
        peer_rows, peer_comments = read_csv(args.peer, with_comments=True)
        for r in peer_rows:
            for k in ("threads", "particles", "steps", "runs"):
                r[k] = int(r[k])
            for k in ("best_particle_steps_per_second", "median_particle_steps_per_second"):
                r[k] = float(r[k])
    peer_by = {(r["case"], r["threads"]): r for r in peer_rows}
    peer_ratios = [(case, t, peer_by[(case, t)]["best_particle_steps_per_second"] /
                    peer_by[("lammps", t)]["best_particle_steps_per_second"])
                   for t in sorted({r["threads"] for r in peer_rows})
                   for case in PEER_CASES if (case, t) in peer_by and ("lammps", t) in peer_by]

    def round_ratio(case, t):
        """The median over the rounds of sph2d's figure over LAMMPS's of the same round."""
        mine = [float(v) for v in peer_by[(case, t)]["particle_steps_per_second_by_round"].split()]
        peer = [float(v) for v in peer_by[("lammps", t)]["particle_steps_per_second_by_round"].split()]
        return statistics.median(a / b for a, b in zip(mine, peer))
    if peer_ratios:
        peer_sentence = ("The ratios over LAMMPS are measured side by side by the same command "
                         "on the same machine (\"Side by side with LAMMPS\" below).")
    elif args.peer:
        peer_sentence = ("LAMMPS was not run (%s): no ratio against it." %
                         "; ".join(c for c in peer_comments if c.startswith("LAMMPS not run"))
                         .replace("LAMMPS not run: ", ""))
    else:
        peer_sentence = ("LAMMPS was not run by this command (`bench/performance.sh` runs it "
                         "in full mode): no ratio against it.")
    figdir = os.path.join(args.out_dir, "performance")
    os.makedirs(figdir, exist_ok=True)
    shutil.copyfile(args.end_to_end, os.path.join(figdir, "end_to_end.csv"))
    if args.parts:
        shutil.copyfile(args.parts, os.path.join(figdir, "sph_bench.csv"))
    if args.peer:
        shutil.copyfile(args.peer, os.path.join(figdir, "peer_lammps.csv"))

    threads = sorted({r["threads"] for r in rows})
    by = {(r["nominal_particles"], r["threads"]): r for r in rows}
    counts = sorted({r["nominal_particles"] for r in rows})

    # Chart 1: ns per particle-step against N.
    fig, ax = plt.subplots(figsize=(7, 4.2))
    for t in threads:
        sel = [by[(n, t)] for n in counts if (n, t) in by]
        ax.plot([r["particles"] for r in sel], [r["best_ns_per_particle_step"] for r in sel],
                "o-", label="%d thread%s (fastest of %d)" % (t, "s" if t > 1 else "",
                                                              sel[0]["repeats"]))
        ax.plot([r["particles"] for r in sel], [r["median_ns_per_particle_step"] for r in sel],
                "x", color=ax.lines[-1].get_color(), alpha=0.6,
                label="%d thread%s, median" % (t, "s" if t > 1 else ""))
    for r in peer_rows:
        if r["program"] != "LAMMPS":
            continue
        rate = r["best_particle_steps_per_second"]
        ax.axhline(1e9 / rate, ls=":", color="grey")
        # At the right end, above the line: the curves fall with N, so they are lowest there.
        ax.text(max(x["particles"] for x in rows), 1e9 / rate,
                "LAMMPS SPH, %d rank%s, 160k, same command " % (r["threads"], "s" * (r["threads"] > 1)),
                ha="right", va="bottom", fontsize=7, color="grey")
    ax.set_ylim(bottom=0)
    finish(fig, ax, "ns per particle-step (lower is better)",
           "sph-render end to end, taylor_green_plain.toml, rendering off",
           os.path.join(figdir, "ns_per_particle_step.png"))

    # Chart 2: thread scaling.
    fig, ax = plt.subplots(figsize=(7, 3.6))
    if len(threads) > 1:
        base = threads[0]
        for t in threads[1:]:
            ns = [n for n in counts if (n, t) in by and (n, base) in by]
            ax.plot([by[(n, t)]["particles"] for n in ns],
                    [by[(n, t)]["best_particle_steps_per_second"] /
                     by[(n, base)]["best_particle_steps_per_second"] for n in ns],
                    "o-", label="%d threads / %d" % (t, base))
        ax.axhline(SCALING_TARGET, ls="--", color="grey", label="target %.1fx" % SCALING_TARGET)
        ax.axhline(threads[-1], ls=":", color="grey", label="ideal %dx" % threads[-1])
    ax.set_ylim(0, max(threads) + 0.3)
    finish(fig, ax, "speed-up", "Thread scaling (fastest runs)",
           os.path.join(figdir, "thread_scaling.png"))

    # Targets, each read from the rows.
    def rate(n, t):
        return by[(n, t)]["best_particle_steps_per_second"] if (n, t) in by else None

    targets = []
    mid, small, large = 160000, 40000, 1000000
    for t, goal in ((2, TARGET_2T), (1, TARGET_1T)):
        v = rate(mid, t)
        if v is not None:
            targets.append(("160k particles, %d thread%s: particle-steps/s" % (t, "s" * (t > 1)),
                            ">= %s" % fmt(goal), fmt(v), v >= goal))
    for t in threads:
        if (small, t) in by and (large, t) in by:
            q = by[(large, t)]["best_ns_per_particle_step"] / by[(small, t)]["best_ns_per_particle_step"]
            targets.append(("ns/particle-step at 1M over 40k, %d thread%s" % (t, "s" * (t > 1)),
                            "<= %.1f" % RATIO_LIMIT, "%.2f" % q, q <= RATIO_LIMIT))
    large_rows = [r for r in rows if r["nominal_particles"] == large]
    if large_rows:
        b = max(r["peak_bytes_per_particle"] for r in large_rows)
        targets.append(("peak RSS per particle at 1M", "<= %.0f B" % BYTES_LIMIT, "%.0f B" % b,
                        b <= BYTES_LIMIT))
    if rate(mid, 1) and rate(mid, 2):
        s = rate(mid, 2) / rate(mid, 1)
        targets.append(("2 threads over 1 at 160k", ">= %.1f" % SCALING_TARGET, "%.2f" % s,
                        s >= SCALING_TARGET))
    for case, t, ratio in peer_ratios:
        targets.append(("over LAMMPS SPH side by side, %s, %d thread%s/rank%s" %
                        (case, t, "s" * (t > 1), "s" * (t > 1)), ">= %.0f" % PEER_TARGET,
                        "%.2f" % ratio, ratio >= PEER_TARGET))

    out = []
    w = out.append
    w("# Performance")
    w("")
    w("Generated by `%s` on %s UTC, commit %s. Every number below is read from the CSVs in "
      "[performance/](performance/) that the same command wrote; do not edit this file by hand "
      "(the notes at the end live in `docs/performance/notes.md`)." %
      (args.command, time.strftime("%Y-%m-%d %H:%M", time.gmtime()), commit()))
    w("")
    isa = sorted({r.get("pair_sweeps") or "unknown" for r in rows})
    w("Machine: %s. Portable release build (`scripts/build.sh`: -O3, baseline x86-64, with the "
      "pair sweeps' AVX2 or AVX-512 copy picked at run time where the CPU has it; these runs used: "
      "%s)." %
      (machine(), ", ".join(isa)))
    w("")
    for c in comments:
        w("- %s" % c.replace("|", "\\|"))
    w("")
    w("The case: `assets/scenes/taylor_green_plain.toml` (summation density, isothermal EOS, no "
      "viscosity, leapfrog, a diagnostics.csv row every step), lattice spacing 1/sqrt(N) on its "
      "hex lattice (so about 1.155 N particles), `--no-render`. Particle-steps per second are "
      "run.json's: the time-step loop, from the first step to the last (neighbour search, "
      "reordering, density, forces, integration, the divergence check, diagnostics); start-up "
      "and the first and last particle dumps are outside it. Peak memory is the process's peak "
      "RSS (getrusage), start-up, libraries and the dumps included.")
    w("")
    if targets:
        w("## Targets")
        w("")
        w("| target | goal | measured | met |")
        w("|---|---|---|---|")
        for name, goal, got, ok in targets:
            w("| %s | %s | %s | %s |" % (name, goal, got, "yes" if ok else "**no**"))
        w("")
    w(peer_sentence)
    w("")
    if peer_rows:
        w("## Side by side with LAMMPS")
        w("")
        w("`bench/peer_lammps.py`, run by the same command: sph2d and LAMMPS's SPH package "
          "(the peer's `run.sh` and `in.tgv2d`, `%s`: Lucy kernel, cutoff 2.6 dx, Tait, "
          "continuity density, 400 x 400 particles) on the inviscid Taylor-Green vortex, "
          "alternating rounds; the fastest run of each, its median beside it; the ratio is "
          "sph2d's fastest over LAMMPS's fastest at the same thread/rank count, and beside it "
          "the median over the rounds of the ratio within a round (robust to a load that "
          "drifts between rounds)." % "-var PAIR monaghan -var ALPHA 0.0")
        w("")
        for c in peer_comments:
            w("- %s" % c.replace("|", "\\|"))
        w("")
        w("| case | threads / ranks | sph2d particles | sph2d (fastest) | (median) | LAMMPS "
          "particles | LAMMPS (fastest) | (median) | ratio | ratio round by round (median) |")
        w("|---|---|---|---|---|---|---|---|---|---|")
        for case, t, ratio in peer_ratios:
            s2, lp = peer_by[(case, t)], peer_by[("lammps", t)]
            w("| %s | %d | %d | %s | %s | %d | %s | %s | %.2f | %.2f |" %
              (PEER_CASES[case], t, s2["particles"], fmt(s2["best_particle_steps_per_second"]),
               fmt(s2["median_particle_steps_per_second"]), lp["particles"],
               fmt(lp["best_particle_steps_per_second"]),
               fmt(lp["median_particle_steps_per_second"]), ratio, round_ratio(case, t)))
        w("")
        w("Particle-steps per second; %d steps, %d runs each. The commands (`/tmp/WORK` is the "
          "run's temporary folder):" % (peer_rows[0]["steps"], peer_rows[0]["runs"]))
        w("")
        for r in peer_rows:
            w("    %s" % r["command"])
        w("")
    w("## End to end")
    w("")
    w("![ns per particle-step against N](performance/ns_per_particle_step.png)")
    w("")
    w("![thread scaling](performance/thread_scaling.png)")
    w("")
    w("| N nominal | particles | threads | steps | runs | particle-steps/s (fastest) | (median) "
      "| ns/particle-step (fastest) | peak RSS | bytes/particle |")
    w("|---|---|---|---|---|---|---|---|---|---|")
    for r in sorted(rows, key=lambda r: (r["nominal_particles"], r["threads"])):
        w("| %d | %d | %d | %d | %d | %s | %s | %.1f | %.0f MB | %.0f |" %
          (r["nominal_particles"], r["particles"], r["threads"], r["steps"], r["repeats"],
           fmt(r["best_particle_steps_per_second"]), fmt(r["median_particle_steps_per_second"]),
           r["best_ns_per_particle_step"], r["peak_resident_bytes"] / 1e6,
           r["peak_bytes_per_particle"]))
    w("")
    if args.parts:
        parts = read_parts(args.parts)
        w("## The parts (Google Benchmark, `build/bench/sph_bench`)")
        w("")
        w("One pass of each part over all particles, real time, the fastest of the repetitions; "
          "ns per particle = 1e9 / items_per_second. A step is the leapfrog step of the "
          "end-to-end runs, diagnostics excluded. The parts run on the lattice as laid out "
          "(at rest in its first steps), the end-to-end runs on the evolving flow.")
        w("")
        w("| part | particles | threads | ns per particle | million particles/s |")
        w("|---|---|---|---|---|")
        # With --benchmark_repetitions each case appears several times (and as aggregates,
        # skipped): the fastest repetition is the figure, as for the end-to-end runs.
        fastest = {}
        for p in parts:
            if p.get("error_occurred") == "true" or not p.get("items_per_second"):
                continue
            if p.get("aggregate_name") or p["name"].rsplit("_", 1)[-1] in ("mean", "median", "stddev", "cv"):
                continue
            key = p["name"]
            if key not in fastest or float(p["items_per_second"]) > float(fastest[key]["items_per_second"]):
                fastest[key] = p
        for p in fastest.values():
            name = p["name"].split("/")
            # A captured label (the pair sweeps' instruction set) joins the part's name.
            labels = [x for x in name[1:] if ":" not in x and x != "real_time"]
            part = " ".join([name[0].replace("BM_", "")] + labels)
            t = next((x.split(":")[1] for x in name if x.startswith("threads:")), "?")
            items = float(p["items_per_second"])
            count = p.get("particles") or next(
                (x.split(":")[1] for x in name if x.startswith("particles:")), "?")
            count = "%d" % float(count) if count not in ("", "?") else count
            w("| %s | %s | %s | %.1f | %.2f |" % (part, count, t, 1e9 / items, items / 1e6))
        w("")
    notes = os.path.join(ROOT, "docs", "performance", "notes.md")  # hand-written, in the tree
    if os.path.exists(notes):
        with open(notes) as f:
            w(f.read().rstrip())
        w("")
    with open(os.path.join(args.out_dir, "PERFORMANCE.md"), "w") as f:
        f.write("\n".join(out))
    print("performance_report: wrote %s and %s" % (os.path.join(args.out_dir, "PERFORMANCE.md"),
                                                   figdir))


if __name__ == "__main__":
    main()
