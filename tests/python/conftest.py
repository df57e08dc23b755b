"""Shared settings of the Python tests: a small, short hopper case and the CLI to compare with."""
import os
import pathlib
import subprocess

import pytest

import sipdem

ROOT = pathlib.Path(__file__).resolve().parents[2]
CASE = ROOT / "examples" / "small_hopper.toml"
# 80 hexagons for 0.5 s: filled, settled, opened and a few dozen discharged.
SETS = {"particles.count": 80, "simulation.end_time": 0.5, "output.frame_interval": 0.0}


def set_args(sets=SETS):
    out = []
    for k, v in sets.items():
        out += ["--set", f"{k}={v}"]
    return out


def cli(*args):
    """Runs the sipdem program; returns the completed process (output captured). Without
    the interpreter's LD_PRELOAD: under the sanitizer build that is the ASan runtime, which
    the program carries linked in already."""
    env = {k: v for k, v in os.environ.items() if k != "LD_PRELOAD"}
    return subprocess.run([sipdem.study.executable(), *map(str, args)], capture_output=True, text=True, env=env)


@pytest.fixture
def case():
    return sipdem.load_case(CASE, overrides=SETS)


@pytest.fixture
def tmp(tmp_path):
    return tmp_path
