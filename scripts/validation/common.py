"""Shared helpers of the validation suite: run sph-render, read its outputs, error norms.

Every experiment drives the real `sph-render` binary with --set overrides and --no-render,
and reads diagnostics.csv, run.json and the particle dumps it writes.
"""
import csv
import math
import shlex
import sys
import tomllib
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from sphpy import ROOT, SCENES, read_csv, read_summary, run_sph_render, sph_render_command  # noqa: E402,F401

EXIT_NAMES = {0: "completed", 2: "bad_input", 3: "diverged", 4: "output_error"}
INTEGRATORS = ["euler", "modified_euler", "predictor_corrector", "leapfrog"]
# viscosity settings used across the suite: off (the assignment's inviscid fluid) and
# Monaghan's typical alpha = 0.5, beta = 1 (METHOD.md "Artificial viscosity").
VISCOSITY = {"inviscid": [], "av": ["fluid.viscosity.alpha=0.5", "fluid.viscosity.beta=1.0"]}


class Runner:
    """Runs sph-render jobs, `jobs` at a time, each with `threads` OpenMP threads."""

    def __init__(self, binary, workdir, jobs=2, threads=1, log=print):
        self.binary = Path(binary)
        self.workdir = Path(workdir)
        self.jobs = jobs
        self.threads = threads
        self.log = log
        self.commands = []  # (experiment, command line) of every run, for the report
        self.statuses = []  # (experiment, name, status, run folder) of every run

    def command(self, scene, out, sets=(), t_end=None, dump_every=None, steps=None):
        return sph_render_command(self.binary, scene, out, sets=sets, steps=steps, t_end=t_end,
                                  dump_every=dump_every, threads=self.threads)

    def run(self, experiment, name, scene, **kw):
        out = self.workdir / experiment / name
        out.parent.mkdir(parents=True, exist_ok=True)
        cmd = self.command(scene, out, **kw)
        self.commands.append((experiment, display_command(cmd)))
        run = Run(out, run_sph_render(cmd, accept=(0, 3)).returncode)
        self.statuses.append((experiment, name, run.status, out))
        return run

    def run_many(self, experiment, specs):
        """specs: list of (name, scene, kwargs). Returns {name: Run}."""
        def one(spec):
            name, scene, kw = spec
            return name, self.run(experiment, name, scene, **kw)
        with ThreadPoolExecutor(max_workers=self.jobs) as pool:
            results = dict(pool.map(one, specs))
        self.log(f"  {experiment}: {len(specs)} runs")
        return results

    def probe_dt(self, scene, sets=()):
        """The fixed step dt (and the resolved scene) of a scene with overrides: one step."""
        r = self.run("probe", "probe_" + str(abs(hash((str(scene),) + tuple(sets)))), scene,
                     sets=sets, steps=1)
        return r.summary["last_dt"], r.scene


def display_command(cmd):
    """The command line with the repository-relative paths a reader can paste."""
    out = []
    for a in cmd:
        try:
            p = Path(a)
            if p.is_absolute() and ROOT in p.parents:
                a = str(p.relative_to(ROOT))
        except ValueError:
            pass
        out.append(shlex.quote(a))
    return " ".join(out)


