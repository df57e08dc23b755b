"""The progress bar of Simulation.run(progress=True): tqdm's (a widget in a notebook) when
tqdm is installed, else one line redrawn on stderr, which terminals and notebooks both
show in place; to a file or a log, a plain line every few seconds."""
import sys
import time


class ProgressBar:
    def __init__(self, end_time):
        self.end_time = end_time
        self.start = self.last = time.monotonic()
        self.bar = None
        try:
            from tqdm.auto import tqdm
            self.bar = tqdm(total=round(end_time, 6), unit="s", unit_scale=False, desc="sipdem run")
        except ImportError:
            out = sys.stderr
            self.in_place = "ipykernel" in sys.modules or (hasattr(out, "isatty") and out.isatty())

    def update(self, sim, final=False):
        now = time.monotonic()
        if self.bar is not None:
            self.bar.n = round(min(sim.time, self.end_time), 6)
            self.bar.set_postfix(phase=sim.phase, discharged=f"{sim.discharged}/{sim.inserted}", refresh=False)
            self.bar.refresh()
            return
        if not final and now - self.last < (0.2 if self.in_place else 5.0):
            return
        self.last = now
        frac = min(1.0, sim.time / self.end_time) if self.end_time > 0 else 1.0
        filled = int(30 * frac)
        line = (f"[{'#' * filled}{'.' * (30 - filled)}] t = {sim.time:.3f} / {self.end_time:g} s  {sim.phase:<9}  "
                f"discharged {sim.discharged}/{sim.inserted}  {now - self.start:.0f} s wall")
        sys.stderr.write(("\r" + line) if self.in_place else (line + "\n"))
        sys.stderr.flush()

    def close(self, sim):
        if self.bar is not None:
            self.update(sim)
            self.bar.close()
            return
        self.update(sim, final=True)
        if self.in_place:
            sys.stderr.write("\n")
            sys.stderr.flush()
