#!/usr/bin/env python3
"""Plots and report of a sipdem study; run by `sipdem study` after it aggregates.

    study_plots.py roundness|beverloo|fidelity STUDY_DIR

Reads what the study wrote (study.toml, study_run.json, cases.csv, summary.csv,
summary.md, beverloo.json or fidelity.json, and each case's discharge.csv and
snapshots/*.png) and writes
STUDY_DIR/plots/*.png and *.svg, report.md, and report.html with the images embedded
(base64) so that it opens without a server. Needs matplotlib and numpy (Debian:
python3-matplotlib, python3-numpy).
"""
import base64
import csv
import html
import json
import math
import sys
import tomllib
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # no display: files only
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

CIRCLE_GAP = 2  # the circle is drawn this far right of the most-sided polygon


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def num(s):
    """A CSV cell as a float; empty cells (no value) become NaN."""
    return float(s) if s not in ("", None) else math.nan


def save(fig, plots, name):
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(plots / f"{name}.{ext}", dpi=120)
    plt.close(fig)
    return plots / f"{name}.png"


def series_id(*parts):
    """The SVG group id of a plotted series, "series-70-circle": tests find each series by it."""
    return "series-" + "-".join(f"{p:g}" if isinstance(p, float) else str(p) for p in parts)


def side_position(sides, max_sides):
    return max_sides + CIRCLE_GAP if sides == 0 else sides


def side_axis(ax, rows):
    sides = sorted({int(r["sides"]) for r in rows})
    max_sides = max([s for s in sides if s > 0], default=0)
    ax.set_xticks([side_position(s, max_sides) for s in sides])
    ax.set_xticklabels(["circle" if s == 0 else str(s) for s in sides])
    ax.set_xlabel("number of sides")
    return max_sides


def case_shapes(cases):
    """The study's shape names in its order (a vertices file's case shape is its stem)."""
    return list(dict.fromkeys(c["shape"] for c in cases))


def regular(rows):
    """The rows of regular polygons and the circle: those with a number of sides."""
    return [r for r in rows if r["sides"] != ""]


def by_angle(rows):
    angles = sorted({num(r["base_angle"]) for r in rows})
    return [(a, [r for r in rows if num(r["base_angle"]) == a]) for a in angles]


# --- figures of the roundness study ---------------------------------------------------


def discharge_curves(study, cases, plots):
    """Discharged fraction vs time, one panel per base angle, one curve per shape (the mean
    over the seeds on a common time grid)."""
    finished = [c for c in cases if c["status"] == "finished"]
    angles = sorted({num(c["base_angle"]) for c in finished})
    fig, axes = plt.subplots(1, len(angles), figsize=(4.2 * len(angles), 3.6), squeeze=False, sharey=True)
    for ax, angle in zip(axes[0], angles):
        for shape in case_shapes(cases):
            runs = []
            for c in finished:
                if c["shape"] == shape and num(c["base_angle"]) == angle:
                    d = read_csv(Path(c["dir"]) / "discharge.csv")
                    runs.append((np.array([num(r["t"]) for r in d]), np.array([num(r["fraction"]) for r in d])))
            if not runs:
                continue
            grid = np.linspace(0.0, max(t[-1] for t, _ in runs), 400)
            mean = np.mean([np.interp(grid, t, f, right=f[-1]) for t, f in runs], axis=0)
            ax.plot(grid, mean, label=shape, gid=series_id(angle, shape))
        ax.set_title(f"base angle {angle:g}°")
        ax.set_xlabel("time since opening (s)")
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("discharged fraction")
    axes[0][-1].legend(fontsize=8)
    return save(fig, plots, "discharge_fraction")


def flow_rate_vs_sides(rows, plots):
    fig, ax = plt.subplots(figsize=(6, 4))
    max_sides = side_axis(ax, rows)
    for angle, group in by_angle(rows):
        group = sorted(group, key=lambda r: side_position(int(r["sides"]), max_sides))
        x = [side_position(int(r["sides"]), max_sides) for r in group]
        y = [num(r["flow_rate_particles_per_second_mean"]) for r in group]
        err = [0.0 if math.isnan(num(r["flow_rate_particles_per_second_sd"])) else
               num(r["flow_rate_particles_per_second_sd"]) for r in group]
        ax.errorbar(x, y, yerr=err, marker="o", capsize=3, label=f"{angle:g}°")[0].set_gid(series_id(angle))
    ax.set_ylabel("flow rate (particles/s)")
    ax.set_title("flow rate (fit of 20–80 % discharged), mean ± sd over seeds")
    ax.legend(title="base angle")
    ax.grid(alpha=0.3)
    return save(fig, plots, "flow_rate_vs_sides")


