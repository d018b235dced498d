"""The validation experiments: each runs sph-render and writes its CSVs.

Every function takes (runner, cfg, outdir) and writes outdir/<name>.csv files; nothing here
plots or formats the report (plots.py, report.py read the CSVs).
"""
import math

import numpy as np

from common import (INTEGRATORS, ROOT, SCENES, VISCOSITY, load_dump, match_states, nearest_neighbour, num,
                    tg_exact_speed, tg_l1, write_csv)

# The studies below vary the assignment's plain method; the default scene (taylor_green.toml:
# shifting and the Wendland C2 kernel) is measured in docs/validation/kernels_and_diffusion.md.
TG = SCENES / "taylor_green_plain.toml"
TG_SHIFTED = SCENES / "taylor_green_shifted.toml"
WAVE = SCENES / "standing_wave.toml"
RANDOM = SCENES / "random_flow.toml"
TGV = SCENES / "taylor_green_viscous.toml"


def spacing(n):
    return f"particles.spacing={1.0 / n!r}"


def kinetic_ratio(run, t):
    return run.value_at("kinetic_energy", t) / run.diag["kinetic_energy"][0]


def tg_metrics(run, times):
    """KE(t)/KE(0) and L1 at each time (nan where the run did not get there)."""
    out = {}
    for t in times:
        td, dump = run.dump_at(t)
        ok = dump is not None and abs(td - t) <= 0.01 * t + 1e-12
        out[t] = (kinetic_ratio(run, t), tg_l1(dump) if ok else float("nan"), td if ok else float("nan"))
    return out


def tg_dump_every(runner, sets, first_time):
    dt, _ = runner.probe_dt(TG, sets)
    return max(1, round(first_time / dt))


# ---------------------------------------------------------------- 1. Taylor-Green
def taylor_green(runner, cfg, outdir):
    """Default method at each resolution to t = 2; KE ratio and L1 at t = 0.5, 1, 2."""
    times = cfg["tg_times"]
    specs = []
    for n in cfg["tg_resolutions"]:
        sets = [spacing(n), "output.csv_every=1"]
        k = tg_dump_every(runner, sets, times[0])
        specs.append((f"n{n}", TG, dict(sets=sets, t_end=times[-1], dump_every=k)))
    runs = runner.run_many("taylor_green", specs)
    rows = []
    for n in cfg["tg_resolutions"]:
        r = runs[f"n{n}"]
        m = tg_metrics(r, times)
        for t in times:
            ke, l1, td = m[t]
            rows.append(dict(particles=n * n, n=n, t=t, dump_time=td, ke_ratio=ke, l1=l1,
                             status=r.status, wall_s=r.wall, steps=r.summary["steps"],
                             integrator=r.scene["time"]["integrator"], cfl=r.scene["time"]["cfl"],
                             h_over_dx=r.scene["particles"]["h_over_dx"],
                             eos=r.scene["fluid"]["eos"]))
    write_csv(outdir / "tg_resolution.csv", rows,
              ["n", "particles", "t", "dump_time", "ke_ratio", "l1", "status", "wall_s", "steps",
               "integrator", "cfl", "h_over_dx", "eos"])
    # KE(t) curves of each resolution
    curves = []
    for n in cfg["tg_resolutions"]:
        d = runs[f"n{n}"].diag
        idx = np.unique(np.linspace(0, len(d["time"]) - 1, 400).astype(int))
        for i in idx:
            curves.append(dict(n=n, time=d["time"][i], ke_ratio=d["kinetic_energy"][i] / d["kinetic_energy"][0]))
    write_csv(outdir / "tg_ke_curves.csv", curves, ["n", "time", "ke_ratio"])


def tg_variants(runner, cfg, outdir):
    """Smoothing length, EOS and lattice jitter on the default integrator, at the first
    resolution and t up to 1: what the physics options do to accuracy."""
    n = cfg["tg_resolutions"][0]
    t_end = cfg["wp_t_end"]
    specs = []
    # eos "isothermal_pb" is (S-15) with its background pressure c^2 rho0 subtracted in the
    # momentum equation (fluid.background_pressure = 100, the shipped default).
    for hdx in cfg["tg_hdx"]:
        for lattice in ("square", "hex"):
            for eos in ("isothermal", "isothermal_pb", "tait"):
                for jitter in ((0.0, 0.1) if lattice == "square" else (0.0,)):
                    pb = 100.0 if eos == "isothermal_pb" else 0.0
                    real_eos = "tait" if eos == "tait" else "isothermal"
                    sets = [spacing(n), f"particles.h_over_dx={hdx}", f"particles.lattice={lattice}",
                            f"fluid.eos={real_eos}", f"fluid.gamma={7.0 if eos == 'tait' else 1.0}",
                            f"fluid.background_pressure={pb}", f"particles.jitter={jitter}"]
                    k = tg_dump_every(runner, sets, cfg["tg_times"][0])
                    specs.append((f"hdx{hdx}_{lattice}_{eos}_j{jitter}", TG,
                                  dict(sets=sets, t_end=t_end, dump_every=k)))
    runs = runner.run_many("tg_variants", specs)
    rows = []
    for name, r in runs.items():
        m = tg_metrics(r, [t for t in cfg["tg_times"] if t <= t_end])
        for t, (ke, l1, td) in m.items():
            eos = r.scene["fluid"]["eos"]
            if eos == "isothermal" and r.scene["fluid"].get("background_pressure", 0.0) > 0:
                eos = "isothermal_pb"
            rows.append(dict(n=n, h_over_dx=r.scene["particles"]["h_over_dx"],
                             lattice=r.scene["particles"]["lattice"], eos=eos,
                             jitter=r.scene["particles"]["jitter"], t=t, ke_ratio=ke, l1=l1,
                             status=r.status, wall_s=r.wall))
    write_csv(outdir / "tg_variants.csv", rows,
              ["n", "h_over_dx", "lattice", "eos", "jitter", "t", "ke_ratio", "l1", "status",
               "wall_s"])


# Particle shifting (docs/NUMERICS.md "Particle shifting"): taylor_green_shifted.toml and the
# settings it was chosen from, each one --set away from it. (name, what differs, sets)
SHIFT_VARIANTS = [
    ("plain", "the same lattice", ["shifting.coefficient=0"]),
    ("shifted", "the scene", []),
    ("uncorrected", "changed: no velocity correction", ["shifting.correct_velocity=false"]),
    ("a2", "changed: A", ["shifting.coefficient=2"]),
    ("a4", "changed: A, Sun et al.'s", ["shifting.coefficient=4"]),
    ("jitter0.1", "changed: jitter", ["particles.jitter=0.1"]),
    ("nojitter", "changed: jitter", ["particles.jitter=0"]),
    ("hdx1.5", "changed: h/dx", ["particles.h_over_dx=1.5"]),
]


def tg_shifting(runner, cfg, outdir):
    """taylor_green_shifted.toml (hex, h/dx 2, jitter 0.1, A = 2) against the same lattice
    unshifted and one change at a time, at each of cfg["shift_n"] to t = wp_t_end: KE ratio,
    L1 and the total energy drift (relative to E(0); shifting is not conservative)."""
    t_end = cfg["wp_t_end"]
    specs = []
    for n in cfg["shift_n"]:
        for name, _, extra in SHIFT_VARIANTS:
            sets = [spacing(n)] + extra
            dt, _ = runner.probe_dt(TG_SHIFTED, sets)
            k = max(1, round(cfg["tg_times"][0] / dt))
            specs.append((f"n{n}_{name}", TG_SHIFTED, dict(sets=sets, t_end=t_end, dump_every=k)))
    runs = runner.run_many("tg_shifting", specs)
    rows = []
    for n in cfg["shift_n"]:
        for name, label, _ in SHIFT_VARIANTS:
            r = runs[f"n{n}_{name}"]
            sc = r.scene
            e0 = r.diag["total_energy"][0]
            m = tg_metrics(r, [t for t in cfg["tg_times"] if t <= t_end])
            for t, (ke, l1, td) in m.items():
                shift = sc["shifting"]
                method = (f"shifting A {shift['coefficient']:g}, "
                          + ("Taylor-corrected" if shift["correct_velocity"] else "uncorrected")
                          if shift["coefficient"] > 0 else "no shifting")
                rows.append(dict(n=n, variant=name, label=f"{method} ({label})",
                                 coefficient=sc["shifting"]["coefficient"],
                                 correct_velocity=sc["shifting"]["correct_velocity"],
                                 lattice=sc["particles"]["lattice"],
                                 h_over_dx=sc["particles"]["h_over_dx"], jitter=sc["particles"]["jitter"],
                                 t=t, ke_ratio=ke, l1=l1,
                                 energy_drift=(r.value_at("total_energy", t) - e0) / abs(e0),
                                 status=r.status, wall_s=r.wall))
    write_csv(outdir / "tg_shifting.csv", rows,
              ["n", "variant", "label", "coefficient", "correct_velocity", "lattice", "h_over_dx",
               "jitter", "t", "ke_ratio", "l1", "energy_drift", "status", "wall_s"])


