#!/usr/bin/python3
"""Charts of the validation CSVs: reads DIR/*.csv, writes DIR/*.png (matplotlib, Agg)."""
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from common import INTEGRATORS, load_dump, num, read_csv  # noqa: E402

D = Path(sys.argv[1])
COLORS = dict(euler="tab:red", modified_euler="tab:orange", predictor_corrector="tab:green",
              leapfrog="tab:blue")


def rows(name):
    p = D / name
    return read_csv(p) if p.exists() else []


def save(fig, name):
    fig.tight_layout()
    fig.savefig(D / name, dpi=110)
    plt.close(fig)


def tg():
    r = rows("tg_ke_curves.csv")
    if not r:
        return
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    for n in sorted({int(x["n"]) for x in r}):
        xs = [x for x in r if int(x["n"]) == n]
        ax[0].plot([num(x["time"]) for x in xs], [num(x["ke_ratio"]) for x in xs], label=f"{n}^2")
    ax[0].set_xlabel("t"); ax[0].set_ylabel("KE(t)/KE(0)"); ax[0].set_title("Taylor-Green: kinetic energy (exact: 1)")
    ax[0].axhline(1, color="k", lw=0.5); ax[0].legend()
    res = rows("tg_resolution.csv")
    for t in sorted({num(x["t"]) for x in res}):
        xs = sorted([x for x in res if num(x["t"]) == t], key=lambda x: int(x["n"]))
        ax[1].loglog([int(x["n"]) for x in xs], [num(x["l1"]) for x in xs], "o-", label=f"t = {t:g}")
    ax[1].set_xlabel("particles per side"); ax[1].set_ylabel("L1 speed error / mean exact speed")
    ax[1].set_title("Taylor-Green: error as resolution doubles"); ax[1].legend()
    save(fig, "taylor_green.png")


def tg_viscous():
    r = rows("tg_viscous_curves.csv")
    res = rows("tg_viscous.csv")
    if not r or not res:
        return
    nu = num(res[0]["nu"])
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    for n in sorted({int(x["n"]) for x in r}):
        xs = [x for x in r if int(x["n"]) == n]
        ax[0].semilogy([num(x["time"]) for x in xs], [num(x["ke_ratio"]) for x in xs], label=f"{n}^2")
    t = np.linspace(0, max(num(x["time"]) for x in r), 100)
    ax[0].semilogy(t, np.exp(-16 * np.pi ** 2 * nu * t), "k--", lw=1, label="exact e^(-16 pi^2 nu t)")
    ax[0].set_xlabel("t"); ax[0].set_ylabel("KE(t)/KE(0)")
    ax[0].set_title(f"Viscous Taylor-Green, Re = {1 / nu:g}: kinetic energy"); ax[0].legend()
    ok = sorted([x for x in res if x["status"] == "completed"], key=lambda x: int(x["n"]))
    ns = np.array([int(x["n"]) for x in ok], dtype=float)
    l1 = np.array([num(x["l1"]) for x in ok])
    ax[1].loglog(ns, l1, "o-", label=f"sph2d, t = {num(ok[0]['t']):g}" if ok else "sph2d")
    if len(ns):
        ax[1].loglog(ns, l1[0] * ns[0] / ns, "k:", lw=0.8, label="order 1")
        ax[1].loglog(ns, l1[0] * (ns[0] / ns) ** 2, "k--", lw=0.8, label="order 2")
    ax[1].set_xlabel("particles per side"); ax[1].set_ylabel("L1 speed error / mean exact speed")
    ax[1].set_title("Viscous Taylor-Green: error as resolution doubles"); ax[1].legend()
    save(fig, "tg_viscous.png")


