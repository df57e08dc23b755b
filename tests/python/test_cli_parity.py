"""The same case from Python and from the command line: same fingerprint, same files, and
checkpoints that either side resumes bit for bit."""
import json
import shutil

import sipdem
from conftest import CASE, SETS, cli, set_args


def summary(d):
    return json.loads((d / "summary.json").read_text())


def test_same_fingerprint_and_discharge_bytes(case, tmp):
    r = cli("run", CASE, "--out", tmp / "cli", "--threads", "1", *set_args())
    assert r.returncode == 0, r.stderr
    sim = sipdem.Simulation(case, out=tmp / "py", threads=1)
    sim.run()
    assert sim.done and sim.discharged > 0
    assert sim.fingerprint == summary(tmp / "cli")["fingerprint"] == summary(tmp / "py")["fingerprint"]
    assert (tmp / "py" / "discharge.csv").read_bytes() == (tmp / "cli" / "discharge.csv").read_bytes()
    assert (tmp / "py" / "series.csv").read_bytes() == (tmp / "cli" / "series.csv").read_bytes()
    # the in-memory tables are the files' rows (discharge.csv has the leading 0,0,0,0 row)
    d = sim.discharge
    assert len(d["t"]) == sim.discharged == len((tmp / "cli" / "discharge.csv").read_text().splitlines()) - 2
    # ... and the in-memory series has every column of series.csv
    header = (tmp / "cli" / "series.csv").read_text().splitlines()[0].split(",")
    assert list(sim.series) == header


def test_python_checkpoint_resumes_in_cli(case, tmp):
    r = cli("run", CASE, "--out", tmp / "ref", "--threads", "1", *set_args())
    assert r.returncode == 0, r.stderr
    sim = sipdem.Simulation(case, out=tmp / "run", threads=1)
    sim.advance_to(0.3)  # after opening: the discharge is under way
    assert sim.phase == "discharge"
    sim.checkpoint()
    del sim
    r = cli("run", CASE, "--out", tmp / "run", "--resume", "--threads", "1", *set_args())
    assert r.returncode == 0, r.stderr
    assert summary(tmp / "run")["fingerprint"] == summary(tmp / "ref")["fingerprint"]
    assert (tmp / "run" / "discharge.csv").read_bytes() == (tmp / "ref" / "discharge.csv").read_bytes()


def test_cli_checkpoint_resumes_in_python(tmp):
    sets = dict(SETS, **{"output.checkpoint_interval": 0.25})
    r = cli("run", CASE, "--out", tmp / "ref", "--threads", "1", *set_args(sets))
    assert r.returncode == 0, r.stderr
    shutil.copytree(tmp / "ref", tmp / "run")
    (tmp / "run" / "summary.json").unlink()
    checkpoints = sorted((tmp / "run").glob("checkpoint_*.sdck"))
    assert checkpoints  # the run wrote one at t = 0.25 s
    sim = sipdem.Simulation.resume(tmp / "run", threads=1)  # the case from the run's case.toml
    assert sim.case.resolved() == sipdem.load_case(CASE, overrides=sets).resolved()
    assert 0.25 <= sim.time < 0.5
    sim.run()
    assert sim.fingerprint == summary(tmp / "ref")["fingerprint"]
    assert (tmp / "run" / "discharge.csv").read_bytes() == (tmp / "ref" / "discharge.csv").read_bytes()


def test_resume_without_case_toml_names_the_remedy(tmp):
    (tmp / "empty").mkdir()
    try:
        sipdem.Simulation.resume(tmp / "empty")
    except FileNotFoundError as e:
        assert "case.toml" in str(e) and "Simulation.resume(dir, case)" in str(e)
    else:
        raise AssertionError("resume of a directory without case.toml did not raise")