# Kernels and density diffusion (docs/NUMERICS.md "Kernels", "Density diffusion") on the plain
# scene's vortex, one --set list each, the previous default's method (shifting with the
# Wendland C2 kernel and summation density) and the default scene's, delta+-SPH (that with
# continuity density and Antuono's diffusion, from the exact pressure), also from rho0.
# (name, label, scene, sets)
WENDLAND2 = ["particles.kernel=wendland_c2", "particles.h_over_dx=2"]
CONTINUITY = ["fluid.density=continuity"]
METHOD_VARIANTS = [
    ("plain", "cubic spline h/dx 1.5 (the plain scene)", TG, []),
    ("c2", "Wendland C2 h/dx 2", TG, WENDLAND2),
    ("c4", "Wendland C4 h/dx 2.5", TG, ["particles.kernel=wendland_c4", "particles.h_over_dx=2.5"]),
    ("c2_molteni", "Wendland C2 h/dx 2, continuity, Molteni diffusion 0.1", TG,
     WENDLAND2 + CONTINUITY + ["fluid.density_diffusion=molteni"]),
    ("c2_antuono", "Wendland C2 h/dx 2, continuity, Antuono diffusion 0.1", TG,
     WENDLAND2 + CONTINUITY + ["fluid.density_diffusion=antuono"]),
    ("shifted_c2", "shifting A 3 + Wendland C2 h/dx 2, jitter 0.05, summation density "
     "(the default until 2026-12)", TG_SHIFTED, ["particles.kernel=wendland_c2"]),
    ("default_rest", "the default, its density started at rho0 (not the exact pressure's)",
     SCENES / "taylor_green.toml", ["fluid.initial_density=rest", 'initial.density=""']),
    ("default", "delta+-SPH: shifting, Wendland C2, continuity + Antuono diffusion 0.1, R 1, "
     "from the exact pressure (taylor_green.toml)", SCENES / "taylor_green.toml", []),
]


def tg_methods(runner, cfg, outdir):
    """The kernels and the density diffusion against the plain method and the default scene,
    at the work-precision chart's first resolution, leapfrog, each scene's cfl, to wp_t_end:
    KE ratio, L1, total energy drift and wall time (for the work-precision chart)."""
    n = min(cfg["wp_grid"])
    t_end = cfg["wp_t_end"]
    specs = []
    for name, _, scene, extra in METHOD_VARIANTS:
        sets = [spacing(n), "output.csv_every=1"] + extra
        dt, _ = runner.probe_dt(scene, sets)
        k = max(1, round(cfg["tg_times"][0] / dt))
        specs.append((name, scene, dict(sets=sets, t_end=t_end, dump_every=k)))
    runs = runner.run_many("tg_methods", specs)
    rows = []
    for name, label, _, _ in METHOD_VARIANTS:
        r = runs[name]
        m = tg_metrics(r, [cfg["tg_times"][0], t_end]) if r.status == "completed" else {}
        ke_first, l1_first, _ = m.get(cfg["tg_times"][0], (float("nan"),) * 3)
        ke_end, l1_end, _ = m.get(t_end, (float("nan"),) * 3)
        e0 = r.diag["total_energy"][0]
        rows.append(dict(variant=name, label=label, n=n, kernel=r.scene["particles"]["kernel"],
                         h_over_dx=r.scene["particles"]["h_over_dx"], density=r.scene["fluid"]["density"],
                         diffusion=r.scene["fluid"]["density_diffusion"],
                         shifting=r.scene["shifting"]["coefficient"], t_first=cfg["tg_times"][0],
                         ke_ratio_first=ke_first, l1_first=l1_first, t=t_end, ke_ratio=ke_end, l1=l1_end,
                         energy_drift=(r.diag["total_energy"][-1] - e0) / abs(e0), status=r.status,
                         wall_s=r.wall))
    write_csv(outdir / "tg_methods.csv", rows,
              ["variant", "label", "n", "kernel", "h_over_dx", "density", "diffusion", "shifting",
               "t_first", "ke_ratio_first", "l1_first", "t", "ke_ratio", "l1", "energy_drift", "status",
               "wall_s"])