def wave():
    r = rows("wave_period.csv")
    if not r:
        return
    fig, ax = plt.subplots(figsize=(7, 4))
    for ppw in sorted({int(x["ppw"]) for x in r}):
        for eos, mk in (("isothermal", "o-"), ("tait", "s--")):
            xs = [x for x in r if int(x["ppw"]) == ppw and x["eos"] == eos]
            ax.plot([num(x["h_over_dx"]) for x in xs], [100 * num(x["error"]) for x in xs], mk,
                    label=f"{eos}, {ppw} particles/wavelength")
    ax.axhspan(-1, 1, color="0.9", label="within 1 %")
    ax.axhline(0, color="k", lw=0.5)
    ax.set_xlabel("h/dx"); ax.set_ylabel("period error [%]  (T / (L / sqrt(dp/drho)) - 1)")
    ax.set_title("Standing sound wave: period against h/dx (square lattice)"); ax.legend(fontsize=8)
    save(fig, "standing_wave.png")


def convergence():
    r = rows("convergence_dt.csv")
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for integ in INTEGRATORS:
        xs = [x for x in r if x["integrator"] == integ and x["status"] == "completed"]
        if xs:
            ax.loglog([num(x["dt"]) for x in xs], [num(x["vel_err"]) for x in xs], "o-",
                      color=COLORS[integ], label=integ)
    if r:
        dts = np.array(sorted({num(x["dt"]) for x in r}))
        e0 = max(num(x["vel_err"]) for x in r if x["status"] == "completed")
        ax.loglog(dts, e0 * (dts / dts.max()), "k:", lw=0.8, label="order 1")
        ax.loglog(dts, 0.01 * e0 * (dts / dts.max()) ** 2, "k--", lw=0.8, label="order 2")
    ax.set_xlabel("dt"); ax.set_ylabel("RMS velocity error vs tiny-step reference")
    ax.set_title("Convergence in dt (Taylor-Green)"); ax.legend(fontsize=8)
    save(fig, "convergence_dt.png")


def conservation():
    r = rows("conservation_curves.csv")
    if not r:
        return
    scenes = sorted({x["scene"] for x in r})
    fig, ax = plt.subplots(2, len(scenes), figsize=(6 * len(scenes), 7), squeeze=False)
    for j, sc in enumerate(scenes):
        for integ in INTEGRATORS:
            for visc, ls in (("inviscid", "-"), ("av", "--")):
                xs = [x for x in r if x["scene"] == sc and x["integrator"] == integ and x["viscosity"] == visc]
                if not xs:
                    continue
                t = [num(x["time"]) for x in xs]
                ax[0][j].plot(t, [abs(num(x["energy_drift"])) + 1e-16 for x in xs], ls, color=COLORS[integ],
                              label=f"{integ} {visc}")
                if visc == "av" and integ == "leapfrog":
                    ax[0][j].plot(t, [abs(num(x["energy_drift_without_dissipated"])) + 1e-16 for x in xs], ":",
                                  color="k", label="leapfrog av, without the dissipated term")
                ax[1][j].plot(t, [num(x["momentum_drift"]) + 1e-18 for x in xs], ls, color=COLORS[integ])
        ax[0][j].set_yscale("log"); ax[1][j].set_yscale("log")
        ax[0][j].set_ylim(1e-8, 1e2)
        ax[0][j].set_title(f"{sc}: |E(t) - E(0)| / KE(0)"); ax[1][j].set_title(f"{sc}: |P(t) - P(0)| / sum m|v|")
        ax[1][j].set_xlabel("t")
    ax[0][0].legend(fontsize=6, ncol=2)
    save(fig, "conservation.png")


def stability_grid(r, row_of, labels, xlabel, title, fname, width):
    """A map of the runs `r` (rows of labels, one column per cfl) coloured by their state."""
    cfls = sorted({num(x["cfl"]) for x in r})
    code = {"stable": 0, "energy_growth": 1, "diverged": 2}
    grid = np.full((len(labels), len(cfls)), np.nan)
    for x in r:
        grid[labels.index(row_of(x)), cfls.index(num(x["cfl"]))] = code[x["state"]]
    fig, ax = plt.subplots(figsize=(width, 4.5))
    from matplotlib.colors import ListedColormap
    ax.imshow(grid, cmap=ListedColormap(["#4caf50", "#ffb300", "#d32f2f"]), vmin=0, vmax=2, aspect="auto")
    ax.set_xticks(range(len(cfls)), [f"{c:g}" for c in cfls]); ax.set_yticks(range(len(labels)), labels)
    ax.set_xlabel(xlabel)
    ax.set_title(title + "\ngreen: bounded; amber: energy growth > threshold; red: diverged (exit 3)")
    save(fig, fname)


