#!/usr/bin/env python3
"""Dam break: the surge front of assets/scenes/dam_break.toml against Martin & Moyce (1952).

Usage: scripts/dam-break-front.py [--scene NAME] [--sph-render EXE] [--run DIR] [--reuse]
                                  [--out DIR] [--set KEY=VALUE ...]

Runs the scene (--scene: a shipped scene's name, default dam_break, its walls generalised;
dam_break_repulsive has the (S-22) ones) through sph-render (--no-render, a particle dump
every --dump-every steps) into DIR (default: build/dam-break-run), or with --reuse reads a run already there, and
  - takes the front as x_f = max x of the fluid particles + dx/2 (a particle stands for
    the square dx wide around it), the column width a as x_f at t = 0 (so Z(0) = 1), and
    nondimensionalises as the experiment: Z = x_f / a, T = t sqrt(2 g / a);
  - writes OUT/NAME_front.csv (step, t, T, Z) and OUT/NAME_front.png (the run's
    Z(T) with the experimental points of docs/validation/martin_moyce_1952.csv);
  - prints, at each experimental T up to the front's arrival at the far wall, the run's Z
    and its difference, and the time shift that best aligns the two.
OUT defaults to docs/validation. Exit codes: 0 done, 1 bad input or failed run,
2 matplotlib or numpy missing.
"""
import argparse
import csv
import math
import os
import sys
from pathlib import Path

from sphpy import (ROOT, SCENES, read_csv, read_summary, run_sph_render, sph_render_command,
                   sph_render_path)


def import_plotting():
    """numpy and matplotlib (Agg); re-runs under /usr/bin/python3 (Debian's packages) if the
    python3 found first on PATH lacks them (pyenv, venvs)."""
    try:
        import matplotlib
        import numpy
    except ImportError:
        system = "/usr/bin/python3"
        if os.path.realpath(sys.executable) != os.path.realpath(system) and \
                os.access(system, os.X_OK) and not os.environ.get("SPH_PLOT_REEXEC"):
            os.environ["SPH_PLOT_REEXEC"] = "1"
            os.execv(system, [system] + sys.argv)
        sys.stderr.write("dam-break-front: numpy and matplotlib needed "
                         "(Debian: apt-get install python3-numpy python3-matplotlib)\n")
        sys.exit(2)
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return numpy, plt


def fail(message):
    sys.stderr.write(f"dam-break-front: {message}\n")
    sys.exit(1)


def read_experiment(path):
    """(T, Z) lists from the transcribed table; '#' lines are its citation."""
    rows = read_csv(path)
    return [float(r["T"]) for r in rows], [float(r["Z"]) for r in rows]


