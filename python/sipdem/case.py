"""Case files: load_case, Case.from_dict and CaseError, validated by the library's loader."""
import json
import math

from . import _sipdem


class CaseError(ValueError):
    """A case that does not validate. `file`, `line` and `key` name the first problem
    (`line` is None for an override or a missing key); `errors` lists every problem as
    (where, key, message), and str() gives them one per line as the CLI prints them."""

    def __init__(self, source, errors):
        self.errors = [(where, key, message) for where, key, message, _ in errors]
        where, self.key, self.message, _ = errors[0]
        self.where = where
        self.file, self.line = _split_where(where, source)
        super().__init__("\n".join(text for *_, text in errors))


def _split_where(where, source):
    if where.startswith("--set "):
        return source, None
    head, sep, tail = where.rpartition(":")
    if sep and tail.isdigit():
        return head, int(tail)
    return where, None


def _toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if not math.isfinite(v):
            return ("-" if v < 0 else "") + ("inf" if math.isinf(v) else "nan")
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    raise TypeError(f"case value {v!r}: expected a bool, number, string or list")


def _toml_text(d, prefix=""):
    lines = [f"{k} = {_toml_value(v)}" for k, v in d.items() if not isinstance(v, dict)]
    for k, v in d.items():
        if isinstance(v, dict):
            name = f"{prefix}{k}"
            lines += ["", f"[{name}]", _toml_text(v, name + ".")]
    return "\n".join(lines)


def _set_args(overrides):
    return [f"{k}={_toml_value(v)}" for k, v in (overrides or {}).items()]


class Case:
    """A validated hopper case. Make one with load_case(path) or Case.from_dict(d)."""

    def __init__(self, resolved, source):
        self._r = resolved
        self.source = source

    @staticmethod
    def from_dict(d, overrides=None, source="<dict>"):
        """A case from a dict of sections, as the TOML file would hold them:
        {"particles": {"sides": 6, "count": 300}, "hopper": {"orifice": 0.025}}."""
        text = _toml_text(d) + "\n"
        r, errors = _sipdem.parse_case(text, source, _set_args(overrides))
        if r is None:
            raise CaseError(source, errors)
        return Case(r, source)

    def resolved(self):
        """The settings as resolved, with the derived values and their reasons: the
        `inputs`, `dt`, `stiffness`, the skin's reason and the limits of summary.json."""
        r = self._r
        d = {"inputs": r.inputs(), "representation": r.representation, "dt": r.dt, "dt_reason": r.dt_reason,
             "dt_limits": r.dt_limits, "skin_reason": r.skin_reason, "stiffness": r.k_c,
             "stiffness_reason": r.k_c_reason, "damping_ratio": r.zeta,
             "mass": r.mass, "inertia": r.inertia, "bed_height": r.bed_height,
             "fingerprint": f"{r.fingerprint:016x}"}
        if r.k_r_reason:
            d["restoring_stiffness_reason"] = r.k_r_reason
            d["restoring_damping_reason"] = r.eta_r_reason
        return d

    def describe(self):
        """The resolved case as TOML with a comment giving the reason of each derived value
        (what `sipdem check` prints)."""
        return self._r.describe()

    @property
    def dt(self):
        return self._r.dt

    @property
    def end_time(self):
        return self._r.end_time

    def __repr__(self):
        return f"<sipdem.Case {self.source} dt={self._r.dt:.4g} s>"


def load_case(path, overrides=None):
    """Loads and validates a case file; `overrides` maps "section.key" to a value, as
    `sipdem run --set section.key=value` does. Raises CaseError naming file, line and key."""
    path = str(path)
    r, errors = _sipdem.load_case(path, _set_args(overrides))
    if r is None:
        raise CaseError(path, errors)
    return Case(r, path)
