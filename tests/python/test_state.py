"""The NumPy views of the state: current after stepping, read-only, never dangling."""
import gc
import math

import numpy as np
import pytest

import sipdem
from conftest import CASE, ROOT, SETS


def test_arrays_reflect_state_after_step(case):
    sim = sipdem.Simulation(case, threads=1)
    before = sim.particles
    y0 = before.y.copy()
    sim.step(400)
    assert sim.steps == 400 and sim.time == pytest.approx(400 * sim.dt, rel=1e-9)
    now = sim.particles
    assert len(now) == sim.inserted == 80
    # the charge falls while filling: every centroid lower than at the pour
    assert np.all(now.y < y0)
    # the old view still shows the pour, the new one the state now
    np.testing.assert_array_equal(before.y, y0)
    # rigid cover: each sub-sphere sits at its host's centroid plus its turned offset, at
    # the radius of the case
    subs = sim.subspheres
    h = subs.host
    dx, dy = subs.x - now.x[h], subs.y - now.y[h]
    dist = np.hypot(dx, dy)
    assert np.ptp(dist) < 1e-12 + 0.5 * dist.max()
    assert np.allclose(subs.radius, 0.5 * sim.summary["inputs"]["subspheres"]["diameter"])
    # velocities of the sub-spheres are the host's rigid-body velocity at their offset
    np.testing.assert_allclose(subs.vx, now.vx[h] - now.omega[h] * dy, atol=1e-12)
    np.testing.assert_allclose(subs.vy, now.vy[h] + now.omega[h] * dx, atol=1e-12)
    assert now.positions.shape == (80, 2)
    assert sorted(now.id) == list(range(80))


def test_views_are_read_only(case):
    sim = sipdem.Simulation(case, threads=1)
    p = sim.particles
    for a in (p.x, p.angle, p.id, p.layer, sim.subspheres.radius, p.positions):
        with pytest.raises(ValueError):
            a[0] = 1
    with pytest.raises(ValueError):
        p.x.flags.writeable = True


def test_view_keeps_simulation_alive(case):
    sim = sipdem.Simulation(case, threads=1)
    sim.step(50)
    x = sim.particles.x
    expect = x.copy()
    # steps past a re-sort of the hosts, which reallocates the arrays in a new order:
    # the view keeps the storage it showed
    sim.step(3000)
    assert np.any(sim.particles.id != np.arange(len(x)))
    del sim
    gc.collect()
    junk = [np.full(10000, math.pi) for _ in range(100)]  # reuse freed memory, if any was freed
    np.testing.assert_array_equal(x, expect)
    del junk


def test_contacts_after_settling(case):
    sim = sipdem.Simulation(case, threads=1)
    sim.advance_to(0.15)
    c = sim.contacts()
    assert len(c["i"]) > 0
    # contact pairs overlap, and the repulsive normal force is at most k_c times the overlap
    assert np.all(c["overlap"] > 0)
    k_c = sim.summary["stiffness"]
    assert np.all(c["normal_force"] > 0)
    assert np.all(c["normal_force"] <= k_c * c["overlap"] * 1.5)
    assert np.all(c["host_i"] != c["host_j"])


def test_contacts_between_cores(case):
    """Under the spheropolygon representation a row is a host pair with its 1 or 2 manifold
    points: repulsive, at most each point's spring k_c delta and dashpot eta / sqrt(points)
    |v_n| (eq. 1, damping per host pair), Coulomb-bounded, and its contact point between the
    two centroids along the normal."""
    sim = sipdem.Simulation(sipdem.load_case(CASE, overrides=dict(SETS, **{"particles.representation": "spheropolygon"})),
                            threads=1)
    sim.advance_to(0.15)
    c = sim.contacts()
    p = sim.particles
    assert len(c["i"]) > 0
    assert set(np.unique(c["points"])) <= {1, 2} and 2 in c["points"]
    assert np.all(c["overlap"] > 0) and np.all(c["host_i"] != c["host_j"])
    resolved = sim.case.resolved()
    k_c, mu = sim.summary["stiffness"], resolved["inputs"]["contact"]["friction"]
    assert np.all(c["normal_force"] > 0)
    # |v_n| at a point is at most the centroids' relative speed plus each turn times its lever;
    # a point lies within one d_eq of the points' mean
    eta = 2 * sim.summary["damping_ratio"] * np.sqrt(k_c * resolved["mass"] / 2)
    d_eq = np.sqrt(4 * resolved["inputs"]["particles"]["area"] / np.pi)
    i, j = c["host_i"], c["host_j"]
    lever = lambda h: np.hypot(c["px"] - p.x[h], c["py"] - p.y[h]) + d_eq
    v_max = (np.hypot(p.vx[i] - p.vx[j], p.vy[i] - p.vy[j])
             + np.abs(p.omega[i]) * lever(i) + np.abs(p.omega[j]) * lever(j))
    law = c["points"] * k_c * c["overlap"] + np.sqrt(c["points"]) * eta * v_max
    assert np.all(c["normal_force"] <= law * (1 + 1e-9))
    assert np.all(np.abs(c["tangential_force"]) <= mu * c["normal_force"] * (1 + 1e-9) + 1e-12)
    # the normal from i to j: the contact point lies beyond i's centroid and short of j's
    n = np.stack([c["fx"], c["fy"]], axis=1)
    n = n / np.linalg.norm(n, axis=1)[:, None]  # nearly along the normal: |f_t| <= mu f_n
    pt = np.stack([c["px"], c["py"]], axis=1)
    xi = np.stack([p.x[c["host_i"]], p.y[c["host_i"]]], axis=1)
    xj = np.stack([p.x[c["host_j"]], p.y[c["host_j"]]], axis=1)
    assert np.all(np.sum((pt - xi) * n, axis=1) > 0) and np.all(np.sum((xj - pt) * n, axis=1) > 0)



def test_contacts_of_concave_cores():
    """Concave crosses under the spheropolygon representation are convex pieces on one host: a
    row is still one host pair, its points those of all its piece pairs' manifolds (more than
    a convex face's two where an arm lies in a notch), repulsive along the deepest one's normal."""
    case = sipdem.load_case(ROOT / "examples" / "hopper_cross.toml",
                            overrides={"particles.representation": "spheropolygon", "particles.count": 150,
                                       "output.frame_interval": 0.0})
    sim = sipdem.Simulation(case, threads=1)
    sim.advance_to(0.2)  # while most of the charge is still in the hopper
    c = sim.contacts()
    assert len(c["i"]) > 20
    assert len(set(zip(c["host_i"], c["host_j"]))) == len(c["i"])
    assert np.all(c["points"] >= 1) and np.max(c["points"]) > 2
    assert np.all(c["overlap"] > 0) and np.all(c["normal_force"] > 0)

def test_render_is_png(case):
    sim = sipdem.Simulation(case, threads=1)
    png = sim.render(colour="speed")
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and png._repr_png_() == bytes(png)


def test_render_colours_a_mixture_by_species():
    case = sipdem.load_case(CASE.parent / "hopper_circle_hexagon.toml",
                            overrides={"particles.count": 60, "simulation.end_time": 0.05})
    sim = sipdem.Simulation(case, threads=1)
    sim.advance_to(0.05)
    assert set(np.unique(sim.particles.species)) == {0, 1}
    by_species, by_layer = sim.render(colour="species"), sim.render(colour="layer")
    assert by_species[:8] == b"\x89PNG\r\n\x1a\n" and bytes(by_species) != bytes(by_layer)
