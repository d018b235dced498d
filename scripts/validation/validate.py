#!/usr/bin/python3
"""Runs every validation experiment through sph-render, writes CSVs and PNG charts into
OUT/validation/ and generates OUT/VALIDATION.md from them (scripts/validate.sh calls this)."""
import argparse
import json
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import experiments as ex  # noqa: E402
from common import ROOT, Runner, write_csv  # noqa: E402

FULL = dict(
    tg_resolutions=[50, 100, 200], tg_times=[0.5, 1.0, 2.0], tg_hdx=[1.2, 1.3, 1.5, 2.0],
    tgv_resolutions=[50, 100, 200], tgv_t_end=2.0,
    shift_n=[50, 100],
    wave_ppw=[100, 200], wave_hdx=[round(1.0 + 0.1 * k, 1) for k in range(15)],
    conv_n=50, conv_t_end=0.1, conv_cfls=[0.4, 0.2, 0.1, 0.05], conv_ref_factor=16,
    cons_t_random=0.5, cons_t_tg=2.0,
    stab_n=50, stab_t_end=0.5, stab_threshold=0.05,
    stab_cfls=[0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.4, 0.5, 0.6, 0.8, 1.0, 1.25, 1.5, 2.0],
    fail_n=50, fail_t_end=1.0,
    wp_t_end=1.0, wp_grid={50: [0.05, 0.1, 0.2, 0.4], 100: [0.1, 0.2, 0.4]},
    tank_dx=0.0025, tank_t_end=0.5, pois_rows=[20, 40, 80], pois_every=0.25, cav_n=[50, 100], cav_t_end=10.0, cav_average=1.0,
    cav1000_n=[50, 100, 200], cav1000_t_end=40.0, cav1000_average=5.0,
    dam_t=0.2, dam_dx=0.002,
)
QUICK = dict(
    tg_resolutions=[25, 50], tg_times=[0.5, 1.0], tg_hdx=[1.2, 1.3],
    tgv_resolutions=[25, 50], tgv_t_end=0.5,
    shift_n=[25, 50],
    wave_ppw=[100], wave_hdx=[1.2, 1.6, 2.0],
    conv_n=25, conv_t_end=0.05, conv_cfls=[0.2, 0.1, 0.05], conv_ref_factor=8,
    cons_t_random=0.2, cons_t_tg=0.5,
    stab_n=25, stab_t_end=0.25, stab_threshold=0.05, stab_cfls=[0.1, 0.25, 0.5, 1.0, 2.0],
    fail_n=25, fail_t_end=0.5,
    wp_t_end=1.0, wp_grid={25: [0.1, 0.2, 0.4]},
    tank_dx=0.005, tank_t_end=0.25, pois_rows=[20], pois_every=0.5, cav_n=[25], cav_t_end=3.0, cav_average=1.0,
    cav1000_n=[25], cav1000_t_end=2.0, cav1000_average=1.0,
    dam_t=0.2, dam_dx=0.004,
)

# The experiments none of whose runs may end early: they chart accurate, stable settings
# (the stability map and the failure modes diverge by design, and so do explicit-Euler runs
# of the conservation, time-step convergence and work-precision charts). A run here that did
# not complete makes the whole validation fail (exit 1) after the report is written.
MUST_COMPLETE = {"taylor_green", "tg_variants", "tg_shifting", "tg_viscous", "standing_wave", "probe",
                 "walls_tank", "dam_break_noise", "poiseuille", "pysph_poiseuille", "cavity"}