# ---------------------------------------------------------------- 1b. viscous Taylor-Green
def tg_viscous(runner, cfg, outdir):
    """taylor_green_viscous.toml (Re = 100, the laminar viscosity of Morris et al. 1997) at each
    resolution to tgv_t_end: the KE decay rate (least-squares slope of -ln KE over every step)
    against 16 pi^2 nu, KE(t_end)/KE(0) against e^(-16 pi^2 nu t), and the L1 speed error at
    t_end (mean | |v_i| - |v_e(x_i, t)| | / mean |v_e|, v_e the steady field times
    e^(-8 pi^2 nu t)); then the observed order of L1 as the resolution doubles."""
    t_end = cfg["tgv_t_end"]
    specs = [(f"n{n}", TGV, dict(sets=[spacing(n), "output.csv_every=1"], t_end=t_end))
             for n in cfg["tgv_resolutions"]]
    runs = runner.run_many("tg_viscous", specs)
    rows, curves = [], []
    for n in cfg["tgv_resolutions"]:
        r = runs[f"n{n}"]
        nu = r.scene["fluid"]["viscosity"]["nu"]
        d = r.diag
        stride = max(1, len(d["time"]) // 200)
        curves += [dict(n=n, time=float(d["time"][k]), ke_ratio=float(d["kinetic_energy"][k] / d["kinetic_energy"][0]))
                   for k in range(0, len(d["time"]), stride)]
        rate_exact = 16 * math.pi ** 2 * nu
        row = dict(n=n, particles=r.summary["particles"], nu=nu, t=t_end, rate_exact=rate_exact,
                   status=r.status, wall_s=r.wall, steps=r.summary["steps"])
        if r.status == "completed":
            t, ke = d["time"], d["kinetic_energy"]
            rate = -float(np.polyfit(t, np.log(ke), 1)[0])
            td, dump = r.dump_at(t_end)
            fade = math.exp(-8 * math.pi ** 2 * nu * td)
            exact = tg_exact_speed(dump[:, 0], dump[:, 1]) * fade
            speed = np.hypot(dump[:, 2], dump[:, 3])
            e0 = d["total_energy"][0]
            row.update(rate=rate, rate_error=rate / rate_exact - 1, ke_ratio=float(ke[-1] / ke[0]),
                       ke_exact=math.exp(-rate_exact * float(t[-1])), dump_time=td,
                       l1=float(np.mean(np.abs(speed - exact)) / np.mean(exact)),
                       dissipated=float(d["dissipated_energy"][-1] / ke[0]),
                       energy_drift=float((d["total_energy"][-1] - e0) / ke[0]))
        rows.append(row)
    for a, b in zip(rows, rows[1:]):
        ea, eb = num(a.get("l1", "nan")), num(b.get("l1", "nan"))
        b["order_l1"] = (math.log(ea / eb) / math.log(b["n"] / a["n"])) if ea > 0 and eb > 0 else float("nan")
    write_csv(outdir / "tg_viscous.csv", rows,
              ["n", "particles", "nu", "t", "dump_time", "rate_exact", "rate", "rate_error", "ke_ratio",
               "ke_exact", "l1", "order_l1", "dissipated", "energy_drift", "status", "wall_s", "steps"])
    write_csv(outdir / "tg_viscous_curves.csv", curves, ["n", "time", "ke_ratio"])


# ---------------------------------------------------------------- 2. standing wave
def wave_period(run):
    """Period from the kinetic energy, which oscillates with half the wave's period:
    parabolic-refined local minima of KE(t); T = 2 (t_last - t_first) / (minima - 1)."""
    d = run.diag
    t, ke = d["time"], d["kinetic_energy"]
    mins = []
    for i in range(1, len(ke) - 1):
        if ke[i] < ke[i - 1] and ke[i] <= ke[i + 1] and ke[i] < 0.5 * ke[0]:
            a, b, c = ke[i - 1], ke[i], ke[i + 1]
            den = a - 2 * b + c
            off = 0.5 * (a - c) / den if den > 0 else 0.0
            mins.append(t[i] + off * (t[i + 1] - t[i - 1]) / 2)
    if len(mins) < 2:
        return float("nan")
    return 2 * (mins[-1] - mins[0]) / (len(mins) - 1)


def standing_wave(runner, cfg, outdir):
    specs = []
    for ppw in cfg["wave_ppw"]:
        for eos in ("isothermal", "tait"):
            for hdx in cfg["wave_hdx"]:
                sets = [f"particles.spacing={1.0 / ppw!r}", f"particles.h_over_dx={hdx}",
                        f"fluid.eos={eos}", f"fluid.gamma={7.0 if eos == 'tait' else 1.0}",
                        "output.csv_every=1"]
                specs.append((f"ppw{ppw}_{eos}_hdx{hdx}", WAVE, dict(sets=sets)))
    runs = runner.run_many("standing_wave", specs)
    rows = []
    for name, r in runs.items():
        fl = r.scene["fluid"]
        c, g = fl["sound_speed"], fl["gamma"]
        cs = c / math.sqrt(g) if fl["eos"] == "isothermal" else c  # sqrt(dp/drho) at rho0
        expected = r.scene["domain"]["size"][0] / cs
        period = wave_period(r) if r.status == "completed" else float("nan")
        rows.append(dict(ppw=round(r.scene["domain"]["size"][0] / r.scene["particles"]["spacing"]),
                         eos=fl["eos"], gamma=g, h_over_dx=r.scene["particles"]["h_over_dx"],
                         expected_period=expected, period=period,
                         error=period / expected - 1, status=r.status))
    rows.sort(key=lambda r: (r["ppw"], r["eos"], r["h_over_dx"]))
    write_csv(outdir / "wave_period.csv", rows,
              ["ppw", "eos", "gamma", "h_over_dx", "expected_period", "period", "error", "status"])


# ---------------------------------------------------------------- 3. convergence in dt
def convergence_dt(runner, cfg, outdir):
    """Each integrator against its own tiny-step reference, as dt halves (Taylor-Green)."""
    n, t_end = cfg["conv_n"], cfg["conv_t_end"]
    cfls = cfg["conv_cfls"]
    ref_cfl = cfls[-1] / cfg["conv_ref_factor"]
    specs = []
    for integ in INTEGRATORS:
        for cfl in cfls + [ref_cfl]:
            sets = [spacing(n), f"time.integrator={integ}", f"time.cfl={cfl!r}", "output.csv_every=50"]
            specs.append((f"{integ}_cfl{cfl:g}", TG, dict(sets=sets, t_end=t_end)))
    runs = runner.run_many("convergence_dt", specs)
    rows = []
    for integ in INTEGRATORS:
        ref = runs[f"{integ}_cfl{ref_cfl:g}"]
        ref_state = ref.dump_at(t_end)[1]
        prev = None
        for cfl in cfls:
            r = runs[f"{integ}_cfl{cfl:g}"]
            dx = 1.0 / n
            row = dict(integrator=integ, cfl=cfl, dt=r.summary["last_dt"] if r.status != "completed" else None,
                       ref_cfl=ref_cfl, status=r.status)
            dt_nominal = cfl * r.scene["particles"]["h_over_dx"] * dx / r.scene["fluid"]["sound_speed"]
            row["dt"] = dt_nominal
            if r.status == "completed" and ref.status == "completed":
                state = r.dump_at(t_end)[1]
                idx, dist = match_states(state, ref_state, 1.0)
                dv = np.hypot(state[:, 2] - ref_state[idx, 2], state[:, 3] - ref_state[idx, 3])
                row["pos_err"] = float(np.sqrt(np.mean(dist ** 2)) / dx)
                row["vel_err"] = float(np.sqrt(np.mean(dv ** 2)))
                row["max_match_dist"] = float(dist.max() / dx)
            else:
                row["pos_err"] = row["vel_err"] = row["max_match_dist"] = float("nan")
            if prev is not None and prev["vel_err"] > 0 and row["vel_err"] > 0:
                row["order_vel"] = math.log2(prev["vel_err"] / row["vel_err"]) / math.log2(prev["cfl"] / cfl)
                row["order_pos"] = math.log2(prev["pos_err"] / row["pos_err"]) / math.log2(prev["cfl"] / cfl)
            rows.append(row)
            prev = row
    write_csv(outdir / "convergence_dt.csv", rows,
              ["integrator", "cfl", "dt", "ref_cfl", "status", "pos_err", "vel_err", "max_match_dist",
               "order_pos", "order_vel"])


def convergence_resolution(outdir):
    """Observed order of the Taylor-Green L1 error as resolution doubles (from tg_resolution.csv)."""
    from common import read_csv
    rows = read_csv(outdir / "tg_resolution.csv")
    out = []
    by_t = {}
    for r in rows:
        by_t.setdefault(num(r["t"]), []).append(r)
    for t, rs in sorted(by_t.items()):
        rs.sort(key=lambda r: int(r["n"]))
        for a, b in zip(rs, rs[1:]):
            ea, eb = num(a["l1"]), num(b["l1"])
            ka, kb = 1 - num(a["ke_ratio"]), 1 - num(b["ke_ratio"])
            out.append(dict(t=t, n_from=a["n"], n_to=b["n"], l1_from=ea, l1_to=eb,
                            order_l1=math.log(ea / eb) / math.log(int(b["n"]) / int(a["n"])) if ea > 0 and eb > 0 else float("nan"),
                            order_ke_loss=math.log(ka / kb) / math.log(int(b["n"]) / int(a["n"])) if ka > 0 and kb > 0 else float("nan")))
    write_csv(outdir / "convergence_resolution.csv", out,
              ["t", "n_from", "n_to", "l1_from", "l1_to", "order_l1", "order_ke_loss"])


# ---------------------------------------------------------------- 4. conservation
def conservation(runner, cfg, outdir):
    specs = []
    for scene_name, scene, t_end in (("random_flow", RANDOM, cfg["cons_t_random"]),
                                     ("taylor_green", TG, cfg["cons_t_tg"])):
        for integ in INTEGRATORS:
            for visc, vsets in VISCOSITY.items():
                sets = [f"time.integrator={integ}", "time.cfl=0.25", "output.csv_every=1"] + vsets
                if scene_name == "taylor_green":
                    sets.append(spacing(cfg["tg_resolutions"][0]))
                specs.append((f"{scene_name}_{integ}_{visc}", scene, dict(sets=sets, t_end=t_end)))
    runs = runner.run_many("conservation", specs)
    curves, summary = [], []
    for name, r in runs.items():
        scene_name = name.split("_")[0] + "_" + name.split("_")[1]
        integ = r.scene["time"]["integrator"]
        visc = "av" if r.scene["fluid"]["viscosity"]["alpha"] > 0 else "inviscid"
        d = r.diag
        ke0 = d["kinetic_energy"][0]
        first = r.dump_at(0.0)[1]
        mass = 2 * ke0 / np.sum(first[:, 2] ** 2 + first[:, 3] ** 2)  # equal masses
        pscale = mass * np.sum(np.hypot(first[:, 2], first[:, 3]))
        e0 = d["total_energy"][0]
        drift = (d["total_energy"] - e0) / ke0
        drift_nodiss = (d["total_energy"] - d["dissipated_energy"] - e0) / ke0
        mom = np.hypot(d["momentum_x"] - d["momentum_x"][0], d["momentum_y"] - d["momentum_y"][0]) / pscale
        idx = np.unique(np.linspace(0, len(d["time"]) - 1, 300).astype(int))
        for i in idx:
            curves.append(dict(scene=scene_name, integrator=integ, viscosity=visc, time=d["time"][i],
                               energy_drift=drift[i], energy_drift_without_dissipated=drift_nodiss[i],
                               dissipated=d["dissipated_energy"][i] / ke0, momentum_drift=mom[i]))
        summary.append(dict(scene=scene_name, integrator=integ, viscosity=visc, status=r.status,
                            t_reached=d["time"][-1], max_abs_energy_drift=float(np.max(np.abs(drift))),
                            final_energy_drift=float(drift[-1]),
                            final_drift_without_dissipated=float(drift_nodiss[-1]),
                            dissipated=float(d["dissipated_energy"][-1] / ke0),
                            max_momentum_drift=float(np.max(mom))))
    write_csv(outdir / "conservation_curves.csv", curves,
              ["scene", "integrator", "viscosity", "time", "energy_drift",
               "energy_drift_without_dissipated", "dissipated", "momentum_drift"])
    summary.sort(key=lambda r: (r["scene"], INTEGRATORS.index(r["integrator"]), r["viscosity"]))
    write_csv(outdir / "conservation.csv", summary,
              ["scene", "integrator", "viscosity", "status", "t_reached", "max_abs_energy_drift",
               "final_energy_drift", "final_drift_without_dissipated", "dissipated", "max_momentum_drift"])


# ---------------------------------------------------------------- stability map
def classify(run, threshold):
    """stable | energy_growth | diverged. Energy: |E(t) - E(0)| / KE(0) with E including
    the dissipated heat, and KE(t)/KE(0), both must stay within `threshold`."""
    if run.status == "diverged":
        return "diverged", float("nan")
    d = run.diag
    ke0 = d["kinetic_energy"][0]
    drift = np.max(np.abs(d["total_energy"] - d["total_energy"][0])) / ke0
    ke_growth = np.max(d["kinetic_energy"]) / ke0 - 1
    worst = max(drift, ke_growth)
    return ("stable" if worst <= threshold else "energy_growth"), float(worst)


def stability_limits(rows, first, groups):
    """Per (rows[first], viscosity) group, in cfl order: the largest cfl below which every
    cfl swept is stable, the first that is not, and how it fails."""
    limits = []
    for a, visc in groups:
        xs = [r for r in rows if r[first] == a and r["viscosity"] == visc]
        first_bad = next((r for r in xs if r["state"] != "stable"), None)
        stable = xs[:xs.index(first_bad)] if first_bad else xs
        limits.append({first: a, "viscosity": visc,
                       "largest_stable_cfl": stable[-1]["cfl"] if stable else "none",
                       "first_unstable_cfl": first_bad["cfl"] if first_bad else "none",
                       "failure": first_bad["state"] if first_bad else ""})
    return limits


def stability(runner, cfg, outdir):
    n, t_end = cfg["stab_n"], cfg["stab_t_end"]
    specs = []
    for integ in INTEGRATORS:
        for visc, vsets in VISCOSITY.items():
            for cfl in cfg["stab_cfls"]:
                sets = [spacing(n), f"time.integrator={integ}", f"time.cfl={cfl!r}",
                        "output.csv_every=1"] + vsets
                specs.append((f"{integ}_{visc}_cfl{cfl:g}", TG, dict(sets=sets, t_end=t_end)))
    runs = runner.run_many("stability", specs)
    rows = []
    for integ in INTEGRATORS:
        for visc in VISCOSITY:
            for cfl in cfg["stab_cfls"]:
                r = runs[f"{integ}_{visc}_cfl{cfl:g}"]
                state, worst = classify(r, cfg["stab_threshold"])
                rows.append(dict(integrator=integ, viscosity=visc, cfl=cfl, state=state,
                                 energy_error=worst, t_reached=r.diag["time"][-1],
                                 message=r.summary.get("message", "")))
    write_csv(outdir / "stability.csv", rows,
              ["integrator", "viscosity", "cfl", "state", "energy_error", "t_reached", "message"])
    limits = stability_limits(rows, "integrator", [(i, v) for i in INTEGRATORS for v in VISCOSITY])
    write_csv(outdir / "stability_limits.csv", limits,
              ["integrator", "viscosity", "largest_stable_cfl", "first_unstable_cfl", "failure"])


# The methods of the stability map by method (issue 16): each a --set list on the plain
# scene (taylor_green_plain.toml), or the default scene itself.
STABILITY_METHODS = {
    "plain (spline h/dx 1.5, summation)": (TG, []),
    "Wendland C2 h/dx 2": (TG, ["particles.kernel=\"wendland_c2\"", "particles.h_over_dx=2.0"]),
    "continuity + Molteni diffusion": (TG, ["fluid.density=\"continuity\"", "fluid.initial_density=\"rest\"",
                                            "fluid.density_diffusion=\"molteni\""]),
    "shifting, Wendland C2, summation (the default until 2026-12)":
        (TG_SHIFTED, ["particles.kernel=\"wendland_c2\""]),
    "default (delta+-SPH: shifting, continuity + Antuono diffusion)": (SCENES / "taylor_green.toml", []),
}


def stability_methods(runner, cfg, outdir):
    """The stability map of leapfrog (the scenes' integrator) over cfl for each method of
    STABILITY_METHODS, inviscid and with artificial viscosity: the kernel, the density
    diffusion and the default scene's shifting beside the plain method (classify() as in
    stability())."""
    n, t_end = cfg["stab_n"], cfg["stab_t_end"]
    specs, keys = [], []
    for k, (method, (scene, msets)) in enumerate(STABILITY_METHODS.items()):
        for visc, vsets in VISCOSITY.items():
            for cfl in cfg["stab_cfls"]:
                name = f"m{k}_{visc}_cfl{cfl:g}"
                sets = [spacing(n), "time.integrator=leapfrog", f"time.cfl={cfl!r}", "output.csv_every=1"] + \
                    msets + vsets
                specs.append((name, scene, dict(sets=sets, t_end=t_end)))
                keys.append((method, visc, cfl, name))
    runs = runner.run_many("stability_methods", specs)
    rows = []
    for method, visc, cfl, name in keys:
        r = runs[name]
        state, worst = classify(r, cfg["stab_threshold"])
        rows.append(dict(method=method, viscosity=visc, cfl=cfl, state=state, energy_error=worst,
                         t_reached=r.diag["time"][-1], wall_s=r.wall, message=r.summary.get("message", "")))
    write_csv(outdir / "stability_methods.csv", rows,
              ["method", "viscosity", "cfl", "state", "energy_error", "t_reached", "wall_s", "message"])
    limits = stability_limits(rows, "method", [(m, v) for m in STABILITY_METHODS for v in VISCOSITY])
    write_csv(outdir / "stability_methods_limits.csv", limits,
              ["method", "viscosity", "largest_stable_cfl", "first_unstable_cfl", "failure"])


# ---------------------------------------------------------------- failure modes
def failures(runner, cfg, outdir):
    """Each known failure and its signature, beside the run that does not fail."""
    n = cfg["fail_n"]
    # The failures are shown on the plain method: square lattice, no background-pressure
    # subtraction (the shipped Taylor-Green scene turns both cures on).
    base = [spacing(n), "output.csv_every=1", "particles.lattice=square",
            "fluid.background_pressure=0"]
    t = cfg["fail_t_end"]
    rest = ["initial.u=0", "initial.v=0", "particles.jitter=0.001"]
    cases = {
        # name: (group, label, sets, t_end)
        "euler": ("euler_energy", "euler", base + ["time.integrator=euler", "time.cfl=0.1"], t),
        "leapfrog": ("euler_energy", "leapfrog", base + ["time.integrator=leapfrog", "time.cfl=0.1"], t),
        "tait": ("tensile", "tait (p < 0 in the vortex cores)", base + ["fluid.eos=tait", "fluid.gamma=7", "particles.h_over_dx=1.2"], t),
        "isothermal": ("tensile", "isothermal (p > 0 everywhere)", base + ["fluid.eos=isothermal", "particles.h_over_dx=1.2"], t),
        "hdx2.5": ("pairing", "h/dx = 2.5", base + ["particles.h_over_dx=2.5", "particles.jitter=0.05"], t),
        "hdx1.2j": ("pairing", "h/dx = 1.2", base + ["particles.h_over_dx=1.2", "particles.jitter=0.05"], t),
        "rest1.3": ("lattice_rest", "h/dx = 1.3", base + rest + ["particles.h_over_dx=1.3"], t),
        "rest1.2": ("lattice_rest", "h/dx = 1.2", base + rest + ["particles.h_over_dx=1.2"], t),
        "rest1.3pb": ("lattice_rest", "h/dx = 1.3, background pressure subtracted",
                      base + rest + ["particles.h_over_dx=1.3", "fluid.background_pressure=100"], t),
    }
    specs = []
    for name, (_, _, sets, te) in cases.items():
        dt, _ = runner.probe_dt(TG, sets)
        k = max(1, round(te / 8 / dt))
        specs.append((name, TG, dict(sets=sets, t_end=te, dump_every=k)))
    runs = runner.run_many("failures", specs)
    curves, snaps, summary = [], [], []
    for name, (group, label, _, te) in cases.items():
        r = runs[name]
        d = r.diag
        ke0 = d["kinetic_energy"][0]
        dx = 1.0 / n
        nn_by_time = {}
        for step, path in sorted(r.dumps().items()):
            td, dump = r.dump_at(float(d["time"][np.searchsorted(d["step"], step)]))
            nn = nearest_neighbour(dump[:, :2], 1.0) / dx
            nn_by_time[td] = nn
        idx = np.unique(np.linspace(0, len(d["time"]) - 1, 300).astype(int))
        for i in idx:
            curves.append(dict(case=name, group=group, label=label, time=d["time"][i],
                               ke_ratio=d["kinetic_energy"][i] / ke0 if ke0 > 0 else float("nan"),
                               energy_drift=(d["total_energy"][i] - d["total_energy"][0]) / (ke0 if ke0 > 0 else 1.0),
                               max_speed=d["max_speed"][i], density_min=d["density_min"][i],
                               density_max=d["density_max"][i]))
        for td, nn in sorted(nn_by_time.items()):
            snaps.append(dict(case=name, group=group, label=label, time=td, nn_min=float(nn.min()),
                              frac_paired=float(np.mean(nn < 0.5))))
        tf, final = r.dump_at(d["time"][-1])
        last_nn = nn_by_time[max(nn_by_time)]
        summary.append(dict(case=name, group=group, label=label, status=r.status, t_reached=d["time"][-1],
                            ke_ratio_end=d["kinetic_energy"][-1] / ke0 if ke0 > 0 else float("nan"),
                            max_energy_drift=float(np.max(np.abs(d["total_energy"] - d["total_energy"][0]))) / (ke0 if ke0 > 0 else 1.0),
                            max_speed_end=d["max_speed"][-1], nn_min_end=float(last_nn.min()),
                            frac_paired_end=float(np.mean(last_nn < 0.5)),
                            final_dump=str(r.dumps()[max(r.dumps())])))
    write_csv(outdir / "failure_curves.csv", curves,
              ["case", "group", "label", "time", "ke_ratio", "energy_drift", "max_speed", "density_min", "density_max"])
    write_csv(outdir / "failure_pairs.csv", snaps, ["case", "group", "label", "time", "nn_min", "frac_paired"])
    write_csv(outdir / "failures.csv", summary,
              ["case", "group", "label", "status", "t_reached", "ke_ratio_end", "max_energy_drift",
               "max_speed_end", "nn_min_end", "frac_paired_end", "final_dump"])


# ---------------------------------------------------------------- work-precision
def work_precision(runner, cfg, outdir):
    t_end = cfg["wp_t_end"]
    t_first = cfg["tg_times"][0]
    specs = []
    for n, cfls in cfg["wp_grid"].items():
        for integ in INTEGRATORS:
            for cfl in cfls:
                sets = [spacing(n), f"time.integrator={integ}", f"time.cfl={cfl!r}", "output.csv_every=10"]
                k = tg_dump_every(runner, sets, t_first)
                specs.append((f"n{n}_{integ}_cfl{cfl:g}", TG, dict(sets=sets, t_end=t_end, dump_every=k)))
    runs = runner.run_many("work_precision", specs)
    rows = []
    for name, r in runs.items():
        m = tg_metrics(r, [t_first, t_end]) if r.status == "completed" else {}
        n = round(1.0 / r.scene["particles"]["spacing"])
        ke_end, l1_end, _ = m.get(t_end, (float("nan"),) * 3)
        ke_first, l1_first, _ = m.get(t_first, (float("nan"),) * 3)
        rows.append(dict(code="sph2d", method=r.scene["time"]["integrator"], n=n, particles=n * n,
                         cfl=r.scene["time"]["cfl"], status=r.status, wall_s=r.wall,
                         force_evaluations=r.force_evaluations, steps=r.summary["steps"],
                         l1=l1_end, ke_ratio=ke_end, l1_first=l1_first, ke_ratio_first=ke_first,
                         t_first=t_first, threads=r.summary["threads"]))
    rows.sort(key=lambda r: (r["n"], INTEGRATORS.index(r["method"]), r["cfl"]))
    write_csv(outdir / "work_precision.csv", rows, WP_FIELDS)


WP_FIELDS = ["code", "method", "n", "particles", "cfl", "status", "wall_s", "force_evaluations",
             "steps", "l1", "ke_ratio", "l1_first", "ke_ratio_first", "t_first", "threads"]


# ---------------------------------------------------------------- PySPH side by side
PYSPH_CASES = [("wcsph", 0.0), ("wcsph", 0.1), ("edac", 0.0), ("edac", 0.1)]


def pysph_status(python):
    """None when PySPH imports, else the reason it does not."""
    import subprocess
    p = subprocess.run([python, "-c", "import pysph.examples.taylor_green"], capture_output=True, text=True)
    return None if p.returncode == 0 else (p.stderr.strip().splitlines() or ["import failed"])[-1]


def pysph(runner, cfg, outdir, python):
    """PySPH's own pysph.examples.taylor_green, --re 1e15 (inviscid limit), wcsph and edac,
    with and without --perturb 0.1, at the first resolution, to t = 1. Its results.npz
    holds KE and the same L1 (mean | |v| - |v_e| | / mean |v_e|) at each output; the run
    time is its info file's cpu_time (the solver loop, without the Cython compilation)."""
    import json
    import subprocess
    from concurrent.futures import ThreadPoolExecutor
    reason = pysph_status(python)
    fields = WP_FIELDS + ["note"]
    if reason is not None:
        write_csv(outdir / "pysph.csv", [dict(code="pysph", status="unavailable", note=reason)], fields)
        return
    n = cfg["tg_resolutions"][0]
    t_end, t_first = cfg["wp_t_end"], cfg["tg_times"][0]
    dt = 0.25 * (1.0 / n) / 11.0  # the example's dt: 0.25 h0 / (c0 + U), hdx = 1, c0 = 10
    pfreq = max(1, round(t_first / dt))
    # compile every scheme's kernels once, serially, before the timed runs
    def cmd(scheme, perturb, out, tf):
        c = [python, "-m", "pysph.examples.taylor_green", "--re", "1e15", "--scheme", scheme,
             "--nx", str(n), "--tf", repr(tf), "--pfreq", str(pfreq), "-d", str(out), "-q"]
        if perturb > 0:
            c += ["--perturb", repr(perturb)]
        return c
    for scheme in ("wcsph", "edac"):
        out = runner.workdir / "pysph" / f"warm_{scheme}"
        subprocess.run(cmd(scheme, 0.0, out, dt * 2), capture_output=True, text=True)

    def one(case):
        scheme, perturb = case
        out = runner.workdir / "pysph" / f"{scheme}_p{perturb:g}"
        c = cmd(scheme, perturb, out, t_end)
        from common import display_command
        runner.commands.append(("pysph", display_command(c)))
        p = subprocess.run(c, capture_output=True, text=True)
        row = dict(code="pysph", method=f"{scheme}" + (f" perturb {perturb:g}" if perturb else ""),
                   n=n, particles=n * n, cfl="", threads=1, t_first=t_first)
        if p.returncode != 0:
            row.update(status="failed", note=(p.stderr.strip().splitlines() or ["?"])[-1])
            return row
        res = np.load(out / "results.npz")
        info = json.loads((out / "taylor_green.info").read_text())
        t, ke, l1 = res["t"], res["ke"], res["l1"]
        def at(tt, arr):
            i = int(np.argmin(np.abs(t - tt)))
            return float(arr[i]) if abs(t[i] - tt) < 0.01 else float("nan")
        evals = 0
        with open(out / "profile_info.csv") as f:
            for line in f.readlines()[1:]:
                parts = line.strip().split(",")
                if len(parts) >= 5 and (parts[2].startswith("acceleration_eval") or parts[2] == "Integrator.initial_acceleration"):
                    evals += int(parts[3])
        row.update(status="completed", wall_s=info.get("cpu_time", float("nan")), force_evaluations=evals,
                   steps=round(t_end / dt), l1=at(t_end, l1), ke_ratio=at(t_end, ke / ke[0]),
                   l1_first=at(t_first, l1), ke_ratio_first=at(t_first, ke / ke[0]),
                   note="pysph.examples.taylor_green, quintic spline, hdx 1, own integrator")
        return row
    with ThreadPoolExecutor(max_workers=runner.jobs) as pool:
        rows = list(pool.map(one, PYSPH_CASES))
    runner.log(f"  pysph: {len(rows)} runs")
    write_csv(outdir / "pysph.csv", rows, fields)


PYSPH_VISCOUS_SCHEMES = ["wcsph", "tvf", "edac"]


def pysph_viscous(runner, cfg, outdir, python):
    """PySPH's own pysph.examples.taylor_green at Re = 100 (its default), the case of
    tg_viscous, with its wcsph, tvf (Adami et al. 2013) and edac schemes at tg_viscous's
    resolutions up to 100^2 (200^2 would take hours), to tgv_t_end: the decay rate (least-squares slope of -ln KE over its outputs),
    KE(t)/KE(0) and its L1 (the same definition as tg_viscous) at t_end, and the info file's
    cpu_time."""
    import json
    import subprocess
    from concurrent.futures import ThreadPoolExecutor
    fields = ["scheme", "n", "particles", "t", "rate_exact", "rate", "rate_error", "ke_ratio", "l1",
              "status", "cpu_s", "note"]
    reason = pysph_status(python)
    if reason is not None:
        write_csv(outdir / "pysph_viscous.csv", [dict(scheme="-", status="unavailable", note=reason)], fields)
        return
    t_end = cfg["tgv_t_end"]
    rate_exact = 16 * math.pi ** 2 / 100.0
    cases = [(scheme, n) for n in cfg["tgv_resolutions"] if n <= 100 for scheme in PYSPH_VISCOUS_SCHEMES]

    def cmd(scheme, n, out, tf):
        return [python, "-m", "pysph.examples.taylor_green", "--re", "100", "--scheme", scheme,
                "--nx", str(n), "--tf", repr(tf), "--pfreq", "100", "-d", str(out), "-q"]
    for scheme in PYSPH_VISCOUS_SCHEMES:  # compile each scheme's kernels once, serially
        subprocess.run(cmd(scheme, 20, runner.workdir / "pysph_viscous" / f"warm_{scheme}", 0.01),
                       capture_output=True, text=True)

    def one(case):
        scheme, n = case
        out = runner.workdir / "pysph_viscous" / f"{scheme}_n{n}"
        c = cmd(scheme, n, out, t_end)
        from common import display_command
        runner.commands.append(("pysph_viscous", display_command(c)))
        p = subprocess.run(c, capture_output=True, text=True)
        row = dict(scheme=scheme, n=n, particles=n * n, t=t_end, rate_exact=rate_exact)
        if p.returncode != 0:
            row.update(status="failed", note=(p.stderr.strip().splitlines() or ["?"])[-1])
            return row
        res = np.load(out / "results.npz")
        info = json.loads((out / "taylor_green.info").read_text())
        t, ke, l1 = res["t"], res["ke"], res["l1"]
        rate = -float(np.polyfit(t, np.log(ke), 1)[0])
        row.update(status="completed", rate=rate, rate_error=rate / rate_exact - 1,
                   ke_ratio=float(ke[-1] / ke[0]), l1=float(l1[-1]), cpu_s=info.get("cpu_time", float("nan")),
                   note=f"pysph.examples.taylor_green --re 100, t = {float(t[-1]):.4g}")
        return row
    with ThreadPoolExecutor(max_workers=runner.jobs) as pool:
        rows = list(pool.map(one, cases))
    runner.log(f"  pysph_viscous: {len(rows)} runs")
    write_csv(outdir / "pysph_viscous.csv", rows, fields)



# ---------------------------------------------------------------- walls (Adami et al. 2012)
HYDRO = SCENES / "hydrostatic_repulsive.toml"
HYDRO_ADAMI = SCENES / "hydrostatic.toml"
POISEUILLE = SCENES / "poiseuille.toml"
CAVITY = SCENES / "lid_driven_cavity.toml"
GHIA = ROOT / "docs" / "validation" / "ghia_1982.csv"


def tank_metrics(dump, dx, generalised, H=0.1, g=9.81, rho0=1000.0):
    """The hydrostatic tank's state: mean |p - rho0 g d| over the particles deeper than
    0.2 H and the largest |p - rho0 g d| below the surface row (over rho0 g H), the largest
    speed (over sqrt(g H)), and the lowest row's height over dx. d is the depth below the
    free surface: dx/2 above the highest particle with generalised walls (their lattice's
    cells are dx wide around the sites), at the highest particle with the repulsive ones (the
    definition of docs/validation/kernels_and_diffusion.md)."""
    y, p = dump[:, 1], dump[:, 5]
    surface = y.max() + (0.5 * dx if generalised else 0.0)
    d = surface - y
    dev = (p - rho0 * g * d) / (rho0 * g * H)
    deep = d > 0.2 * H
    below = y < y.max() - 0.5 * dx
    return dict(pressure_error=float(np.mean(np.abs(dev[deep]))), pressure_bias=float(np.mean(dev[deep])),
                pressure_max=float(np.max(np.abs(dev[below]))),
                speed=float(np.max(np.hypot(dump[:, 2], dump[:, 3])) / math.sqrt(g * H)),
                lowest_row=float(y.min() / dx))


def kernel_values(kind, q):
    """W h^2 of the scene's kernel at q = r / h (2-D normalisations, docs/NUMERICS.md "Kernels")."""
    if kind == "wendland_c2":
        return np.where(q < 2, 7 / (4 * math.pi) * (1 - q / 2) ** 4 * (2 * q + 1), 0.0)
    if kind == "wendland_c4":
        return np.where(q < 2, 9 / (4 * math.pi) * (1 - q / 2) ** 6 * (35 / 12 * q * q + 3 * q + 1), 0.0)
    w = np.where(q <= 1, 1 - 1.5 * q * q + 0.75 * q ** 3, np.where(q < 2, 0.25 * (2 - q) ** 3, 0.0))
    return 10 / (7 * math.pi) * w


def pressure_noise(dump, h, kind, mass):
    """Particle-level pressure noise (issue 16): the RMS over particles of p_i minus the
    kernel (Shepard) average of p around i, sum_j p_j W_ij / sum_j W_ij over the fluid
    neighbours j (i included), taken over the particles whose kernel support is full of fluid
    (sum_j m_j / rho_j W_ij >= 0.98: away from walls and free surfaces, where the average of
    even a smooth field is one-sided). Returns (rms [pressure units], particles counted)."""
    x, y, rho, p = dump[:, 0], dump[:, 1], dump[:, 4], dump[:, 5]
    noise = []
    for k in range(0, len(x), 512):
        dx = x[k:k + 512, None] - x[None, :]
        dy = y[k:k + 512, None] - y[None, :]
        w = kernel_values(kind, np.hypot(dx, dy) / h) / (h * h)
        full = (w * (mass / rho)[None, :]).sum(axis=1) >= 0.98
        avg = (w * p[None, :]).sum(axis=1) / w.sum(axis=1)
        noise.append((p[k:k + 512] - avg)[full])
    noise = np.concatenate(noise)
    return (float(np.sqrt(np.mean(noise ** 2))) if len(noise) else float("nan")), len(noise)


def walls_tank(runner, cfg, outdir):
    """The hydrostatic tank with each wall model (hydrostatic_repulsive.toml: repulsive (S-22);
    hydrostatic.toml: generalised) at tank_dx to tank_t_end: tank_metrics at the end,
    and the total energy's change over |gravity_energy(0)| (about M g H / 2)."""
    specs = []
    for name, scene in (("repulsive", HYDRO), ("generalised", HYDRO_ADAMI)):
        sets = [f"particles.spacing={cfg['tank_dx']!r}", "output.csv_every=10"]
        if name == "repulsive":  # (S-22) walls' spacing and cutoff follow dx (the scene's comments)
            sets += [f"walls.spacing={cfg['tank_dx'] / 2!r}", f"walls.cutoff={cfg['tank_dx']!r}"]
        specs.append((name, scene, dict(sets=sets, t_end=cfg["tank_t_end"])))
    runs = runner.run_many("walls_tank", specs)
    rows = []
    for name, _, _ in specs:
        r = runs[name]
        row = dict(model=name, dx=cfg["tank_dx"], t=cfg["tank_t_end"], status=r.status, wall_s=r.wall,
                   particles=r.summary["particles"], steps=r.summary["steps"])
        if r.status == "completed":
            td, dump = r.dump_at(cfg["tank_t_end"])
            row.update(tank_metrics(dump, cfg["tank_dx"], name == "generalised"), dump_time=td)
            sc = r.scene
            h = sc["particles"]["h_over_dx"] * cfg["tank_dx"]
            mass = sc["fluid"]["rest_density"] * cfg["tank_dx"] ** 2  # the lattice mass, to 0.1 %
            rms, counted = pressure_noise(dump, h, sc["particles"]["kernel"], mass)
            row.update(noise=rms / (1000.0 * 9.81 * 0.1), noise_particles=counted)
            d = r.diag
            e, scale = d["total_energy"], abs(d["gravity_energy"][0]) or 1.0
            row.update(energy_drift=float((e[-1] - e[0]) / scale))
        rows.append(row)
    write_csv(outdir / "walls_tank.csv", rows,
              ["model", "dx", "t", "dump_time", "pressure_error", "pressure_bias", "pressure_max", "speed",
               "lowest_row", "noise", "noise_particles", "energy_drift", "particles", "steps", "status", "wall_s"])


def dam_break_noise(runner, cfg, outdir):
    """The dam break with each wall model (dam_break_repulsive.toml, dam_break.toml) before the
    surge reaches the far wall (t = dam_t, T = t sqrt(2 g / a) = 2.8 against the impact near
    3.3): the particle-level pressure noise (pressure_noise) over rho0 g H, H = 2a = 0.2 m the
    column's height."""
    t, dx = cfg["dam_t"], cfg["dam_dx"]
    base = ["output.csv_every=10", f"particles.spacing={dx!r}"]
    specs = [("repulsive", SCENES / "dam_break_repulsive.toml",  # (S-22) spacing and cutoff follow dx
              dict(sets=base + [f"walls.spacing={dx / 2!r}", f"walls.cutoff={dx!r}"], t_end=t)),
             ("generalised", SCENES / "dam_break.toml", dict(sets=base, t_end=t))]
    runs = runner.run_many("dam_break_noise", specs)
    rows = []
    for name, _, _ in specs:
        r = runs[name]
        row = dict(model=name, t=t, dx=dx, status=r.status, wall_s=r.wall)
        if r.status == "completed":
            td, dump = r.dump_at(t)
            sc = r.scene
            mass = sc["fluid"]["rest_density"] * dx * dx  # the lattice mass, to 0.1 %
            rms, counted = pressure_noise(dump, sc["particles"]["h_over_dx"] * dx, sc["particles"]["kernel"], mass)
            row.update(dump_time=td, noise=rms / (1000.0 * 9.81 * 0.2), noise_particles=counted,
                       fluid_particles=len(dump))
        rows.append(row)
    write_csv(outdir / "dam_break_noise.csv", rows,
              ["model", "dx", "t", "dump_time", "noise", "noise_particles", "fluid_particles", "status", "wall_s"])


def poiseuille_exact(y, t, F, nu, L, terms=200):
    """Morris, Fox & Zhu (1997) eq. 26: the transient of Poiseuille flow from rest, y from
    the bottom wall."""
    u = F / (2 * nu) * y * (L - y)
    for n in range(terms):
        k = 2 * n + 1
        u = u - 4 * F * L ** 2 / (nu * math.pi ** 3 * k ** 3) * np.sin(k * math.pi * y / L) * \
            math.exp(-k * k * math.pi ** 2 * nu * t / L ** 2)
    return u


def poiseuille_error(y, u, t, F, nu, L):
    """The largest and the mean |u - u_exact| over u_max = F L^2 / (8 nu) of the particles at
    heights y (from the bottom wall) with x-velocities u, at time t."""
    err = np.abs(u - poiseuille_exact(y, t, F, nu, L)) / (F * L * L / (8 * nu))
    return float(err.max()), float(err.mean())


# poiseuille.toml's nu and c (the dump cadence in steps follows from its dt)
POIS_NU, POIS_C = 0.25, 10.0


def poiseuille_spec(n, every, csv_every, t_end=None):
    """poiseuille.toml at n rows between the walls (a box at least 6.5 h wide), dumps every
    `every` time units: its dt = min(0.25 h / c, 0.125 h^2 / nu) with h = 2 dx."""
    dx = 1.0 / n
    h = 2 * dx
    dt = min(0.25 * h / POIS_C, 0.125 * h * h / POIS_NU)
    kw = dict(sets=[f"particles.spacing={dx!r}", f"output.csv_every={csv_every}",
                    f"domain.size=[{max(0.3, 6.5 * h)!r}, 1.0]"], dump_every=max(1, round(every / dt)))
    if t_end is not None:
        kw["t_end"] = t_end
    return (f"n{n}", POISEUILLE, kw)


def poiseuille_params(r):
    """F, nu and L (the walls' distance) of a poiseuille.toml run."""
    sc = r.scene
    return sc["fluid"]["gravity"][0], sc["fluid"]["viscosity"]["nu"], 1.0


def poiseuille_dumps(r):
    """(t, dump) for each dump of a completed poiseuille.toml run after t = 0."""
    step_time = dict(zip(r.diag["step"].astype(int), r.diag["time"]))
    for step, path in sorted(r.dumps().items()):
        t = step_time.get(step)
        if t is not None and t != 0:
            yield float(t), load_dump(path)


def poiseuille(runner, cfg, outdir):
    """poiseuille.toml (generalised no-slip walls, laminar viscosity, a body force along the
    periodic x) at each resolution, dumps every pois_every: the largest |u - u_exact| over
    u_max at each dump time (the transient, then the steady profile), the largest |v|, and
    the final profile beside the exact one."""
    specs = [poiseuille_spec(n, cfg["pois_every"], 1) for n in cfg["pois_rows"]]
    runs = runner.run_many("poiseuille", specs)
    rows, profiles = [], []
    for n in cfg["pois_rows"]:
        r = runs[f"n{n}"]
        F, nu, L = poiseuille_params(r)
        umax = F * L * L / (8 * nu)
        if r.status != "completed":
            rows.append(dict(rows_between_walls=n, status=r.status))
            continue
        d = r.diag
        for t, dump in poiseuille_dumps(r):
            max_error, mean_error = poiseuille_error(dump[:, 1], dump[:, 2], t, F, nu, L)
            rows.append(dict(rows_between_walls=n, t=t, max_error=max_error,
                             mean_error=mean_error, max_v=float(np.abs(dump[:, 3]).max() / umax),
                             energy_drift=float((r.value_at("total_energy", t) - d["total_energy"][0]) /
                                                max(r.value_at("kinetic_energy", t), 1e-300)),
                             status=r.status, wall_s=r.wall))
        t_last, dump = r.dump_at(float(d["time"][-1]))
        order = np.argsort(dump[:, 1])
        profiles += [dict(rows_between_walls=n, t=t_last, y=float(dump[k, 1]), u=float(dump[k, 2]),
                          u_exact=float(poiseuille_exact(dump[k, 1], t_last, F, nu, L)))
                     for k in order]
    write_csv(outdir / "poiseuille.csv", rows,
              ["rows_between_walls", "t", "max_error", "mean_error", "max_v", "energy_drift", "status", "wall_s"])
    write_csv(outdir / "poiseuille_profile.csv", profiles, ["rows_between_walls", "t", "y", "u", "u_exact"])


def ghia():
    """Ghia et al. (1982) Tables I and II as {line: (coordinates, {re: values})}."""
    from common import read_csv
    out = {}
    for r in read_csv(GHIA):
        c, vals = out.setdefault(r["line"], ([], {100: [], 1000: []}))
        c.append(float(r["coordinate"]))
        vals[100].append(float(r["re100"]))
        vals[1000].append(float(r["re1000"]))
    return {k: (np.array(c), {re: np.array(v) for re, v in vals.items()}) for k, (c, vals) in out.items()}


def shepard(dump, h, points, column):
    """Shepard-normalised Wendland C2 interpolation of dump[:, column] at points (k x 2)."""
    out = []
    for px, py in points:
        q = np.hypot(dump[:, 0] - px, dump[:, 1] - py) / h
        w = np.where(q < 2, (1 - q / 2) ** 4 * (2 * q + 1), 0.0)
        out.append(float(np.sum(w * dump[:, column]) / np.sum(w)))
    return np.array(out)


def cavity_lines(dumps, h):
    """u along x = 0.5 and v along y = 0.5 at Ghia's points, averaged over `dumps`."""
    g = ghia()
    yu, xv = g["u"][0], g["v"][0]
    u = np.mean([shepard(dp, h, [(0.5, y) for y in yu], 2) for dp in dumps], axis=0)
    v = np.mean([shepard(dp, h, [(x, 0.5) for x in xv], 3) for dp in dumps], axis=0)
    return u, v


def cavity(runner, cfg, outdir):
    """lid_driven_cavity.toml at Re = 100 (each cav_n, to cav_t_end) and at Re = 1000 (the same
    scene with nu = 0.001, each cav1000_n, to cav1000_t_end): u along x = 0.5 and v along
    y = 0.5 at the points of Ghia et al. (1982), Shepard-interpolated from the fluid particles
    with the Wendland C2 kernel at h = dx (PySPH's cavity example interpolates at its
    particles' h, also dx; the scene's h = 2 dx would smooth the lid's boundary layer, which
    is 2 .. 3 dx thick at 50^2) and averaged over the dumps of the last cav_average
    (cav1000_average) time units (PySPH's example averages its last outputs likewise), and
    the RMS deviation from Ghia's values over both lines. Re = 1000 spins up for about 30
    time units before its centre lines settle (measured at 100^2 with the shift, 2026-12-23: RMS
    0.17 at t = 8 .. 10, 0.042 at 20 .. 22, 0.023 at 26 .. 28, 0.016 at 35 .. 40), so it runs
    to 40 and averages 35 .. 40."""
    specs, cases = [], []
    for re, ns, t_end, window, every in (
            (100, cfg["cav_n"], cfg["cav_t_end"], cfg["cav_average"], 0.25),
            (1000, cfg["cav1000_n"], cfg["cav1000_t_end"], cfg["cav1000_average"], 0.5)):
        for n in ns:
            dt = 0.25 * (2.0 / n) / 10.0
            sets = [spacing(n), "output.csv_every=10"]
            if re != 100:  # the scene's own nu is U L / 100
                sets.append(f"fluid.viscosity.nu={1.0 / re!r}")
            name = f"n{n}" if re == 100 else f"re{re}_n{n}"
            # dumps every `every` time units, at steps with a CSV row (which gives their time)
            dump_every = 10 * max(1, round(every / dt / 10))
            # sorted below by cost: particles (n^2) x steps (t_end / dt)
            specs.append((n ** 2 * t_end / dt, (name, CAVITY, dict(sets=sets, t_end=t_end, dump_every=dump_every))))
            cases.append((f"sph2d n{n}" if re == 100 else f"sph2d n{n} Re {re}", n, re, t_end, window, name))
    # the longest runs first, so that the others fill the remaining jobs beside them
    runs = runner.run_many("cavity", [spec for _, spec in sorted(specs, key=lambda c: -c[0])])
    write_cavity(outdir, [(label, n, re, t_end, window, runs[name]) for label, n, re, t_end, window, name in cases])


def write_cavity(outdir, cases, extra_rows=(), extra_lines=()):
    g = ghia()
    rows, lines = list(extra_rows), list(extra_lines)
    for label, n, re, t_end, window, r in cases:
        row = dict(code=label, n=n, re=re, t=t_end, status=r.status, wall_s=r.wall)
        if r.status == "completed":
            d = r.diag
            step_time = dict(zip(d["step"].astype(int), d["time"]))
            late = [load_dump(p) for s, p in sorted(r.dumps().items())
                    if step_time.get(s, -1) >= t_end - window - 1e-9]
            u, v = cavity_lines(late, 1.0 / n)
            eu, ev = u - g["u"][1][re], v - g["v"][1][re]
            row.update(rms_u=float(np.sqrt(np.mean(eu ** 2))), rms_v=float(np.sqrt(np.mean(ev ** 2))),
                       rms=float(np.sqrt(np.mean(np.concatenate([eu, ev]) ** 2))), dumps_averaged=len(late),
                       note=f"averaged over t = {t_end - window:g} .. {t_end:g}")
            lines += [dict(code=label, re=re, line="u", coordinate=float(c), value=float(x))
                      for c, x in zip(g["u"][0], u)]
            lines += [dict(code=label, re=re, line="v", coordinate=float(c), value=float(x))
                      for c, x in zip(g["v"][0], v)]
        rows.append(row)
    write_csv(outdir / "cavity.csv", rows, ["code", "n", "re", "t", "rms_u", "rms_v", "rms", "dumps_averaged",
                                           "status", "wall_s", "note"])
    write_csv(outdir / "cavity_lines.csv", lines, ["code", "re", "line", "coordinate", "value"])


def pysph_cavity(runner, cfg, outdir, python):
    """PySPH's own pysph.examples.cavity (its TVF scheme of Adami et al. 2013) at n = 50:
    Re = 100 to cav_t_end and, where cav1000_n is set, Re = 1000 (--re 1000) to
    cav1000_t_end, both at once: its centre lines (its post-processing averages the last
    outputs' interpolated velocities) at Ghia's points, and the RMS deviation; written beside
    sph2d's in cavity.csv / cavity_lines.csv (cavity() must have run)."""
    import subprocess
    import time
    from concurrent.futures import ThreadPoolExecutor
    from common import display_command, read_csv
    reason = pysph_status(python)
    base_rows = read_csv(outdir / "cavity.csv") if (outdir / "cavity.csv").exists() else []
    base_lines = read_csv(outdir / "cavity_lines.csv") if (outdir / "cavity_lines.csv").exists() else []
    fields = ["code", "n", "re", "t", "rms_u", "rms_v", "rms", "dumps_averaged", "status", "wall_s", "note"]
    if reason is not None:
        write_csv(outdir / "cavity.csv", base_rows + [dict(code="pysph tvf", status="unavailable", note=reason)],
                  fields)
        return
    n = 50
    cases = [(100, cfg["cav_t_end"])] + ([(1000, cfg["cav1000_t_end"])] if cfg["cav1000_n"] else [])
    g = ghia()

    def one(case):
        re, t_end = case
        out = runner.workdir / "pysph_cavity" / f"tvf_re{re}_n{n}"
        c = [python, "-m", "pysph.examples.cavity", "--nx", str(n), "--re", str(re), "--tf", repr(t_end),
             "-d", str(out), "-q"]
        runner.commands.append(("pysph_cavity", display_command(c)))
        start = time.time()
        p = subprocess.run(c, capture_output=True, text=True)
        code = "pysph tvf" if re == 100 else f"pysph tvf Re {re}"
        row = dict(code=code, n=n, re=re, t=t_end, wall_s=time.time() - start)
        lines = []
        if p.returncode != 0:
            row.update(status="failed", note=(p.stderr.strip().splitlines() or ["?"])[-1])
        else:
            res = np.load(out / "results.npz")
            x = res["x"]
            u = np.interp(g["u"][0], x, res["u_c"])
            v = np.interp(g["v"][0], x, res["v_c"])
            eu, ev = u - g["u"][1][re], v - g["v"][1][re]
            row.update(status="completed", rms_u=float(np.sqrt(np.mean(eu ** 2))),
                       rms_v=float(np.sqrt(np.mean(ev ** 2))),
                       rms=float(np.sqrt(np.mean(np.concatenate([eu, ev]) ** 2))),
                       note="pysph.examples.cavity (tvf), its own centre-line average")
            lines += [dict(code=code, re=re, line="u", coordinate=float(cc), value=float(val))
                      for cc, val in zip(g["u"][0], u)]
            lines += [dict(code=code, re=re, line="v", coordinate=float(cc), value=float(val))
                      for cc, val in zip(g["v"][0], v)]
        return row, lines

    with ThreadPoolExecutor(max_workers=max(1, min(runner.jobs, len(cases)))) as pool:
        results = list(pool.map(one, cases))
    runner.log(f"  pysph_cavity: {len(cases)} runs")
    write_csv(outdir / "cavity.csv", base_rows + [row for row, _ in results], fields)
    write_csv(outdir / "cavity_lines.csv", base_lines + [x for _, lines in results for x in lines],
              ["code", "re", "line", "coordinate", "value"])


# PySPH's pysph.examples.poiseuille: its dx (1/60: 60 rows between walls 1 apart), nu and
# its dt = min(0.25 h / (c0 + V), 0.125 h^2 / nu, 0.25 sqrt(h / fx)) at h = dx for --re 4.
PYSPH_POIS_ROWS, PYSPH_POIS_NU, PYSPH_POIS_DT = 60, 0.01, 0.125 * (1.0 / 60) ** 2 / 0.01

# Reads every output of a PySPH run folder (argv[1]) into one npz (argv[2]): t, and the
# fluid's y, u and v of output k as y_k, u_k, v_k. Run by PySPH's own interpreter.
PYSPH_DUMP = """
import os, re, sys
import numpy as np
from pysph.solver.utils import load
outputs = [(int(m.group(1)), f) for f in os.listdir(sys.argv[1])
           for m in [re.fullmatch(r'.*_(\\d+)\\.(?:hdf5|npz)', f)] if m]
files = [os.path.join(sys.argv[1], f) for _, f in sorted(outputs)]
out, times = {}, []
for k, f in enumerate(files):
    d = load(f)
    fl = d['arrays']['fluid']
    times.append(float(d['solver_data']['t']))
    out['y_%d' % k], out['u_%d' % k], out['v_%d' % k] = fl.y.copy(), fl.u.copy(), fl.v.copy()
np.savez(sys.argv[2], t=np.array(times), **out)
"""


def pysph_poiseuille(runner, cfg, outdir, python):
    """Poiseuille flow side by side with PySPH's own pysph.examples.poiseuille (its TVF scheme,
    Adami et al. 2013; quintic spline at h = dx): both at PySPH's 60 rows between the walls,
    the same Reynolds number (u_max L / nu = 4: --re 4, Mach 0.1 in both) and the same
    dimensionless times tau = t nu / L^2 (poiseuille.toml's t_end = 3 at nu = 0.25 is
    tau = 0.75; PySPH's nu = 0.01 makes that t = 75), outputs every tau = 0.075. At each the
    largest and the mean |u - u_exact| over u_max against the series solution (Morris et al.
    1997 eq. 26) with each code's own F, nu and L."""
    import subprocess
    import time
    from common import display_command
    fields = ["code", "rows_between_walls", "tau", "t", "max_error", "mean_error", "status", "wall_s", "note"]
    n, tau_end, tau_every = PYSPH_POIS_ROWS, 0.75, 0.075
    # sph2d: poiseuille.toml at 60 rows to the same tau, dumps every tau_every
    spec = poiseuille_spec(n, tau_every / POIS_NU, 20, t_end=tau_end / POIS_NU)
    r = runner.run_many("pysph_poiseuille", [spec])[spec[0]]
    rows = []
    if r.status != "completed":
        rows.append(dict(code="sph2d", rows_between_walls=n, status=r.status, wall_s=r.wall))
    else:
        F, nu, L = poiseuille_params(r)
        for t, dump in poiseuille_dumps(r):
            max_error, mean_error = poiseuille_error(dump[:, 1], dump[:, 2], t, F, nu, L)
            rows.append(dict(code="sph2d", rows_between_walls=n, tau=t * nu / L ** 2, t=t, max_error=max_error,
                             mean_error=mean_error, status=r.status, wall_s=r.wall,
                             note="poiseuille.toml, generalised walls, Wendland C2 at h = 2 dx"))
    reason = pysph_status(python)
    if reason is not None:
        rows.append(dict(code="pysph tvf", rows_between_walls=n, status="unavailable", note=reason))
        write_csv(outdir / "poiseuille_pysph.csv", rows, fields)
        return
    out = runner.workdir / "pysph_poiseuille" / "tvf"
    t_end = tau_end / PYSPH_POIS_NU
    c = [python, "-m", "pysph.examples.poiseuille", "--re", "4", "--tf", repr(t_end),
         "--pfreq", str(round(tau_every / PYSPH_POIS_NU / PYSPH_POIS_DT)), "-d", str(out), "-q"]
    runner.commands.append(("pysph_poiseuille PySPH", display_command(c)))
    start = time.time()
    p = subprocess.run(c, capture_output=True, text=True)
    wall = time.time() - start
    data = out / "outputs.npz"
    if p.returncode == 0:
        q = subprocess.run([python, "-c", PYSPH_DUMP, str(out), str(data)], capture_output=True, text=True)
    if p.returncode != 0 or q.returncode != 0:
        err = (p if p.returncode != 0 else q).stderr.strip().splitlines() or ["?"]
        rows.append(dict(code="pysph tvf", rows_between_walls=n, status="failed", wall_s=wall, note=err[-1]))
    else:
        res = np.load(data)
        # PySPH's own parameters at --re 4 (pysph/examples/poiseuille.py): Vmax = nu Re / (2 d),
        # fx = 2 nu Vmax / d^2 with d = 0.5, walls at y = 0 and 1.
        nu, L, d = PYSPH_POIS_NU, 1.0, 0.5
        F = 2 * nu * (nu * 4 / (2 * d)) / d ** 2
        for k, t in enumerate(res["t"]):
            if t == 0:
                continue
            max_error, mean_error = poiseuille_error(res[f"y_{k}"], res[f"u_{k}"], float(t), F, nu, L)
            rows.append(dict(code="pysph tvf", rows_between_walls=n, tau=float(t) * nu / L ** 2, t=float(t),
                             max_error=max_error, mean_error=mean_error, status="completed", wall_s=wall,
                             note="pysph.examples.poiseuille --re 4 (tvf, quintic spline, h = dx)"))
    runner.log(f"  pysph_poiseuille: sph2d and PySPH, {len(rows)} rows")
    write_csv(outdir / "poiseuille_pysph.csv", rows, fields)
