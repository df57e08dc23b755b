"""sipdem.Simulation: one hopper run, stepped from Python, with its state as NumPy arrays."""
import math
import os

import numpy as np

from . import _sipdem
from .case import Case, load_case
from .progress import ProgressBar
from .tables import table


class PNG(bytes):
    """The bytes of a PNG image; a notebook shows it inline (_repr_png_)."""

    def _repr_png_(self):
        return bytes(self)

    def save(self, path):
        with open(path, "wb") as f:
            f.write(self)


class Arrays:
    """Read-only NumPy views of one set of per-particle (or per-sub-sphere) arrays, as they
    were when taken: a later step leaves them as they are (it moves on with copies).
    Attributes are 1-D arrays; `positions` and `velocities` are (N, 2) copies."""

    def __init__(self, views):
        self.__dict__.update(views)
        self._names = list(views)

    @property
    def positions(self):
        return _frozen(np.column_stack((self.x, self.y)))

    @property
    def velocities(self):
        return _frozen(np.column_stack((self.vx, self.vy)))

    def __len__(self):
        return len(self.x)

    def __repr__(self):
        return f"<sipdem arrays of {len(self)}: {', '.join(self._names)}>"


def _frozen(a):
    a.flags.writeable = False
    return a


def _stops(result):
    """A callback stops the run by returning True (a bool, NumPy's included); any other
    value, such as a measure it computed, is ignored."""
    return isinstance(result, (bool, np.bool_)) and bool(result)


class _Callback:
    def __init__(self, fn, every, interval, sim):
        if (every is None) == (interval is None):
            raise ValueError("add_callback: give one of every (steps) and interval (s of simulated time)")
        if every is not None and (int(every) != every or every < 1):
            raise ValueError(f"add_callback: every={every!r}; expected a whole number of steps >= 1")
        if interval is not None and not interval > 0:
            raise ValueError(f"add_callback: interval={interval!r}; expected a time > 0 in s")
        self.fn, self.every, self.interval = fn, every, interval
        if every is not None:
            self.next_step = sim.steps + int(every)
        else:
            self.next_time = (math.floor(sim.time / interval + 1e-9) + 1.0) * interval

    def steps_until_due(self, sim):
        if self.every is not None:
            return max(1, self.next_step - sim.steps)
        return max(1, sim._core.steps_to(self.next_time))

    def due(self, sim):
        if self.every is not None:
            return sim.steps >= self.next_step
        return sim.time >= self.next_time - 1e-9 * self.interval

    def advance_schedule(self, sim):
        if self.every is not None:
            while self.next_step <= sim.steps:
                self.next_step += self.every
        else:
            while self.next_time <= sim.time + 1e-9 * self.interval:
                self.next_time += self.interval


