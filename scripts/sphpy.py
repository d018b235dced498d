"""What the project's Python scripts share: the sph-render command line, running it, and
reading the CSV files and run.json it (and the scripts) write.

Imported by scripts/validation/, scripts/dam-break-front.py and bench/*.py (bench/ puts
scripts/ on sys.path). scripts/plot-diagnostics does not import it: it is installed alone,
beside make-video.sh (src/app/CMakeLists.txt), and checks diagnostics.csv strictly itself.
"""
import csv
import json
import platform
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SCENES = ROOT / "assets" / "scenes"


def sph_render_path(build_dir):
    """The sph-render binary of a build folder."""
    return Path(build_dir) / "src" / "app" / "sph-render"


def read_csv(path, with_comments=False):
    """The rows of a CSV file as dicts keyed by its header. Lines starting with '#' (a
    file's provenance, a table's citation) are skipped; with `with_comments` their text
    (after the '#', stripped) is returned too: (rows, comments)."""
    with open(path, newline="") as f:
        lines = f.read().splitlines()
    comments = [line[1:].strip() for line in lines if line.startswith("#")]
    rows = list(csv.DictReader(line for line in lines if not line.startswith("#")))
    return (rows, comments) if with_comments else rows


def sph_render_command(binary, scene, out, sets=(), steps=None, t_end=None, dump_every=None,
                       threads=None, render=False, plot=False, quiet=True, force=True,
                       extra=()):
    """The argument vector of one sph-render run: `scene` into `out`, each of `sets` as a
    --set KEY=VALUE override; frames (`render`), diagnostics.png (`plot`) and the progress
    line and summary (not `quiet`) only when asked for; --force reuses `out`."""
    cmd = [str(binary), str(scene), "--out", str(out)]
    for flag, wanted in (("--force", force), ("--no-render", not render), ("--no-plot", not plot),
                         ("--quiet", quiet)):
        if wanted:
            cmd.append(flag)
    if threads is not None:
        cmd += ["--threads", str(int(threads))]
    for s in sets:
        cmd += ["--set", s]
    if t_end is not None:
        cmd += ["--t-end", repr(float(t_end))]
    if dump_every is not None:
        cmd += ["--dump-every", str(int(dump_every))]
    if steps is not None:
        cmd += ["--steps", str(int(steps))]
    return cmd + [str(a) for a in extra]


def run_sph_render(cmd, accept=(0,), capture=True):
    """Runs one sph-render command line; returns its subprocess.CompletedProcess. An exit
    status outside `accept` raises RuntimeError with the command and its stderr."""
    proc = subprocess.run(cmd, capture_output=capture, text=True)
    if proc.returncode not in accept:
        stderr = proc.stderr if capture else ""
        raise RuntimeError(f"{' '.join(map(str, cmd))}: exit {proc.returncode}\n{stderr}")
    return proc


def read_summary(out):
    """run.json of the run in folder `out`, as a dict."""
    return json.loads((Path(out) / "run.json").read_text())


def cpu_model():
    """The CPU's model name (/proc/cpuinfo), for the benchmarks' tables."""
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"