def stability():
    r = rows("stability.csv")
    if not r:
        return
    stability_grid(r, lambda x: f"{x['integrator']} / {x['viscosity']}",
                   [f"{i} / {v}" for i in INTEGRATORS for v in ("inviscid", "av")],
                   "cfl (dt = cfl h / c)", "Stability map, Taylor-Green", "stability_map.png", 10)


def stability_methods():
    r = rows("stability_methods.csv")
    if not r:
        return
    methods = list(dict.fromkeys(x["method"] for x in r))
    stability_grid(r, lambda x: f"{x['method']} / {x['viscosity']}",
                   [f"{m} / {v}" for m in methods for v in ("inviscid", "av")],
                   "cfl (dt = cfl h / c), leapfrog", "Stability map by method, Taylor-Green",
                   "stability_methods.png", 11)


def failures():
    r = rows("failure_curves.csv")
    p = rows("failure_pairs.csv")
    s = {x["case"]: x for x in rows("failures.csv")}
    if not r:
        return
    # Its lower panels draw the failing runs' final particles from their run folders: where
    # those are gone (a partial rerun on another machine), keep the chart as it is.
    missing = [x["final_dump"] for x in s.values() if x.get("final_dump") and not Path(x["final_dump"]).exists()]
    if missing:
        print(f"plots: failures.png kept: {len(missing)} of its runs' dumps are not here ({missing[0]})")
        return
    fig, ax = plt.subplots(2, 4, figsize=(18, 8.5))
    groups = [("euler_energy", "energy_drift", "(E(t)-E(0))/KE(0)", "Explicit Euler gains energy (cfl 0.1)"),
              ("tensile", "frac_paired", "share with a neighbour < dx/2", "Tait under tension clumps"),
              ("pairing", "frac_paired", "share with a neighbour < dx/2", "Large h/dx pairs particles"),
              ("lattice_rest", "max_speed", "max speed", "Square lattice at rest, (S-15)")]
    for j, (g, col, ylabel, title) in enumerate(groups):
        cases = sorted({x["case"] for x in r if x["group"] == g})
        for c in cases:
            src = p if col == "frac_paired" else r
            xs = [x for x in src if x["case"] == c]
            ax[0][j].plot([num(x["time"]) for x in xs], [num(x[col]) for x in xs], "o-" if src is p else "-",
                          label=xs[0]["label"] if xs else c)
        if col in ("max_speed",):
            ax[0][j].set_yscale("log")
        if col == "energy_drift":
            ax[0][j].set_yscale("symlog", linthresh=1e-3)
        ax[0][j].set_title(title); ax[0][j].set_xlabel("t"); ax[0][j].set_ylabel(ylabel); ax[0][j].legend(fontsize=8)
        # the failing case's final particles
        bad = cases[0] if g != "euler_energy" else "euler"
        for c in cases:
            if c in ("euler", "tait", "hdx2.5", "rest1.3"):
                bad = c
        if bad in s and Path(s[bad]["final_dump"]).exists():
            d = load_dump(s[bad]["final_dump"])
            sp = np.hypot(d[:, 2], d[:, 3])
            ax[1][j].scatter(np.mod(d[:, 0], 1), np.mod(d[:, 1], 1), s=2, c=sp, cmap="viridis")
            ax[1][j].set_aspect("equal"); ax[1][j].set_xlim(0, 1); ax[1][j].set_ylim(0, 1)
            ax[1][j].set_title(f"{s[bad]['label']}: particles at t = {num(s[bad]['t_reached']):.3g} ({s[bad]['status']})",
                               fontsize=9)
    save(fig, "failures.png")