def interpolate(xs, ys, x):
    for k in range(1, len(xs)):
        if xs[k] >= x:
            w = (x - xs[k - 1]) / (xs[k] - xs[k - 1])
            return ys[k - 1] + w * (ys[k] - ys[k - 1])
    return float("nan")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--scene", default="dam_break", help="a shipped scene's name")
    ap.add_argument("--sph-render", default=str(sph_render_path(ROOT / "build")))
    ap.add_argument("--run", default=str(ROOT / "build" / "dam-break-run"))
    ap.add_argument("--reuse", action="store_true", help="read the run in --run, do not rerun")
    ap.add_argument("--out", default=str(ROOT / "docs" / "validation"))
    ap.add_argument("--dump-every", type=int, default=100)
    ap.add_argument("--threads", type=int, default=0, help="0: sph-render's default")
    ap.add_argument("--set", action="append", default=[], help="scene override (repeatable)")
    args = ap.parse_args()
    np, plt = import_plotting()
    import tomllib  # Python 3.11 (Debian 12's python3)

    run = Path(args.run)
    scene = SCENES / f"{args.scene}.toml"
    if "/" in args.scene or not scene.is_file():
        sys.exit(f"dam-break-front: no shipped scene {args.scene!r} in {SCENES}")
    if not args.reuse:
        command = sph_render_command(args.sph_render, scene, run,
                                     sets=["output.csv_every=1"] + args.set,
                                     dump_every=args.dump_every,
                                     threads=args.threads if args.threads > 0 else None)
        print("dam-break-front: " + " ".join(command), flush=True)
        try:
            run_sph_render(command, capture=False)
        except RuntimeError:
            fail("sph-render failed")

    try:
        summary = read_summary(run)
    except (OSError, ValueError) as e:
        fail(f"cannot read {run / 'run.json'}: {e}")
    resolved = tomllib.loads(summary["scene_toml"])
    gravity = math.hypot(*resolved["fluid"]["gravity"])
    width = resolved["domain"]["size"][0]
    # The fitted spacing: columns = round(width / spacing) (docs/SCENES.md "Lattice fitting").
    dx = width / round(width / resolved["particles"]["spacing"])
    times = {int(row["step"]): float(row["time"]) for row in read_csv(run / "diagnostics.csv")}
    dumps = sorted((run / "particles").glob("particles_*.csv"))
    steps, t, front = [], [], []
    for dump in dumps:
        step = int(dump.stem.split("_")[1])
        if step not in times:
            continue
        x = np.loadtxt(dump, delimiter=",", skiprows=1, usecols=0, ndmin=1)
        steps.append(step)
        t.append(times[step])
        front.append(x.max() + 0.5 * dx)
    if len(t) < 3:
        fail(f"{run}: fewer than 3 particle dumps with a diagnostics row")
    a = front[0]  # the column's width: Z(0) = 1
    scale = math.sqrt(2.0 * gravity / a)
    T = [v * scale for v in t]
    Z = [v / a for v in front]

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    with open(out / f"{args.scene}_front.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["step", "t", "T", "Z"])
        for row in zip(steps, t, T, Z):
            w.writerow([row[0]] + [f"{v:.6g}" for v in row[1:]])

    T_exp, Z_exp = read_experiment(ROOT / "docs" / "validation" / "martin_moyce_1952.csv")
    # Until the front reaches the far wall (Z = width / a) the comparison holds.
    wall_Z = (width - 0.5 * dx) / a
    free = [k for k in range(len(Z)) if Z[k] < 0.98 * wall_Z]
    T_free, Z_free = [T[k] for k in free], [Z[k] for k in free]
    print(f"dam-break-front: a = {a:.4g} m, dx = {dx:.4g} m (a/dx = {a / dx:.3g}), "
          f"g = {gravity:g}, {len(T)} dumps, T up to {T[-1]:.3g}")
    print("      T   Z (exp)   Z (run)   run - exp")
    diffs = []
    for te, ze in zip(T_exp, Z_exp):
        zs = interpolate(T_free, Z_free, te)
        if math.isnan(zs):
            continue
        diffs.append((te, zs - ze))
        print(f"  {te:5.2f}   {ze:7.2f}   {zs:7.3f}   {zs - ze:+8.3f}")
    # The time shift that best aligns the run with the experiment (least squares in Z,
    # experimental points with Z > 1.2, where the front has left the release).
    best = None
    for k in range(-100, 101):
        shift = 0.01 * k
        err = [interpolate(T_free, Z_free, te - shift) - ze for te, ze in zip(T_exp, Z_exp)
               if ze > 1.2]
        err = [e for e in err if not math.isnan(e)]
        if len(err) >= 5:
            rms = math.sqrt(sum(e * e for e in err) / len(err))
            if best is None or rms < best[1]:
                best = (shift, rms, len(err))
    late = [d for te, d in diffs if te >= 1.0]
    if late:
        print(f"dam-break-front: mean Z(run) - Z(exp) for T >= 1: {sum(late) / len(late):+.3f}, "
              f"max {max(late, key=abs):+.3f}")
    if best:
        print(f"dam-break-front: best time shift T_run + {best[0]:+.2f} (rms {best[1]:.3f} in Z "
              f"over {best[2]} points)")

    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.plot(T, Z, "-", color="C0", label=f"sph2d, {args.scene}.toml (a/dx = {a / dx:.0f})")
    ax.plot(T_exp, Z_exp, "o", color="C3", mfc="none",
            label="Martin & Moyce (1952), n$^2$ = 2 (transcribed)")
    if best:
        ax.plot([v + best[0] for v in T], Z, ":", color="C0", alpha=0.7,
                label=f"sph2d shifted by {best[0]:+.2f} in T")
    ax.axhline(wall_Z, color="0.6", lw=0.8, ls="--")
    ax.text(0.05, wall_Z, "far wall", va="bottom", fontsize=8, color="0.4")
    ax.set_xlabel(r"$T = t\,\sqrt{2g/a}$")
    ax.set_ylabel(r"$Z = x_{front}/a$")
    ax.set_title("Dam break: surge front")
    ax.set_xlim(0, max(T[-1], T_exp[-1]) * 1.02)
    ax.set_ylim(0.8, wall_Z * 1.1)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    fig.savefig(out / f"{args.scene}_front.png", dpi=110)
    print(f"dam-break-front: wrote {out / f'{args.scene}_front.csv'} and {out / f'{args.scene}_front.png'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