class Run:
    def __init__(self, out, returncode):
        self.out = Path(out)
        self.returncode = returncode
        self.status = EXIT_NAMES.get(returncode, str(returncode))
        self.summary = read_summary(self.out)
        self.scene = tomllib.loads(self.summary["scene_toml"])
        self._diag = None

    @property
    def diag(self):
        """diagnostics.csv as a dict of numpy arrays."""
        if self._diag is None:
            with open(self.out / "diagnostics.csv") as f:
                rows = list(csv.reader(f))
            head, body = rows[0], np.array(rows[1:], dtype=float).reshape(-1, len(rows[0]))
            self._diag = {k: body[:, i] for i, k in enumerate(head)}
        return self._diag

    def dumps(self):
        """{step: path} of the particle dumps."""
        return {int(p.stem.split("_")[1]): p for p in (self.out / "particles").glob("*.csv")}

    def dump_at(self, t):
        """The dump whose time is nearest t: (time, array[x, y, vx, vy, density, pressure])."""
        d = self.diag
        step_time = dict(zip(d["step"].astype(int), d["time"]))
        best = None
        for step, path in self.dumps().items():
            if step not in step_time:
                continue
            dt = abs(step_time[step] - t)
            if best is None or dt < best[0]:
                best = (dt, step_time[step], path)
        if best is None:
            return None, None
        return best[1], load_dump(best[2])

    def value_at(self, column, t):
        d = self.diag
        if len(d["time"]) == 0 or t > d["time"][-1] + 1e-12:
            return float("nan")
        return float(np.interp(t, d["time"], d[column]))

    @property
    def wall(self):
        return self.summary["wall_seconds"]

    @property
    def force_evaluations(self):
        return self.summary["force_evaluations"]


def load_dump(path):
    return np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)


def tg_exact_speed(x, y):
    """|v| of the steady inviscid Taylor-Green field u = -cos 2pi x sin 2pi y, v = sin 2pi x cos 2pi y."""
    u = -np.cos(2 * np.pi * x) * np.sin(2 * np.pi * y)
    v = np.sin(2 * np.pi * x) * np.cos(2 * np.pi * y)
    return np.hypot(u, v)


def tg_l1(dump):
    """L1 speed error at the particles' positions, normalised by the mean exact speed."""
    x, y, vx, vy = dump[:, 0], dump[:, 1], dump[:, 2], dump[:, 3]
    exact = tg_exact_speed(x, y)
    return float(np.mean(np.abs(np.hypot(vx, vy) - exact)) / np.mean(exact))


def nearest_neighbour(xy, box):
    """Distance from each particle to its nearest other particle (periodic box)."""
    try:
        from scipy.spatial import cKDTree
        pts = np.mod(xy, box)
        pts = np.where(pts >= box, 0.0, pts)
        d, _ = cKDTree(pts, boxsize=box).query(pts, k=2)
        return d[:, 1]
    except ImportError:
        out = np.empty(len(xy))
        for s in range(0, len(xy), 512):
            dd = xy[s:s + 512, None, :] - xy[None, :, :]
            dd -= np.round(dd / box) * box
            r = np.hypot(dd[..., 0], dd[..., 1])
            r[np.arange(r.shape[0]), np.arange(s, s + r.shape[0])] = np.inf
            out[s:s + 512] = r.min(axis=1)
        return out


def match_states(a, b, box):
    """Pairs each particle of state a with the nearest particle of state b (periodic).
    Returns (index into b, distance)."""
    try:
        from scipy.spatial import cKDTree
        pa, pb = np.mod(a[:, :2], box), np.mod(b[:, :2], box)
        pa, pb = np.where(pa >= box, 0.0, pa), np.where(pb >= box, 0.0, pb)
        d, idx = cKDTree(pb, boxsize=box).query(pa, k=1)
        return idx, d
    except ImportError:
        idx = np.empty(len(a), dtype=int)
        dist = np.empty(len(a))
        for s in range(0, len(a), 512):
            dd = a[s:s + 512, None, :2] - b[None, :, :2]
            dd -= np.round(dd / box) * box
            r = np.hypot(dd[..., 0], dd[..., 1])
            idx[s:s + 512] = r.argmin(axis=1)
            dist[s:s + 512] = r.min(axis=1)
        return idx, dist


def write_csv(path, rows, fields):
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: fmt(r.get(k, "")) for k in fields})


def fmt(v):
    if isinstance(v, float):
        return "nan" if math.isnan(v) else f"{v:.6g}"
    return v


def num(v):
    try:
        return float(v)
    except (TypeError, ValueError):
        return float("nan")