class Simulation:
    """A hopper run of `case` (a Case or a case file path).

    out: a directory for the result files of `sipdem run` (series.csv, discharge.csv,
    frames, summary.json at the end); None writes nothing. force: overwrite a previous
    run there. threads: as `sipdem run --threads` (None: the case's simulation.threads,
    0 there meaning one thread or all cores, chosen by timing as the run goes). Results
    do not depend on the thread count."""

    def __init__(self, case, out=None, force=False, threads=None, *, _core=None):
        self.case = case if isinstance(case, Case) else load_case(case)
        self._core = _core if _core is not None else _sipdem.Simulation(
            self.case._r, "" if out is None else os.fspath(out), bool(force), int(threads or 0))
        self._callbacks = []

    @classmethod
    def resume(cls, dir, case=None, threads=None):
        """Continues the run in `dir` (written by `sipdem run` or by a Simulation with out=)
        from its newest valid checkpoint, appending to its files there, bit for bit as the
        uninterrupted run. `case`: the case the run was started with (checked against the
        checkpoint's fingerprint); None reads it from the run's own case.toml."""
        if case is None:
            case = os.path.join(os.fspath(dir), "case.toml")
            if not os.path.isfile(case):
                raise FileNotFoundError(f"{case}: no case.toml in the run's directory; pass the case the run "
                                        "was started with: Simulation.resume(dir, case)")
        case = case if isinstance(case, Case) else load_case(case)
        return cls(case, _core=_sipdem.Simulation.resume(case._r, os.fspath(dir), int(threads or 0)))

    # --- state ---------------------------------------------------------------------------
    time = property(lambda self: self._core.time, doc="simulated time, s since the start of filling")
    phase = property(lambda self: self._core.phase, doc='"fill", "settle" or "discharge"')
    steps = property(lambda self: self._core.steps, doc="steps taken")
    done = property(lambda self: self._core.done, doc="the run has ended (stop_reason says why)")
    stop_reason = property(lambda self: self._core.stop_reason, doc='"empty", "clogged", "end_time" or ""')
    dt = property(lambda self: self._core.dt, doc="time step, s")
    end_time = property(lambda self: self._core.end_time, doc="simulation.end_time, s")
    threads = property(lambda self: self._core.threads)
    inserted = property(lambda self: self._core.inserted, doc="particles poured")
    discharged = property(lambda self: self._core.discharged, doc="particles that have left through the orifice")
    t_open = property(lambda self: self._core.t_open, doc="s when the orifice opened, -1 before")
    out = property(lambda self: self._core.dir or None, doc="the output directory, or None")

    @property
    def fingerprint(self):
        """The run's fingerprint as in summary.json (set once the run is done)."""
        return f"{self._core.fingerprint:016x}"

    @property
    def particles(self):
        """Per host: x, y (centroid, m), angle (rad), vx, vy (m/s), omega (rad/s), id (stable
        insertion index), layer (initial height band, 0..9), shape (index into the world's
        shapes: one per species, or per drawn size), species (index of [[species]], 0 without)."""
        return Arrays(self._core.hosts())

    @property
    def subspheres(self):
        """Per sub-sphere: x, y, vx, vy, radius (m), host (index into the particle arrays)."""
        return Arrays(self._core.subspheres())

    def contacts(self):
        """The touching pairs at the current state: i, j (sub-spheres; under the spheropolygon
        representation the hosts' proxies, one per host, so a row is a host pair), host_i,
        host_j (particle indices), normal_force and tangential_force on j (N; normal > 0
        pushes j away from i), fx, fy (the force on j), px, py (contact point, m; for cores
        the mean of the manifold's points), overlap (m; the deepest point's), points (1, or
        the 1 or 2 points of a core manifold)."""
        return table(self._core.contacts())

    @property
    def summary(self):
        """summary.json of the run so far (complete once done) as a dict."""
        return self._core.summary()

    @property
    def discharge(self):
        """discharge.csv's columns (t since opening, discharged, discharged_mass, fraction),
        the rows since this object started or resumed."""
        return table(self._core.discharge())

    @property
    def series(self):
        """series.csv's columns, the rows since this object started or resumed."""
        return table(self._core.series())

    # --- stepping ----------------------------------------------------------------------
    def add_callback(self, fn, every=None, interval=None):
        """Calls fn(sim) every `every` steps or every `interval` s of simulated time while
        the simulation steps. fn may read the whole state; returning True (a bool) stops
        the run (run, step and advance_to return); other return values are ignored. An exception in fn reaches the caller of the
        stepping call, and the simulation stays usable. Returns fn (for remove_callback)."""
        self._callbacks.append(_Callback(fn, every, interval, self))
        return fn

    def remove_callback(self, fn):
        self._callbacks = [c for c in self._callbacks if c.fn is not fn]

    def step(self, n=1):
        """Takes n steps (fewer if the run ends or a callback stops it). Returns self."""
        target = self.steps + int(n)
        self._drive(lambda: target - self.steps)
        return self

    def advance_to(self, t):
        """Steps until the simulated time reaches t (or the run ends, or a callback stops it)."""
        self._drive(lambda: self._core.steps_to(t))
        return self

    def run(self, progress=False):
        """Runs to the end (or until a callback stops it) and returns the summary; with
        progress, shows a progress bar (terminal or notebook)."""
        bar = ProgressBar(self.end_time) if progress else None
        try:
            self._drive(lambda: 1 << 62, bar)
        finally:
            if bar is not None:
                bar.close(self)
        return self.summary

    def _drive(self, remaining, bar=None):
        while not self.done:
            n = remaining()
            if n <= 0:
                return
            for c in self._callbacks:
                n = min(n, c.steps_until_due(self))
            if bar is not None:
                n = min(n, 500)
            self._core.advance(n)
            if bar is not None:
                bar.update(self)
            stop = False
            for c in list(self._callbacks):
                if c.due(self):
                    c.advance_schedule(self)
                    stop = _stops(c.fn(self)) or stop
            if stop:
                return

    # --- files and pictures ------------------------------------------------------------
    def checkpoint(self, path=None):
        """Writes checkpoint_<step>.sdck into directory `path` (default: the output
        directory, recording its files' lengths so that `sipdem run --resume` and
        Simulation.resume continue them). Returns the file's path."""
        return self._core.checkpoint("" if path is None else os.fspath(path))

    def render(self, colour="layer"):
        """A picture of the hopper now, as the run's snapshots draw it: a PNG (bytes) that
        a notebook shows inline. colour: "layer" (initial height bands), "speed" or
        "species" (a mixture's [[species]])."""
        if colour not in ("layer", "speed", "species"):
            raise ValueError(f'render: colour={colour!r}; expected "layer", "speed" or "species"')
        return PNG(self._core.render(colour))

    def _repr_png_(self):
        return bytes(self.render())

    def __repr__(self):
        return (f"<sipdem.Simulation {self.case.source}: t = {self.time:.4f} s, {self.phase}, "
                f"{self.discharged}/{self.inserted} discharged>")
