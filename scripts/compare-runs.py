#!/usr/bin/env python3
"""Runs every shipped scene with two sph-render binaries and compares what they wrote.

For a change that must not alter results (a refactoring): diagnostics.csv, every particle
dump, every VTK file and every frame must be byte-identical, and run.json's physics fields
equal (timings, memory, paths and the thread count are left out). Exits 1 on any
difference, naming the scene and the file.

Usage: scripts/compare-runs.py BASE_SPH_RENDER NEW_SPH_RENDER [--steps N] [--work DIR]
  --steps N   steps per scene (default 0: each scene to its own t_end without frames,
              then 60 steps with frames and VTK)
  --work DIR  where the runs go (default: a temporary folder, removed afterwards)
"""
import argparse
import filecmp
import json
import pathlib
import shutil
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parent.parent
SCENES = sorted((ROOT / "assets" / "scenes").glob("*.toml"))

# run.json fields that measure the machine or name the run's place, not its physics.
NOT_PHYSICS = {"wall_seconds", "particle_steps_per_second", "ns_per_particle_step",
               "peak_resident_bytes", "peak_resident_bytes_per_particle", "scene_file",
               "threads", "adaptive_threads", "threads_at_end", "thread_changes",
               "pair_sweeps"}


def run(binary, scene, out, args):
    command = [str(binary), str(scene), "--out", str(out), "--quiet", "--no-plot",
               "--threads", "1"] + args
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode not in (0, 3):
        sys.exit(f"compare-runs: {' '.join(command)} exited {done.returncode}:\n{done.stderr}")
    return done.returncode


def physics(run_json):
    fields = json.loads(run_json.read_text())
    return {k: v for k, v in fields.items() if k not in NOT_PHYSICS}


def compare_folders(base, new):
    """The differences between two run folders, as one line each."""
    problems = []
    base_files = {p.relative_to(base) for p in base.rglob("*") if p.is_file()}
    new_files = {p.relative_to(new) for p in new.rglob("*") if p.is_file()}
    base_files.discard(pathlib.Path(".sph-render.lock"))
    new_files.discard(pathlib.Path(".sph-render.lock"))
    for missing in sorted(base_files - new_files):
        problems.append(f"{missing}: written by the base only")
    for extra in sorted(new_files - base_files):
        problems.append(f"{extra}: written by the new binary only")
    for name in sorted(base_files & new_files):
        if name == pathlib.Path("run.json"):
            a, b = physics(base / name), physics(new / name)
            for key in sorted(set(a) | set(b)):
                if a.get(key) != b.get(key):
                    problems.append(f"run.json: {key}: {a.get(key)!r} != {b.get(key)!r}")
        elif not filecmp.cmp(base / name, new / name, shallow=False):
            problems.append(f"{name}: bytes differ")
    return problems


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("base", type=pathlib.Path)
    parser.add_argument("new", type=pathlib.Path)
    parser.add_argument("--steps", type=int, default=0)
    parser.add_argument("--work", type=pathlib.Path)
    options = parser.parse_args()
    work = options.work or pathlib.Path(tempfile.mkdtemp(prefix="compare-runs-"))
    if work.exists() and any(work.iterdir()):
        sys.exit(f"compare-runs: {work} is not empty")
    cases = []
    for scene in SCENES:
        if options.steps:
            cases.append((scene, "short", ["--steps", str(options.steps), "--dump-every", "10",
                                           "--vtk-every", "10"]))
        else:
            cases.append((scene, "full", ["--no-render", "--dump-every", "500"]))
            cases.append((scene, "frames", ["--steps", "60", "--vtk-every", "20",
                                            "--set", "output.fps=600"]))
    failed = 0
    for scene, label, args in cases:
        folder = work / f"{scene.stem}-{label}"
        codes = [run(b, scene, folder / side, args)
                 for b, side in ((options.base, "base"), (options.new, "new"))]
        problems = compare_folders(folder / "base", folder / "new")
        if codes[0] != codes[1]:
            problems.append(f"exit codes {codes[0]} and {codes[1]}")
        status = "identical" if not problems else f"{len(problems)} differences"
        print(f"{scene.stem:24s} {label:7s} {status}")
        for p in problems[:20]:
            print(f"    {p}")
        failed += bool(problems)
    if not options.work:
        shutil.rmtree(work)
    print(f"{len(cases) - failed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