def unexpected_failures(runner):
    """The runs of MUST_COMPLETE experiments that did not complete."""
    return [s for s in runner.statuses if s[0] in MUST_COMPLETE and s[2] != "completed"]


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--binary", required=True)
    ap.add_argument("--out", required=True, help="writes OUT/VALIDATION.md and OUT/validation/")
    ap.add_argument("--workdir", required=True, help="run folders")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--pysph", choices=["yes", "no"], default="yes")
    ap.add_argument("--only", default="", help="comma list of experiments (development)")
    ap.add_argument("--command", default="scripts/validate.sh", help="the command line, for the report")
    a = ap.parse_args()
    cfg = QUICK if a.quick else FULL
    out = Path(a.out)
    data = out / "validation"
    data.mkdir(parents=True, exist_ok=True)
    runner = Runner(a.binary, a.workdir, jobs=a.jobs, threads=1, log=lambda s: print(s, flush=True))
    steps = [
        ("taylor_green", lambda: (ex.taylor_green(runner, cfg, data), ex.convergence_resolution(data))),
        ("tg_variants", lambda: ex.tg_variants(runner, cfg, data)),
        ("tg_shifting", lambda: ex.tg_shifting(runner, cfg, data)),
        ("tg_viscous", lambda: ex.tg_viscous(runner, cfg, data)),
        ("standing_wave", lambda: ex.standing_wave(runner, cfg, data)),
        ("convergence_dt", lambda: ex.convergence_dt(runner, cfg, data)),
        ("conservation", lambda: ex.conservation(runner, cfg, data)),
        ("stability", lambda: ex.stability(runner, cfg, data)),
        ("stability_methods", lambda: ex.stability_methods(runner, cfg, data)),
        ("failures", lambda: ex.failures(runner, cfg, data)),
        ("work_precision", lambda: ex.work_precision(runner, cfg, data)),
        ("tg_methods", lambda: ex.tg_methods(runner, cfg, data)),
        ("walls_tank", lambda: ex.walls_tank(runner, cfg, data)),
        ("dam_break_noise", lambda: ex.dam_break_noise(runner, cfg, data)),
        ("poiseuille", lambda: ex.poiseuille(runner, cfg, data)),
        ("cavity", lambda: ex.cavity(runner, cfg, data)),
        ("pysph_poiseuille", lambda: ex.pysph_poiseuille(runner, cfg, data, "/usr/bin/python3")
         if a.pysph == "yes" else
         write_csv(data / "poiseuille_pysph.csv", [dict(code="pysph tvf", status="not run",
                                                        note="--quick (or --no-pysph): PySPH not run")],
                   ["code", "status", "note"])),
        ("pysph_cavity", lambda: ex.pysph_cavity(runner, cfg, data, "/usr/bin/python3") if a.pysph == "yes"
         else None),
        ("pysph_viscous", lambda: ex.pysph_viscous(runner, cfg, data, "/usr/bin/python3") if a.pysph == "yes"
         else write_csv(data / "pysph_viscous.csv", [dict(scheme="-", status="not run",
                                                          note="--quick (or --no-pysph): PySPH not run")],
                        ["scheme", "status", "note"])),
        ("pysph", lambda: ex.pysph(runner, cfg, data, "/usr/bin/python3") if a.pysph == "yes" else
         write_csv(data / "pysph.csv", [dict(code="pysph", status="not run",
                                             note="--quick (or --no-pysph): PySPH not run")],
                   ex.WP_FIELDS + ["note"])),
    ]
    only = set(filter(None, a.only.split(",")))
    timings = []
    t0 = time.time()
    for name, fn in steps:
        if only and name not in only:
            continue
        s = time.time()
        print(f"[{time.time() - t0:7.1f} s] {name} ...", flush=True)
        fn()
        timings.append(dict(experiment=name, seconds=time.time() - s))
    # the commands, one example per experiment and the count of runs
    cmds = {}
    for exp, c in runner.commands:
        if exp == "probe":
            continue
        cmds.setdefault(exp, [0, c])[0] += 1
    if only and (data / "commands.csv").exists():
        # A partial rerun: its experiments' example commands replace (or join) the full run's.
        from common import read_csv
        old = {r["experiment"]: r for r in read_csv(data / "commands.csv") if r["experiment"] not in cmds}
        rows = list(old.values()) + [dict(experiment=k, runs=v[0], example=v[1]) for k, v in cmds.items()]
        write_csv(data / "commands.csv", rows, ["experiment", "runs", "example"])
    if only and (data / "meta.json").exists():
        # A partial rerun: the report says which experiments are newer than the full run.
        meta = json.loads((data / "meta.json").read_text())
        meta.setdefault("reruns", []).append(dict(
            experiments=sorted(only), commit=git("rev-parse", "--short", "HEAD"),
            dirty=bool(git("status", "--porcelain", "--", "src", "assets")),
            date=time.strftime("%Y-%m-%d %H:%M:%S %Z"), mode="quick" if a.quick else "full", cpu=cpu_model()))
        (data / "meta.json").write_text(json.dumps(meta, indent=1) + "\n")
    if not only:
        write_csv(data / "commands.csv", [dict(experiment=k, runs=v[0], example=v[1]) for k, v in cmds.items()],
                  ["experiment", "runs", "example"])
        write_csv(data / "timings.csv", timings, ["experiment", "seconds"])
        meta = dict(mode="quick" if a.quick else "full", command=a.command,
                    date=time.strftime("%Y-%m-%d %H:%M:%S %Z"),
                    commit=git("rev-parse", "--short", "HEAD"), dirty=bool(git("status", "--porcelain", "--", "src")),
                    cpu=cpu_model(), cores=os.cpu_count(), jobs=a.jobs, threads_per_run=1,
                    sph_render=subprocess.run([a.binary, "--version"], capture_output=True, text=True).stdout.strip(),
                    total_seconds=time.time() - t0)
        (data / "meta.json").write_text(json.dumps(meta, indent=1) + "\n")
    print(f"[{time.time() - t0:7.1f} s] charts ...", flush=True)
    subprocess.run([sys.executable, str(Path(__file__).parent / "plots.py"), str(data)], check=True)
    subprocess.run([sys.executable, str(Path(__file__).parent / "report.py"), str(out),
                    "--hand", str(ROOT / "docs" / "validation")], check=True)
    print(f"[{time.time() - t0:7.1f} s] wrote {out / 'VALIDATION.md'}", flush=True)
    failed = unexpected_failures(runner)
    for experiment, name, status, folder in failed:
        print(f"validate: FAILED: {experiment} run {name} ended {status} ({folder}/run.json)",
              file=sys.stderr, flush=True)
    if failed:
        print(f"validate: {len(failed)} run(s) that must complete did not", file=sys.stderr)
        sys.exit(1)


def git(*args):
    p = subprocess.run(["git", "-C", str(ROOT), *args], capture_output=True, text=True)
    return p.stdout.strip()


def cpu_model():
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor()


if __name__ == "__main__":
    main()
