"""The studies from Python: the CLI's study run with keyword options, its table returned."""
import json

import numpy as np

import sipdem


def test_clogging_study_returns_its_table(tmp, monkeypatch):
    # the study's runs are programs of their own: not with the interpreter's LD_PRELOAD (under
    # the sanitizer build the ASan runtime, which the program carries linked in already)
    monkeypatch.delenv("LD_PRELOAD", raising=False)
    out = tmp / "clog"
    t = sipdem.study.clogging(out=out, preset="quick", shapes=["circle"], orifices=[0.00863], avalanches=1, jobs=1,
                              plots=False, quiet=True)
    level = np.asarray(t["level"])
    assert sorted(level) == ["case", "mean"]
    mean = np.asarray(t["mean_avalanche_size"])[level == "mean"][0]
    (case_dir,) = [d for d in (out / "cases").iterdir() if d.is_dir()]
    summary = json.loads((case_dir / "summary.json").read_text())
    assert summary["clogging"]["avalanches"] == 1
    assert mean == summary["clogging"]["mean_avalanche_size"] > 0


def test_profiles_study_returns_its_table(tmp, monkeypatch):
    monkeypatch.delenv("LD_PRELOAD", raising=False)  # as in the clogging study's test
    out = tmp / "profiles"
    t = sipdem.study.profiles(out=out, preset="quick", orifices=[0.0144], count=200, end_time=0.8, jobs=1,
                              quiet=True)
    (case_dir,) = [d for d in (out / "cases").iterdir() if d.is_dir()]
    summary = json.loads((case_dir / "summary.json").read_text())
    assert summary["inputs"]["simulation"]["end_time"] == 0.8
    assert summary["inputs"]["hopper"]["refill"] is True
    v0 = np.asarray(t["v0"])
    assert len(v0) == summary["outlet"]["fitted_bins"]  # a row per fitted bin
    assert v0[0] > 0 and np.allclose(v0, summary["outlet"]["v0"], rtol=1e-5, atol=0)  # 6 digits in the table
    assert np.allclose(np.asarray(t["r2"]), summary["outlet"]["r2"], rtol=1e-5, atol=0)
    assert (out / "profiles.svg").exists() and (out / "summary.md").exists()
