"""Stepping releases the GIL: other Python threads run meanwhile, and the stepping
simulation refuses to be read from them until it returns."""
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