def pareto(points):
    """Indices of the points no other point beats in both cost and error."""
    idx = []
    for i, (c, e) in enumerate(points):
        if not any((c2 <= c and e2 <= e) and (c2 < c or e2 < e) for c2, e2 in points):
            idx.append(i)
    return sorted(idx, key=lambda i: points[i][0])


def work_precision():
    r = [x for x in rows("work_precision.csv") if x["status"] == "completed"]
    if not r:
        return
    py = rows("pysph.csv")
    for xcol, xlabel, fname in (("wall_s", "wall-clock seconds to t = 1 (one thread)", "work_precision_wall.png"),
                                ("force_evaluations", "force evaluations to t = 1", "work_precision_evals.png")):
        fig, ax = plt.subplots(figsize=(11, 5.5))
        marks = {n: m for n, m in zip(sorted({int(x["n"]) for x in r}), "osD^v")}
        for integ in INTEGRATORS:
            for n, m in marks.items():
                xs = sorted([x for x in r if x["method"] == integ and int(x["n"]) == n], key=lambda x: num(x[xcol]))
                if xs:
                    ax.loglog([num(x[xcol]) for x in xs], [num(x["l1"]) for x in xs], m + "-", color=COLORS[integ],
                              label=f"{integ} {n}^2 (cfl {', '.join(x['cfl'] for x in xs)})", ms=5)
        pts = [(num(x[xcol]), num(x["l1"])) for x in r if np.isfinite(num(x["l1"]))]
        labels_all = [x for x in r if np.isfinite(num(x["l1"]))]
        if xcol == "wall_s":
            # The shipped shifted vortex (tg_shifting.csv: its runs end at t = 1, so their wall
            # time is to t = 1 as here); its runs count no force evaluations, so only here.
            shf = [x for x in rows("tg_shifting.csv") if x["variant"] == "shifted" and num(x["t"]) == 1.0
                   and x["status"] == "completed" and np.isfinite(num(x["l1"]))]
            for x in sorted(shf, key=lambda x: int(x["n"])):
                ax.loglog([num(x["wall_s"])], [num(x["l1"])], "P", ms=10, color="purple" if int(x["n"]) <= 50 else "indigo",
                          label=f"leapfrog + shifting {x['n']}^2 (taylor_green_shifted.toml)")
                pts.append((num(x["wall_s"]), num(x["l1"])))
        if xcol == "wall_s":
            # The kernels and the density diffusion (tg_methods.csv, leapfrog to t = 1 as here).
            for x, m in zip([x for x in rows("tg_methods.csv") if x["status"] == "completed"
                             and np.isfinite(num(x["l1"]))], "XhpH<>8D"):
                ax.loglog([num(x["wall_s"])], [num(x["l1"])], m, ms=9,
                          label=f"leapfrog, {x['label']} {x['n']}^2")
                pts.append((num(x["wall_s"]), num(x["l1"])))
        okpy = [x for x in py if x.get("status") == "completed"]
        for x in okpy:
            ax.loglog([num(x[xcol])], [num(x["l1"])], "*", ms=12, label=f"PySPH {x['method']} {x['n']}^2")
            pts.append((num(x[xcol]), num(x["l1"])))
        front = pareto(pts)
        ax.loglog([pts[i][0] for i in front], [pts[i][1] for i in front], "k--", lw=1, label="Pareto front")
        if not okpy:
            note = py[0].get("note", "") if py else ""
            ax.text(0.02, 0.02, "PySPH not available: " + note[:90], transform=ax.transAxes, fontsize=8, color="0.3")
        ax.set_xlabel(xlabel); ax.set_ylabel("L1 speed error / mean exact speed at t = 1")
        ax.set_title("Work-precision, inviscid Taylor-Green vortex"); ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
        save(fig, fname)


def cavity_re(row):
    """A cavity row's Reynolds number (rows written before the column was added: 100)."""
    return int(num(row.get("re") or 100))