def flow_rate_vs_roundness(rows, plots):
    """Every shape, regular or not, at its roundness 4 pi A / P^2; each point named."""
    fig, ax = plt.subplots(figsize=(6, 4))
    for angle, group in by_angle(rows):
        group = sorted(group, key=lambda r: num(r["roundness"]))
        x = [num(r["roundness"]) for r in group]
        y = [num(r["flow_rate_particles_per_second_mean"]) for r in group]
        err = [0.0 if math.isnan(num(r["flow_rate_particles_per_second_sd"])) else
               num(r["flow_rate_particles_per_second_sd"]) for r in group]
        ax.errorbar(x, y, yerr=err, marker="o", capsize=3, linestyle="none",
                    label=f"{angle:g}°")[0].set_gid(series_id("roundness", angle))
        for r, xi, yi in zip(group, x, y):
            ax.annotate(r["shape"], (xi, yi), fontsize=7, xytext=(3, 3), textcoords="offset points")
    ax.set_xlabel("roundness 4πA/P²")
    ax.set_ylabel("flow rate (particles/s)")
    ax.set_title("flow rate (fit of 20–80 % discharged), mean ± sd over seeds")
    ax.legend(title="base angle")
    ax.grid(alpha=0.3)
    return save(fig, plots, "flow_rate_vs_roundness")


def voidage_vs_sides(rows, plots):
    columns = [("voidage_at_opening_mean", "bed before opening"), ("voidage_steady_mean", "bed, steady discharge")]
    if any(not math.isnan(num(r["orifice_voidage_steady_mean"])) for r in rows):
        columns += [("orifice_voidage_at_opening_mean", "orifice, before opening"),
                    ("orifice_voidage_steady_mean", "orifice, steady discharge")]
    fig, axes = plt.subplots(1, len(columns), figsize=(3.6 * len(columns), 3.6), squeeze=False)
    for ax, (col, title) in zip(axes[0], columns):
        max_sides = side_axis(ax, rows)
        for angle, group in by_angle(rows):
            group = sorted(group, key=lambda r: side_position(int(r["sides"]), max_sides))
            ax.plot([side_position(int(r["sides"]), max_sides) for r in group], [num(r[col]) for r in group],
                    marker="o", label=f"{angle:g}°", gid=series_id(col, angle))
        ax.set_title(title)
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("voidage")
    axes[0][-1].legend(title="base angle", fontsize=8)
    return save(fig, plots, "voidage_vs_sides")


def snapshot_frames(case_dir, n=4):
    """The last snapshot before the orifice opens and n - 1 spread over the discharge."""
    frames = sorted((case_dir / "snapshots").glob("*.png"))
    if not frames:
        return []
    summary = json.loads((case_dir / "summary.json").read_text())
    interval = summary["inputs"]["output"]["frame_interval"]
    opening = summary.get("opening_time") or 0.0
    first = min(len(frames) - 1, max(0, int(opening / interval)))
    later = frames[first + 1:]
    spread = sorted({int(round(i)) for i in np.linspace(0, len(later) - 1, n - 1)}) if later else []
    return [frames[first]] + [later[i] for i in spread]


