"""Stepping releases the GIL: other Python threads run meanwhile, and the stepping
simulation refuses to be read from them until it returns. With simulation.threads = 0 the
thread count is chosen by timing, and the result is the one-thread run's."""
import os
import threading

import sipdem


def test_steps_release_the_gil(case):
    sim = sipdem.Simulation(case, threads=1)
    worker = threading.Thread(target=sim.step, args=(3000,))
    spins, refused = 0, 0
    worker.start()
    while worker.is_alive():
        spins += 1
        if spins % 100 == 0:
            try:
                sim.particles
            except RuntimeError:
                refused += 1
    worker.join()
    assert sim.steps == 3000
    # the main thread ran while the steps were under way: it found the simulation busy,
    # which it can only see while the stepping thread is without the GIL
    assert refused > 0


def test_threads_zero_chooses_by_timing_with_the_result_of_one(case):
    """simulation.threads = 0 (the small case's default) times one thread against all cores
    as the run goes; the run ends bit for bit where a one-thread run ends, and its summary
    counts every step on one count or the other."""
    one = sipdem.Simulation(case, threads=1)
    chosen = sipdem.Simulation(case)
    one.run()
    chosen.run()
    assert chosen.done and chosen.fingerprint == one.fingerprint
    assert chosen.steps == one.steps
    assert (chosen.particles.x == one.particles.x).all() and (chosen.particles.angle == one.particles.angle).all()
    if os.cpu_count() > 1:
        by_count = chosen.summary["performance"]["steps_by_thread_count"]
        assert sum(by_count.values()) == chosen.steps
        assert chosen.threads in (1, os.cpu_count())
