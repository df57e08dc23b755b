"""sipdem.study: the studies of `sipdem study` from Python. Each runs the command-line
program (every case in its own process, resumable, --jobs at a time) and returns the
summary table, summary.csv, as a DataFrame (pandas) or a dict of arrays."""
import os
import shutil
import subprocess
import sys

from . import _sipdem
from .tables import read_csv

_here = os.path.dirname(os.path.abspath(__file__))


def executable():
    """The `sipdem` program the studies run: $SIPDEM_EXE, the one installed with this
    package, the one this module was built with, or `sipdem` on PATH."""
    for p in (os.environ.get("SIPDEM_EXE"), os.path.join(_here, "bin", "sipdem"), _sipdem.cli_path):
        if p and os.path.isfile(p) and os.access(p, os.X_OK):
            return p
    found = shutil.which("sipdem")
    if found:
        return found
    raise FileNotFoundError("sipdem.study: the sipdem program is not found; set SIPDEM_EXE to its path")


class StudyError(RuntimeError):
    """A study that did not finish: `returncode` is the program's exit code (2: bad
    settings, 1: a case or the plots failed), `stderr` what it said."""

    def __init__(self, returncode, stderr):
        self.returncode, self.stderr = returncode, stderr
        super().__init__(stderr.strip() or f"sipdem study exited with {returncode}")


def _csv(values):
    return ",".join(str(v) for v in values)


def _run(kind, out, preset, study, jobs, repeats, count, model, shapes, angles, orifices, sets, plots, quiet,
         configurations=None, avalanches=None, table="summary.csv", end_time=None):
    argv = [executable(), "study", kind]
    for flag, value in (("--preset", preset), ("--study", study), ("--out", out), ("--jobs", jobs),
                        ("--repeats", repeats), ("--count", count), ("--model", model), ("--avalanches", avalanches),
                        ("--end-time", end_time)):
        if value is not None:
            argv += [flag, os.fspath(value) if flag in ("--study", "--out") else str(value)]
    for flag, values in (("--shapes", shapes), ("--angles", angles), ("--orifices", orifices),
                         ("--configurations", configurations)):
        if values is not None:
            argv += [flag, _csv(values)]
    for key, value in (sets or {}).items():
        from .case import _toml_value
        argv += ["--set", f"{key}={_toml_value(value)}"]
    if not plots:
        argv.append("--no-plots")
    env = dict(os.environ)
    plot_script = os.path.join(_here, "study_plots.py")
    if os.path.isfile(plot_script):
        env.setdefault("SIPDEM_STUDY_PLOTS", plot_script)
    env.setdefault("SIPDEM_PYTHON", sys.executable)
    proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    for line in proc.stdout:
        if not quiet:
            sys.stdout.write(line)
    stderr = proc.stderr.read()
    proc.wait()
    if proc.returncode != 0:
        raise StudyError(proc.returncode, stderr)
    if out is None:
        out = os.path.join("out", f"study_{kind}_{preset or 'default'}")
    return read_csv(os.path.join(os.fspath(out), table))


def roundness(out=None, preset=None, study=None, jobs=None, repeats=None, count=None, model=None, shapes=None,
              angles=None, orifices=None, sets=None, plots=True, quiet=False):
    """Flow rate against roundness (`sipdem study roundness`): the options are the CLI's
    (lists for --shapes, --angles, --orifices; a dict for --set; plots=False is
    --no-plots). Returns summary.csv of `out`: one row per shape and base angle."""
    return _run("roundness", out, preset, study, jobs, repeats, count, model, shapes, angles, orifices, sets, plots,
                quiet)


def beverloo(out=None, preset=None, study=None, jobs=None, repeats=None, count=None, model=None, shapes=None,
             angles=None, orifices=None, sets=None, plots=True, quiet=False):
    """Circles through the orifice widths and the 2D Beverloo fit (`sipdem study
    beverloo`); options and result as roundness()."""
    return _run("beverloo", out, preset, study, jobs, repeats, count, model, shapes, angles, orifices, sets, plots,
                quiet)


def fidelity(out=None, preset=None, study=None, jobs=None, repeats=None, count=None, configurations=None,
             shapes=None, angles=None, orifices=None, sets=None, plots=True, quiet=False):
    """The roundness study under the paper's model and the configurations without its
    cover's artefacts (`sipdem study fidelity`); options and result as roundness()."""
    return _run("fidelity", out, preset, study, jobs, repeats, count, None, shapes, angles, orifices, sets, plots,
                quiet, configurations)


def clogging(out=None, preset=None, study=None, jobs=None, repeats=None, count=None, model=None, shapes=None,
             orifices=None, avalanches=None, sets=None, plots=True, quiet=False):
    """Mean avalanche size against orifice width in the refilled flat silo, with the
    exponential and power-law fits (`sipdem study clogging`); options as roundness() plus
    avalanches (per case). Returns clogging.csv of `out`: a row per case and a mean row
    per shape and orifice."""
    return _run("clogging", out, preset, study, jobs, repeats, count, model, shapes, None, orifices, sets, plots,
                quiet, avalanches=avalanches, table="clogging.csv")


def profiles(out=None, preset=None, study=None, jobs=None, repeats=None, count=None, model=None, shapes=None,
             orifices=None, end_time=None, sets=None, plots=True, quiet=False):
    """Outlet velocity profiles in the refilled flat silo, collapsed as v/v0 against 2x/D
    (`sipdem study profiles`); options as roundness() plus end_time (simulated seconds per
    case). Returns profiles.csv of `out`: a row per case and bin, with the case's D/d_eq,
    v0, v0/sqrt(gD) and R^2 of the self-similar fit."""
    return _run("profiles", out, preset, study, jobs, repeats, count, model, shapes, None, orifices, sets, plots,
                quiet, table="profiles.csv", end_time=end_time)
