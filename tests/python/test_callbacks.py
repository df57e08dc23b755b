"""Callbacks: read the state, stop the run at the requested time, and report their errors."""
import traceback

import pytest

import sipdem


def test_callback_stops_at_requested_time(case):
    sim = sipdem.Simulation(case, threads=1)
    seen = []

    def watch(s):
        seen.append(s.time)
        return s.time >= 0.2

    sim.add_callback(watch, interval=0.05)
    sim.run()
    assert not sim.done
    assert 0.2 <= sim.time < 0.2 + sim.dt * 1.0001
    # called at the first step on or after each multiple of the interval
    assert len(seen) == 4
    for k, t in enumerate(seen, start=1):
        assert 0.05 * k - 1e-12 <= t < 0.05 * k + sim.dt * 1.0001


def test_callback_every_n_steps(case):
    sim = sipdem.Simulation(case, threads=1)
    steps = []
    sim.add_callback(lambda s: steps.append(s.steps), every=100)
    sim.add_callback(lambda s: float(s.particles.y.mean()), every=30)  # a value, not a stop
    sim.step(1000)
    assert steps == list(range(100, 1001, 100)) and sim.steps == 1000


def test_callback_exception_reaches_caller_and_sim_stays_usable(case):
    ref = sipdem.Simulation(case, threads=1)
    ref.run()
    sim = sipdem.Simulation(case, threads=1)

    def broken_measure(s):
        if s.steps == 3000:
            raise KeyError("no such measure")

    sim.add_callback(broken_measure, every=1000)
    with pytest.raises(KeyError) as info:
        sim.run()
    assert "broken_measure" in [f.name for f in traceback.extract_tb(info.tb)]
    assert sim.steps == 3000
    sim.run()  # continues from where it stopped, as if nothing happened
    assert sim.done and sim.fingerprint == ref.fingerprint