def snapshots(study, cases, plots):
    """The extreme shapes of the study side by side (middle base angle, seed 1), as the run
    rendered them (coloured by initial height layer). None if the runs wrote no snapshots."""
    names = case_shapes(cases)
    shapes = [names[0], names[-1]] if len(names) > 1 else names
    angles = sorted(study["base_angles"])
    angle = angles[len(angles) // 2]
    rows = []
    for shape in shapes:
        for c in cases:
            if (c["shape"] == shape and num(c["base_angle"]) == angle and c["seed"] == "1"
                    and c["status"] == "finished"):
                frames = snapshot_frames(Path(c["dir"]))
                if frames:
                    rows.append((shape, frames))
    if not rows:
        return None
    cols = max(len(f) for _, f in rows)
    h, w = plt.imread(rows[0][1][0]).shape[:2]
    fig, axes = plt.subplots(len(rows), cols, figsize=(3.2 * cols, (3.2 * h / w + 0.4) * len(rows)), squeeze=False)
    for (shape, frames), line in zip(rows, axes):
        for ax in line:
            ax.axis("off")
        for ax, frame in zip(line, frames):
            ax.imshow(plt.imread(frame))
        line[0].set_title(shape, loc="left")
    fig.suptitle(f"discharge at base angle {angle:g}° (colour: initial height layer)")
    return save(fig, plots, "snapshots")


# --- figure of the Beverloo study ----------------------------------------------------


def beverloo_plot(bev, plots):
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for g in bev["groups"]:
        pts = g["points"]
        if not pts:
            continue
        D = np.array([p["orifice"] for p in pts])
        W = np.array([p["flow_kg_per_second_per_metre"] for p in pts])
        sd = np.array([p["flow_sd"] or 0.0 for p in pts])
        rho_b = np.array([p["bulk_density"] for p in pts])
        label = f"{g['shape']}, {g['base_angle']:g}°"
        axes[0].errorbar(D * 1e3, W, yerr=sd, fmt="o", capsize=3, label=label)
        Dg = np.linspace(D.min() * 0.9, D.max() * 1.05, 200)
        for fit, style, name in ((g["fit"], "-", "n = 3/2"), (g["free_exponent_fit"], "--", "n free")):
            if fit:
                opening = np.clip(Dg - fit["k"] * g["d"], 0.0, None)
                W_fit = fit["C"] * rho_b.mean() * math.sqrt(bev["g"]) * opening ** fit["n"]
                axes[0].plot(Dg * 1e3, W_fit, style,
                             label=f"fit {name}: C = {fit['C']:.3f}, k = {fit['k']:.2f}, n = {fit['n']:.2f}")
        axes[1].plot(D * 1e3, (W / (rho_b * math.sqrt(bev["g"]))) ** (2 / 3), "o", label=label)
        if g["fit"]:
            f = g["fit"]
            axes[1].plot(Dg * 1e3, f["C"] ** (2 / 3) * (Dg - f["k"] * g["d"]), "-", label="fit n = 3/2")
    axes[0].set_xlabel("orifice width D (mm)")
    axes[0].set_ylabel("flow rate W (kg/s per m of depth)")
    axes[0].legend(fontsize=7)
    axes[1].set_xlabel("orifice width D (mm)")
    axes[1].set_ylabel("(W / (ρ_b √g))^(2/3)  (m)")
    axes[1].set_title("linearised: straight line, intercept at D = k d")
    axes[1].legend(fontsize=7)
    for ax in axes:
        ax.grid(alpha=0.3)
    return save(fig, plots, "beverloo")


# --- figures of the fidelity study ----------------------------------------------------


def by_configuration(rows, configurations):
    return [(c, [r for r in rows if r["configuration"] == c]) for c in configurations]


def flow_rate_by_configuration(rows, configurations, plots):
    """Flow rate against the number of sides, one panel per base angle, one line per
    configuration, error bars: sd over the seeds."""
    angles = by_angle(rows)
    fig, axes = plt.subplots(1, len(angles), figsize=(4.6 * len(angles), 3.8), squeeze=False, sharey=True)
    for ax, (angle, group) in zip(axes[0], angles):
        max_sides = side_axis(ax, rows)
        for conf, mine in by_configuration(group, configurations):
            mine = sorted(mine, key=lambda r: side_position(int(r["sides"]), max_sides))
            if not mine:
                continue
            err = [0.0 if math.isnan(num(r["flow_rate_particles_per_second_sd"])) else
                   num(r["flow_rate_particles_per_second_sd"]) for r in mine]
            ax.errorbar([side_position(int(r["sides"]), max_sides) for r in mine],
                        [num(r["flow_rate_particles_per_second_mean"]) for r in mine], yerr=err, marker="o",
                        capsize=3, label=conf)[0].set_gid(series_id(angle, conf))
        ax.set_title(f"base angle {angle:g}°")
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("flow rate (particles/s)")
    axes[0][-1].legend(title="configuration", fontsize=8)
    return save(fig, plots, "flow_rate_vs_sides_by_configuration")


def probe_by_configuration(rows, configurations, plots):
    """The probe's face restitution and face-on-face onset angle against the number of
    sides, one line per configuration. None if no probe finished."""
    first = [r for r in rows if num(r["base_angle"]) == num(rows[0]["base_angle"])]
    columns = [("face_restitution", "face restitution (wall)"), ("corner_restitution", "corner restitution (wall)"),
               ("face_on_face_onset_deg", "face-on-face onset (deg)")]
    if all(math.isnan(num(r[c])) for r in first for c, _ in columns):
        return None
    fig, axes = plt.subplots(1, len(columns), figsize=(4.2 * len(columns), 3.6), squeeze=False)
    for ax, (col, title) in zip(axes[0], columns):
        max_sides = side_axis(ax, first)
        for conf, mine in by_configuration(first, configurations):
            mine = sorted(mine, key=lambda r: side_position(int(r["sides"]), max_sides))
            if mine:
                ax.plot([side_position(int(r["sides"]), max_sides) for r in mine], [num(r[col]) for r in mine],
                        marker="o", label=conf, gid=series_id(col, conf))
        ax.set_title(title)
        ax.grid(alpha=0.3)
    axes[0][-1].legend(title="configuration", fontsize=8)
    return save(fig, plots, "probe_vs_sides_by_configuration")


# --- the report: one list of blocks, rendered as Markdown and as HTML ---------------


def md_table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + " --- |" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(lines)


def render_markdown(blocks):
    out = []
    for kind, *a in blocks:
        if kind == "h1":
            out.append(f"# {a[0]}")
        elif kind == "h2":
            out.append(f"## {a[0]}")
        elif kind == "p":
            out.append(a[0])
        elif kind == "table":
            out.append(md_table(a[0], a[1]))
        elif kind == "img":
            out.append(f"![{a[1]}](plots/{a[0].name})\n\n*{a[1]}* ([SVG](plots/{a[0].with_suffix('.svg').name}))")
    return "\n\n".join(out) + "\n"


def render_html(blocks, title):
    out = [f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>{html.escape(title)}</title>",
           "<style>body{font-family:sans-serif;max-width:1100px;margin:2em auto}"
           "table{border-collapse:collapse}td,th{border:1px solid #aaa;padding:2px 6px;font-size:90%}"
           "img{max-width:100%}</style></head><body>"]
    for kind, *a in blocks:
        if kind in ("h1", "h2", "p"):
            out.append(f"<{kind}>{html.escape(a[0])}</{kind}>")
        elif kind == "table":
            out.append("<table><tr>" + "".join(f"<th>{html.escape(h)}</th>" for h in a[0]) + "</tr>")
            out += ["<tr>" + "".join(f"<td>{html.escape(str(c))}</td>" for c in r) + "</tr>" for r in a[1]]
            out.append("</table>")
        elif kind == "img":
            data = base64.b64encode(a[0].read_bytes()).decode()
            out.append(f"<figure><img src='data:image/png;base64,{data}' alt='{html.escape(a[1])}'>"
                       f"<figcaption>{html.escape(a[1])}</figcaption></figure>")
    out.append("</body></html>")
    return "\n".join(out)


def summary_table(study_dir):
    """The table of summary.md (without its title line) as header and rows."""
    lines = [ln for ln in (study_dir / "summary.md").read_text().splitlines() if ln.startswith("|")]
    cells = [[c.strip() for c in ln.strip("|").split("|")] for ln in lines]
    return cells[0], cells[2:]


def what_was_run(study, run, cases):
    finished = sum(c["status"] == "finished" for c in cases)
    cpu = 0.0
    for c in cases:
        if c["status"] == "finished":
            cpu += json.loads((Path(c["dir"]) / "summary.json").read_text())["wall_seconds"]
    sets = ", ".join(study["set"]) or "none"
    model = (f"model {study['model']}" if "model" in study else
             f"configurations {', '.join(study['configurations'])}")
    probes = (f" {run['probes']} probes ({run['probes_run']} run now, {run['probes_failed']} failed)."
              if run.get("probes") else "")
    return ("p", f"Preset {study['preset']}: {study['count']} particles per case, {model}; "
                 f"shapes {', '.join(study['shapes'])}; base angles {', '.join(f'{a:g}' for a in study['base_angles'])}"
                 f" degrees; orifice {', '.join(f'{d * 1e3:g}' for d in study['orifices'])} mm; {study['repeats']} "
                 f"seed(s) each; further case keys: {sets}. {len(cases)} cases, {finished} finished, "
                 f"{run['cases_failed']} failed; this invocation ran {run['cases_run']} and kept "
                 f"{run['cases_skipped']} finished before, in {run['wall_seconds']:.0f} s wall with {run['jobs']} "
                 f"at a time on {run['ranks']} rank(s); the finished cases took {cpu:.0f} s of run time in all. "
                 f"{probes} Settings: study.toml; every case's inputs: cases/<name>/summary.json.")


def roundness_trend(rows):
    """Per base angle: does the flow rate rise with roundness (Spearman rank correlation)?"""
    out = []
    for angle, group in by_angle(rows):
        pts = sorted((num(r["roundness"]), num(r["flow_rate_particles_per_second_mean"])) for r in group)
        pts = [p for p in pts if not math.isnan(p[1])]
        if len(pts) < 3:
            continue
        rank = lambda v: np.argsort(np.argsort(v))  # noqa: E731
        rho = np.corrcoef(rank([p[0] for p in pts]), rank([p[1] for p in pts]))[0, 1]
        monotonic = all(b[1] > a[1] for a, b in zip(pts, pts[1:]))
        out.append([f"{angle:g}", f"{rho:+.2f}", "yes" if monotonic else "no",
                    f"{pts[0][1]:.1f}", f"{pts[-1][1]:.1f}"])
    return out


def circle_beverloo(bev):
    rows = []
    for g in bev["groups"]:
        if g["sides"] != 0:
            continue
        for p in g["points"]:
            phi = p["bulk_density"] / g["density"]
            rows.append([f"{g['base_angle']:g}", f"{p['orifice'] * 1e3:g}", f"{phi:.3f}",
                         f"{p['flow_kg_per_second_per_metre']:.3g}", f"{p['C_at_reference_k']:.3f}"])
    return rows


def roundness_report(study_dir, study, run, cases):
    plots = study_dir / "plots"
    rows = read_csv(study_dir / "summary.csv")
    bev = json.loads((study_dir / "beverloo.json").read_text())
    header, table = summary_table(study_dir)
    blocks = [("h1", "sipdem roundness study"), ("h2", "What was run"), what_was_run(study, run, cases),
              ("h2", "Results"), ("p", "Mean ± sample standard deviation over the seeds. Flow rate: slope of a "
                                       "line through the discharge curve between 20 % and 80 % discharged. "
                                       "Voidage, steady discharge: mean of series.csv rows in that window."),
              ("table", header, table), ("h2", "Figures")]
    blocks.append(("img", discharge_curves(study, cases, plots), "Discharged fraction against time"))
    polygons = regular(rows)
    if polygons:
        blocks.append(("img", flow_rate_vs_sides(polygons, plots), "Flow rate against the number of sides"))
        blocks.append(("img", voidage_vs_sides(polygons, plots), "Voidage against the number of sides"))
    if len(polygons) < len(rows):
        blocks.append(("img", flow_rate_vs_roundness(rows, plots),
                       "Flow rate against roundness, every shape (rectangles and outlines have no number of sides)"))
    snap = snapshots(study, cases, plots)
    if snap:
        blocks.append(("img", snap, "Snapshots of the discharge of the extreme shapes"))
    else:
        blocks.append(("p", "Snapshots: the runs wrote no snapshots/*.png (output.frame_interval = 0?), so "
                            "there is no snapshot figure."))
    trend = roundness_trend(rows)
    if trend:
        blocks += [("h2", "Flow rate against roundness"),
                   ("p", "Spearman rank correlation of the mean flow rate with roundness at each base angle, "
                         "and whether it rises at every step of roundness."),
                   ("table", ["base angle (deg)", "rank correlation", "rises at every step",
                              "least round (particles/s)", "roundest (particles/s)"], trend)]
    circles = circle_beverloo(bev)
    blocks.append(("h2", "Circles against the 2D Beverloo law"))
    if circles:
        blocks += [("p", f"W = C ρ_b √g (D − k d)^(3/2) per metre of depth, ρ_b = (1 − voidage at opening) ρ, "
                         f"d = d_eq. With the literature's k = {bev['reference_k']}, each measured rate implies the "
                         f"C below; the literature gives C ≈ {bev['literature_C_range'][0]}–"
                         f"{bev['literature_C_range'][1]} (docs/validation.md; flat-bottomed slots: a hopper's "
                         "inclined walls raise the rate). `sipdem study beverloo` fits C and k over orifice widths."),
                   ("table", ["base angle (deg)", "D (mm)", "solid fraction φ", "W (kg/s/m)",
                              f"C at k = {bev['reference_k']}"], circles)]
    else:
        blocks.append(("p", "The study has no finished circle case."))
    return blocks


def beverloo_report(study_dir, study, run, cases):
    plots = study_dir / "plots"
    bev = json.loads((study_dir / "beverloo.json").read_text())
    header, table = summary_table(study_dir)
    blocks = [("h1", "sipdem Beverloo study"), ("h2", "What was run"), what_was_run(study, run, cases),
              ("h2", "Results"), ("table", header, table),
              ("h2", "Fit of the 2D Beverloo law"),
              ("p", "W = C ρ_b √g (D − k d)^n per metre of depth, ρ_b = (1 − voidage at opening) ρ, d = d_eq. "
                    "n = 3/2: least squares of (W/(ρ_b √g))^(2/3) against D; n free: least squared log "
                    "residual over k, C and n. Literature: C ≈ 0.5–1.1, k ≈ 1–2 (docs/validation.md). A small bed "
                    "(the quick preset) empties through the wide orifices before its flow is steady, which "
                    "bends the curve below the 3/2 law: judge the law on the default or paper preset. "
                    "Base angle 0 is the flat-bottomed silo (0.1 m wide, or 2.5 widest orifices, with at least the "
                    "grains of a bed two widest orifices high): its cases end "
                    "half a second after the flow stops on the residual heap, which the table counts as a clog.")]
    fits = []
    for g in bev["groups"]:
        for name, f in (("n = 3/2", g["fit"]), ("n free", g["free_exponent_fit"])):
            fits.append([g["shape"], f"{g['base_angle']:g}", name] +
                        ([f"{f['C']:.3f}", f"{f['k']:.2f}", f"{f['n']:.2f}", f"{100 * f['rms_relative_error']:.1f} %"]
                         if f else ["-", "-", "-", "too few orifice widths"]))
    blocks.append(("table", ["shape", "base angle (deg)", "fit", "C", "k", "n", "rms error of W"], fits))
    blocks.append(("img", beverloo_plot(bev, plots), "Flow rate against orifice width, with the fits"))
    return blocks


def fmt(v, spec):
    return "-" if v is None or (isinstance(v, float) and math.isnan(v)) else format(v, spec)


def effect_sentence(e, confs):
    """One shape effect in words, from its values (fidelity.json)."""
    values = e["values"]
    first = next((v for v in values if v), None)
    if first is None:
        return "not measured"
    if e["holds_in_every_configuration"]:
        words = "holds in every configuration"
    else:
        parts = []
        if e["differing"]:
            parts.append("reverses in " + ", ".join(e["differing"]))
        if e["missing"]:
            parts.append("not measured in " + ", ".join(e["missing"]))
        words = "; ".join(parts)
    if e["within_spread"]:
        words += " (within two standard errors of zero in " + ", ".join(e["within_spread"]) + ")"
    return words


def effect_name(e, sign):
    if e["effect"].startswith("rank"):
        return "flow rate rises with the number of sides" if sign > 0 else "flow rate falls with the number of sides"
    a, b = e["effect"][5:].split(") - flow(")
    b = b.rstrip(")")
    return f"{a}s flow faster than {b}s" if sign > 0 else f"{b}s flow faster than {a}s"


def fidelity_report(study_dir, study, run, cases):
    plots = study_dir / "plots"
    rows = read_csv(study_dir / "summary.csv")
    found = json.loads((study_dir / "fidelity.json").read_text())
    confs = [c["name"] for c in found["configurations"]]
    conf_table = [[c["name"], ", ".join(c["keys"]), c["removes"]] for c in found["configurations"]]
    blocks = [("h1", "sipdem fidelity study"), ("h2", "What was run"), what_was_run(study, run, cases),
              ("p", "The roundness study under each configuration; each removes one more artefact of the paper's "
                    "sub-sphere cover than the one before it. The probe (`sipdem probe`) measures per shape and "
                    "configuration what the cover makes of the contact law."),
              ("table", ["configuration", "case keys", "removes"], conf_table),
              ("h2", "Results"),
              ("p", "Flow rate: mean ± sample standard deviation over the seeds (fit of 20–80 % discharged). Probe: "
                    "restitution of a face-down and a corner-down drop on a wall, tilt at which a particle resting "
                    "face-on on a fixed copy slides or tips, envelope area over the nominal area A.")]
    table = []
    for r in rows:
        sd = num(r["flow_rate_particles_per_second_sd"])
        flow = fmt(num(r["flow_rate_particles_per_second_mean"]), ".1f") + ("" if math.isnan(sd) else f" ± {sd:.1f}")
        table.append([r["configuration"], r["shape"], f"{num(r['base_angle']):g}", r["repeats"], flow, r["clogs"],
                      fmt(num(r["face_restitution"]), ".3f"), fmt(num(r["corner_restitution"]), ".3f"),
                      fmt(num(r["face_on_face_onset_deg"]), ".1f"), r["onset_mode"] or "-",
                      fmt(num(r["envelope_area_over_A"]), ".3f")])
    blocks.append(("table", ["configuration", "shape", "base angle (deg)", "repeats", "flow rate (particles/s)",
                             "clogs", "face e", "corner e", "onset (deg)", "onset mode", "envelope area / A"], table))
    polygons = regular(rows)
    blocks.append(("h2", "Figures"))
    if polygons:
        blocks.append(("img", flow_rate_by_configuration(polygons, confs, plots),
                       "Flow rate against the number of sides, per configuration (error bars: sd over seeds)"))
    probe_fig = probe_by_configuration(polygons, confs, plots) if polygons else None
    if probe_fig:
        blocks.append(("img", probe_fig, "Probe figures against the number of sides, per configuration"))
    effects = []
    for e in found["effects"]:
        first = next((v for v in e["values"] if v), None)
        unit = ".2f" if e["effect"].startswith("rank") else "+.1f"
        effects.append([effect_name(e, first) if first else e["effect"], f"{e['base_angle']:g}"] +
                       [fmt(v, unit) for v in e["values"]] + [effect_sentence(e, confs)])
    blocks += [("h2", "Shape effects in every configuration"),
               ("p", "Each effect as the first configuration shows it, and whether every other configuration shows "
                     "it with the same sign. Values: the flow-rate difference (particles/s) or the rank correlation "
                     "of flow rate with the number of sides (circle roundest)."),
               ("table", ["effect", "base angle (deg)"] + confs + ["verdict"], effects)]
    ratios, steps = [], []
    for s in found["shares"]:
        ratios.append([s["ratio"], f"{s['base_angle']:g}"] + [fmt(v, ".3f") for v in s["ratios"]] +
                      [fmt(s["remaining_share"], ".0%")])
        for st in s["steps"]:
            steps.append([s["ratio"], f"{s['base_angle']:g}", f"{st['from']} → {st['to']}", st["removes"],
                          fmt(st["change"], "+.3f"), fmt(st["share_of_paper_effect"], ".0%")])
    blocks += [("h2", "How much of the paper model's roundness effect each artefact accounts for"),
               ("p", "Roundness effect E = flow-rate ratio − 1 per configuration. A step's change is E(from) − E(to); "
                     "its share is that change over E(paper). The shares of the steps and what remains in the last "
                     "configuration add up to 100 %. Shares need the paper configuration."),
               ("table", ["ratio", "base angle (deg)"] + confs + ["remains in " + (confs[-1] if confs else "-")],
                ratios),
               ("table", ["ratio", "base angle (deg)", "step", "removes", "change of E", "share of E(paper)"], steps)]
    return blocks


def main(argv):
    kinds = {"roundness": roundness_report, "beverloo": beverloo_report, "fidelity": fidelity_report}
    if len(argv) != 3 or argv[1] not in kinds:
        print("usage: study_plots.py roundness|beverloo|fidelity STUDY_DIR", file=sys.stderr)
        return 2
    study_dir = Path(argv[2])
    study = tomllib.loads((study_dir / "study.toml").read_text())["study"]
    run = json.loads((study_dir / "study_run.json").read_text())
    cases = read_csv(study_dir / "cases.csv")
    (study_dir / "plots").mkdir(exist_ok=True)
    blocks = kinds[argv[1]](study_dir, study, run, cases)
    (study_dir / "report.md").write_text(render_markdown(blocks))
    (study_dir / "report.html").write_text(render_html(blocks, blocks[0][1]))
    print(f"plots in {study_dir / 'plots'}; report: {study_dir / 'report.md'}, {study_dir / 'report.html'}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