def cavity_panels(ax_u, ax_v, lines, re):
    """The cavity's centre lines at Reynolds number `re` (each code of cavity_lines.csv, PySPH's
    dashed) against Ghia et al.'s (1982) column for it: u on x = 0.5 in ax_u, v on y = 0.5 in
    ax_v."""
    ghia = read_csv(Path(__file__).resolve().parents[2] / "docs" / "validation" / "ghia_1982.csv")
    codes = []
    for x in lines:
        if x["code"] not in codes:
            codes.append(x["code"])
    for k, code in enumerate(codes):
        style = "s--" if code.startswith("pysph") else "-"
        for ax, line in ((ax_u, "u"), (ax_v, "v")):
            xs = sorted([x for x in lines if x["code"] == code and x["line"] == line],
                        key=lambda x: num(x["coordinate"]))
            c, val = [num(x["coordinate"]) for x in xs], [num(x["value"]) for x in xs]
            ax.plot(*((val, c) if line == "u" else (c, val)), style, color=f"C{k}", ms=3, label=code)
    column = f"re{re}"
    gu = [x for x in ghia if x["line"] == "u"]
    gv = [x for x in ghia if x["line"] == "v"]
    ax_u.plot([num(x[column]) for x in gu], [num(x["coordinate"]) for x in gu], "ko", mfc="none",
              label="Ghia et al. (1982)")
    ax_v.plot([num(x["coordinate"]) for x in gv], [num(x[column]) for x in gv], "ko", mfc="none",
              label="Ghia et al. (1982)")
    ax_u.set_xlabel("u / U on x = 0.5"); ax_u.set_ylabel("y / L")
    ax_u.set_title(f"Lid-driven cavity, Re = {re}: u on the vertical centre line"); ax_u.legend(fontsize=8)
    ax_v.set_xlabel("x / L"); ax_v.set_ylabel("v / U on y = 0.5")
    ax_v.set_title("v on the horizontal centre line"); ax_v.legend(fontsize=8)


def cavity_re1000(lines):
    """The cavity's centre lines at Re = 1000 against Ghia et al. (1982)."""
    if not lines:
        return
    fig, ax = plt.subplots(1, 2, figsize=(10.5, 4.6))
    cavity_panels(ax[0], ax[1], lines, 1000)
    save(fig, "cavity_re1000.png")


def walls():
    """The lid-driven cavity's centre lines against Ghia et al. (1982), and the Poiseuille
    profile against its exact steady solution."""
    all_lines = rows("cavity_lines.csv")
    lines = [x for x in all_lines if cavity_re(x) == 100]
    prof = rows("poiseuille_profile.csv")
    cavity_re1000([x for x in all_lines if cavity_re(x) == 1000])
    if not lines and not prof:
        return
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.6))
    if lines:
        cavity_panels(ax[0], ax[1], lines, 100)
    # u_max from the exact profile at the final time (steady: F L^2 / (8 nu))
    umax = max((num(x["u_exact"]) for x in prof), default=1.0) or 1.0
    for n in sorted({int(x["rows_between_walls"]) for x in prof}):
        xs = [x for x in prof if int(x["rows_between_walls"]) == n]
        ax[2].plot([num(x["u"]) / umax for x in xs], [num(x["y"]) for x in xs], ".", ms=4,
                   label=f"sph2d, {n} rows, t = {num(xs[0]['t']):g}")
    if prof:
        y = np.linspace(0, 1, 101)
        ax[2].plot(4 * y * (1 - y), y, "k-", lw=1, label="exact steady u = 4 u_max y (1 - y)")
        ax[2].set_xlabel("u / u_max"); ax[2].set_ylabel("y / L")
        ax[2].set_title(f"Poiseuille flow at t = {max(num(x['t']) for x in prof):g}"); ax[2].legend(fontsize=8)
    save(fig, "walls.png")


for f in (tg, tg_viscous, wave, convergence, conservation, stability, stability_methods, failures, work_precision,
          walls):
    try:
        f()
    except Exception as e:  # a chart that cannot be drawn must not hide the others
        print(f"plots.py: {f.__name__}: {e}", file=sys.stderr)
        raise
