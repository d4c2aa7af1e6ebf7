#!/usr/bin/env python3
"""Error against run time, each error measured against what its case converges to: writes the section
"Error against run time" of docs/benchmarks.md and docs/images/error_vs_time_<case>.png.

    .venv/bin/python scripts/error_vs_time.py [--threads 2] [--fresh] [--plunge PATH]
        [--dualsphysics out/dualsphysics] [--only CASE,...]

Cases (every error computed from the runs' own outputs):
- greenhow_lin: the Greenhow & Lin entry (scenes/greenhow_lin_rho500.toml) at dx 10 / 5 / 2.5 mm and Courant
  0.2 and 0.1; RMS of the penetration from the boundary-element curve (Sun & Faltinsen 2006) up to 0.12 s, and
  from the experiment as a second column (the converged solution lies 7.6 mm from it: no target). Beside
  them, DualSPHysics on the same case (peers/dualsphysics) from the folders under --dualsphysics
  (dp<mm>/result/summary.json with `wall_time_s` and `rms_bem_m`), when they are there.
- still_tank: 1 s of still water at spacings that divide the basin (20, 10, 5, 4, 2.5 mm); the relative L2
  error of p against ρg(d − y).
- buoyancy: the fixed cylinder 0.15 m deep (scenes/buoyancy.toml, 0.5 s) at dx 10 / 5 / 2.5 mm; the vertical
  load's relative error against ρgπr².
- reference_drop: scenes/seed_rho500.toml to 1.5 s at dx 20 / 10 / 5 mm; the peak right-wall load and the
  peak run-up on the right wall against the series' own extrapolation by `plunge converge` (Celik et al.
  2008; a series that is not monotone has no extrapolation, and the chart then says so).
- driven_cylinder: the driven cylinder's Ca against linear potential flow from rest and its unexplained part, from
  scripts/convergence.py's runs (out/convergence/results.json), not rerun here.

Runs go to out/error_vs_time/<name>/, one at a time with --threads solver threads (default 2), each timed
here (wall clock of the process, peak resident memory) and reused while record.json names the same binary.
"""

import argparse
import csv
import hashlib
import json
import math
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from report_sections import replace_section  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "out" / "error_vs_time"
REPORT = ROOT / "docs" / "benchmarks.md"
TITLE = "## Error against run time"
BEM = ROOT / "data" / "sun_faltinsen_2006_bem_rho500_penetration.csv"
EXPERIMENT = ROOT / "data" / "greenhow_lin_1983_rho500_penetration.csv"

GL_SCENE = "scenes/greenhow_lin_rho500.toml"
# The entry's three series: the default at Courant 0.2 (dx 20 too, for `plunge converge` on 20 / 10 / 5 mm) and
# 0.1, and Courant 0.1 with the near-surface density band, with which dx 2.5 mm runs through. The default at
# Courant 0.1 and dx 2.5 mm throws a splash particle at about 0.108 s and is not run here
# (docs/notes/small_courant_numbers.md; docs/robustness.md, "Known limit").
NEAR_SURFACE = "_near_surface"
GL_SERIES = [(0.2, (20, 10, 5, 2.5), ""), (0.1, (10, 5), ""), (0.1, (10, 5, 2.5), NEAR_SURFACE)]
CASES = {
    "greenhow_lin": [(f"greenhow_lin_dx{dx:g}_cfl{cfl:g}{band}", GL_SCENE, dx,
                      [f"numerics.cfl={cfl}", "run.picture_times=[]"]
                      + (['numerics.density_band="near_surface"'] if band else []))
                     for cfl, spacings, band in GL_SERIES for dx in spacings],
    "still_tank": [(f"still_tank_dx{dx:g}", "scenes/still_tank.toml", dx, []) for dx in (20, 10, 5, 4, 2.5)],
    "buoyancy": [(f"buoyancy_dx{dx:g}", "scenes/buoyancy.toml", dx, ["run.t_end=0.5", "run.output_interval=0.01"])
                 for dx in (10, 5, 2.5)],
    "reference_drop": [(f"reference_drop_dx{dx:g}", "scenes/seed_rho500.toml", dx, ["run.t_end=1.5", "run.picture_times=[]"])
                       for dx in (20, 10, 5)],
}

# `plunge converge --runs` on this page's runs: (study, scene, runs fine to coarse, --times, the quantities the
# page's table shows, the plots it copies). Every quantity is in the study's convergence.md.
GL_SHOWN = ["penetration_at_0.03s", "penetration_at_0.06s", "penetration_at_0.09s", "penetration_at_0.12s",
            "penetration_rms", "force_y_peak"]
GL_PLOTS = ["quantity_penetration_at_0.12s.png", "series_penetration.png", "series_force_y.png"]
STUDIES = [
    ("greenhow_lin_20_10_5", GL_SCENE, [f"greenhow_lin_dx{dx:g}_cfl0.2" for dx in (5, 10, 20)], [0.03, 0.06, 0.09, 0.12],
     GL_SHOWN, GL_PLOTS),
    ("greenhow_lin_10_5_2.5", GL_SCENE, [f"greenhow_lin_dx{dx:g}_cfl0.2" for dx in (2.5, 5, 10)],
     [0.03, 0.06, 0.09, 0.12], GL_SHOWN, GL_PLOTS),
    ("greenhow_lin_near_surface_cfl0.1_10_5_2.5", GL_SCENE,
     [f"greenhow_lin_dx{dx:g}_cfl0.1{NEAR_SURFACE}" for dx in (2.5, 5, 10)], [0.03, 0.06, 0.09, 0.12], GL_SHOWN,
     GL_PLOTS),
    ("reference_drop_20_10_5", "scenes/seed_rho500.toml", [f"reference_drop_dx{dx:g}" for dx in (5, 10, 20)], [0.1],
     ["penetration_at_0.1s", "force_y_peak", "wall_right_force_peak", "runup_right_peak", "wall_left_force_peak",
      "runup_left_peak", "wall_right_force_settled"],
     ["quantity_wall_right_force_peak.png", "quantity_runup_right_peak.png", "series_wall_right_force.png"]),
    ("still_tank_20_10_5", "scenes/still_tank.toml", [f"still_tank_dx{dx:g}" for dx in (5, 10, 20)], [],
     ["wall_right_force_settled", "wall_right_force_peak", "runup_right_peak"],
     ["quantity_wall_right_force_settled.png", "series_wall_right_force.png"]),
    ("still_tank_5_4_2.5", "scenes/still_tank.toml", [f"still_tank_dx{dx:g}" for dx in (2.5, 4, 5)], [],
     ["wall_right_force_settled", "wall_right_force_peak", "runup_right_peak"],
     ["quantity_wall_right_force_settled.png", "series_wall_right_force.png"]),
]
PUBLISHED = ROOT / "docs" / "converge"


def digest(path):
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()[:16]


def run(plunge, binary, name, scene, dx_mm, sets, threads, fresh):
    """Runs one case into OUT/name (or reuses it); returns its record (wall time, memory, summary)."""
    folder = OUT / name
    if folder.is_symlink():
        folder.unlink()  # an adopted run's link: this run writes its own folder
    record_path = folder / "record.json"
    if record_path.is_file() and not fresh:
        record = json.loads(record_path.read_text())
        if record.get("binary") == binary:
            return record
    sets = [f"numerics.dx={dx_mm / 1000!r}", f"numerics.threads={threads}"] + sets
    command = [str(plunge), "run", scene, "--out", str(folder), "--no-plots", "--no-snapshots"]
    command += [a for s in sets for a in ("--set", s)]
    folder.mkdir(parents=True, exist_ok=True)
    print("running", name, flush=True)
    started = time.perf_counter()
    with open(folder / "log.txt", "w") as log:
        proc = subprocess.Popen(command, cwd=ROOT, stdout=log, stderr=subprocess.STDOUT)
        _, status, usage = os.wait4(proc.pid, 0)
    record = {"name": name, "dx_mm": dx_mm, "binary": binary, "exit": os.waitstatus_to_exitcode(status),
              "wall_s": time.perf_counter() - started, "peak_mb": usage.ru_maxrss / 1024.0, "threads": threads,
              "command": "plunge run " + scene + "".join(f" --set '{s}'" for s in sets if "threads" not in s),
              "summary": json.loads((folder / "summary.json").read_text())}
    record_path.write_text(json.dumps(record, indent=1) + "\n")
    return record


def elsewhere(name):
    """The folder of an equivalent run that scripts/validation-runs.sh or scripts/convergence.py made (the
    same scene and settings), which this script adopts instead of running it again."""
    case, _, rest = name.rpartition("_dx")
    if case == "greenhow_lin":
        if rest.endswith(NEAR_SURFACE):
            return None
        dx, cfl = rest.split("_cfl")
        if cfl == "0.2" and dx == "2.5":
            return ROOT / "out" / "validation" / "greenhow_lin_dx2.5"
        return ROOT / "out" / "convergence" / f"gl_dx{dx}_cfl{cfl}"
    if case in ("still_tank", "buoyancy"):
        return ROOT / "out" / "validation" / name
    if case == "reference_drop":
        return ROOT / "out" / "validation" / f"seed_rho500_dx{rest}"
    return None


def adopt(name, folder, binary):
    """A record for a run another script made: its own summary's solver wall time, no memory figure."""
    summary = json.loads((folder / "summary.json").read_text())
    target = OUT / name
    if target.is_symlink() or target.exists():
        if target.is_symlink():
            target.unlink()
        else:
            import shutil
            shutil.rmtree(target)
    target.parent.mkdir(parents=True, exist_ok=True)
    target.symlink_to(folder.resolve())
    return {"name": name, "binary": binary, "exit": 0 if "error" not in summary else 1,
            "wall_s": summary["wall_time_s"], "peak_mb": None, "threads": summary.get("threads"),
            "adopted_from": str(folder.relative_to(ROOT)), "summary": summary}


def wall(rec):
    """The wall time, marked ‡ when the run was adopted from another script's runs."""
    return f"{rec['wall_s']:.1f}" + (" ‡" if rec.get("adopted_from") else "")


def memory(rec):
    return "—" if rec.get("peak_mb") is None else f"{rec['peak_mb']:.0f}"


def columns(name):
    with open(OUT / name / "timeseries.csv") as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def curve(path):
    rows = [line for line in open(path) if not line.startswith("#")]
    data = [(float(r["t_s"]), float(r["H_m"])) for r in csv.DictReader(rows)]
    return np.array(data).T


def rms_from(t, h, reference, until=0.12):
    """RMS of H − H_ref at the reference's points up to `until` (t after contact; contact at t = 0 here)."""
    rt, rh = reference
    keep = (rt <= until + 1e-9) & (rt <= t[-1])
    return float(np.sqrt(np.mean((np.interp(rt[keep], t, h) - rh[keep]) ** 2)))


def plotting():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def chart(plt, name, series, ylabel, title):
    """One log-log chart: each series (label, [(wall, error, point label)], style) with its points labelled."""
    fig, ax = plt.subplots(figsize=(6.4, 4.4), layout="constrained")
    for label, points, style in series:
        points = [p for p in points if p[1] is not None and p[1] > 0 and math.isfinite(p[1])]
        if not points:
            continue
        w, e, tags = zip(*points)
        ax.loglog(w, e, style, label=label, ms=6)
        for wi, ei, tag in zip(w, e, tags):
            ax.annotate(tag, (wi, ei), textcoords="offset points", xytext=(4, 4), fontsize=8)
    ax.set(xlabel="wall time [s]", ylabel=ylabel)
    ax.set_title(title, fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    path = ROOT / "docs" / "images" / f"error_vs_time_{name}.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return f"images/{path.name}"


def greenhow_lin(records, plt, dsph_root):
    bem, exp = curve(BEM), curve(EXPERIMENT)
    rows, series = [], []
    for (cfl, spacings, band), style in zip(GL_SERIES, ("o-", "s--", "D:")):
        points = []
        label = f"plunge, Courant {cfl:g}" + (", density_band = near_surface" if band else "")
        for dx in spacings:
            rec = records.get(f"greenhow_lin_dx{dx:g}_cfl{cfl:g}{band}")
            if not rec:
                continue
            c = columns(rec["name"])
            e_bem, e_exp = rms_from(c["t"], c["penetration"], bem), rms_from(c["t"], c["penetration"], exp)
            s = rec["summary"]
            rows.append([label.replace("plunge,", f"plunge, dx {dx:g} mm,"), s["total_particles"], s["steps"],
                         wall(rec), memory(rec), f"{1e3 * e_bem:.2f}", f"{1e3 * e_exp:.2f}"])
            points.append((rec["wall_s"], 1e3 * e_bem, f"{dx:g}"))
        series.append((label, points, style))
    dsph = []
    runs, provenance = dualsphysics_runs(dsph_root)
    for dp, s in runs:
        dsph.append((s["wall_time_s"], 1e3 * s["rms_bem_m"], f"{dp:g}"))
        rows.append([f"DualSPHysics {s.get('version', '')}, dp {dp:g} mm".replace("  ", " "), s.get("particles", "—"),
                     s.get("steps", "—"), f"{s['wall_time_s']:.1f}", "—", f"{1e3 * s['rms_bem_m']:.2f}",
                     f"{1e3 * s['rms_exp_m']:.2f}" if s.get("rms_exp_m") is not None else "—"])
    if dsph:
        series.append(("DualSPHysics (weakly compressible), Courant 0.2", dsph, "^-"))
    image = chart(plt, "greenhow_lin", series, "penetration RMS from the boundary elements [mm]",
                  "Greenhow & Lin entry: error against wall time (labels: dx in mm)")
    lines = ["### Greenhow & Lin entry", "",
             "Penetration RMS up to 0.12 s from the boundary-element solution (the curve a converged 2D solution "
             "approaches) and, as a second column, from the experiment, which the converged solution does not "
             "approach (the boundary elements lie 7.6 mm from it): a smaller error against the experiment is no "
             "better solution. The default scheme at Courant 0.1 and dx 2.5 mm is not run here: it throws a particle "
             "from a splash sheet at about 0.108 s and Δt falls to 1e-6 s (docs/robustness.md, \"Known limit\"; "
             "docs/notes/small_courant_numbers.md); the Courant-0.1 series with `numerics.density_band = "
             "\"near_surface\"`, which runs through, stands beside it.", "",
             "run | particles | steps | wall time [s] | peak memory [MB] | RMS from the boundary elements [mm] | RMS from the experiment [mm]",
             "--- | ---: | ---: | ---: | ---: | ---: | ---:", *(" | ".join(map(str, r)) for r in rows), "",
             f"![Greenhow & Lin: error against wall time]({image})", ""]
    if provenance:
        lines += [provenance, ""]
    if dsph:
        lines += equal_error_ratio(series)
    return lines


def dualsphysics_runs(root):
    """DualSPHysics' runs as (dp in mm, its summary) and a sentence on where they come from. From the run folders
    under `root` (dp<mm>/result/summary.json, dsph_case.py post) when they are there, else from the figures
    recorded in peers/dualsphysics/measured.json when its runs were made (DualSPHysics' case builder is a
    prebuilt binary that not every machine has)."""
    found = []
    for dp in (10, 5, 2.5):
        path = Path(root) / f"dp{dp:g}" / "result" / "summary.json"
        if path.is_file():
            found.append((dp, json.loads(path.read_text())))
    if found:
        where = Path(root).relative_to(ROOT) if Path(root).is_relative_to(ROOT) else root
        return found, f"DualSPHysics' runs: {where}, made beside this page's runs."
    recorded = ROOT / "peers" / "dualsphysics" / "measured.json"
    if not recorded.is_file():
        return [], None
    m = json.loads(recorded.read_text())
    alternated = m["plunge_alternated"]
    beside = {float(dx): w for dx, w in alternated["wall_time_s"].items()}
    pairs = ", ".join(f"dp {r['dp_mm']:g} mm {r['wall_time_s']:.1f} s against plunge's {beside[r['dp_mm']]:.1f} s "
                      f"(×{r['wall_time_s'] / beside[r['dp_mm']]:.1f})" for r in m["runs"])
    sentence = (f"DualSPHysics' rows are not of this page's runs: they were measured on {m['measured']} on this "
                f"machine, alternated run by run with plunge's build of {alternated['commit']} (Courant "
                f"{alternated['courant']:g}), and recorded in peers/dualsphysics/measured.json (its case builder, a "
                "prebuilt binary, is not on every machine). Their wall times compare with this page's plunge times "
                f"across days on a shared machine; the pairs timed alternately that day were {pairs}.")
    return [(r["dp_mm"], dict(r, version=m["version"])) for r in m["runs"]], sentence


def equal_error_ratio(series):
    """The ratio of wall times at equal error, read off the two fronts (log-log interpolation of
    DualSPHysics' front at each plunge point whose error it spans)."""
    fronts = {label: sorted(p[:2] for p in points) for label, points, _ in series}
    dsph = next(v for k, v in fronts.items() if k.startswith("DualSPHysics"))
    out = []
    for label, points in fronts.items():
        if label.startswith("DualSPHysics"):
            continue
        for wall, error in points:
            errs = np.log([e for _, e in dsph])
            walls = np.log([w for w, _ in dsph])
            order = np.argsort(errs)
            if errs.min() <= math.log(error) <= errs.max():
                w_dsph = math.exp(np.interp(math.log(error), errs[order], walls[order]))
                out.append(f"{label}, {error:.2f} mm in {wall:.1f} s: DualSPHysics would need {w_dsph:.0f} s "
                           f"(×{w_dsph / wall:.1f})")
    if not out:
        # Every plunge point is more accurate than DualSPHysics' finest: read the chart the other way, at each
        # DualSPHysics point, against the fastest plunge run at least as accurate (a bound: a coarser plunge
        # run would reach that error sooner still).
        bounds = []
        for wall_d, error_d in sorted(dsph):
            for label, points in fronts.items():
                if label.startswith("DualSPHysics"):
                    continue
                faster = [w for w, e in points if e <= error_d]
                if faster:
                    w = min(faster)
                    bounds.append(f"DualSPHysics {error_d:.1f} mm in {wall_d:.0f} s, {label} at most that error in "
                                  f"{w:.1f} s (×{wall_d / w:.0f} or more)")
        best = min(e for _, e in dsph)
        return [f"Every plunge run here is more accurate than DualSPHysics' finest ({best:.2f} mm), so the two fronts "
                "do not overlap and the wall-time ratio at equal error is a lower bound, read at DualSPHysics' points: "
                + "; ".join(bounds) + ".", ""]
    return ["Wall time at equal error, DualSPHysics' front interpolated (log-log) at plunge's errors: "
            + "; ".join(out) + ".", ""]


def still_tank(records, plt):
    rows, points = [], []
    for name, _, dx, _ in CASES["still_tank"]:
        rec = records.get(name)
        if not rec:
            continue
        s = rec["summary"]
        e = s["metrics"].get("hydrostatic_pressure_error")
        rows.append([f"{dx:g}", s["total_particles"], s["steps"], wall(rec), f"{e:.2e}"])
        points.append((rec["wall_s"], e, f"{dx:g}"))
    image = chart(plt, "still_tank", [("plunge, Courant 0.2", points, "o-")],
                  "‖p − ρg(d − y)‖ / ‖ρg(d − y)‖", "Still tank, 1 s: error against wall time (labels: dx in mm)")
    return ["### Still tank", "", "1 s of still water at spacings that divide the basin's width and depth (the surface "
            "then sits exactly at 0.3 m); relative L2 error of the pressure against hydrostatics.", "",
            "dx [mm] | particles | steps | wall time [s] | pressure error", "---: | ---: | ---: | ---: | ---:",
            *(" | ".join(map(str, r)) for r in rows), "", f"![Still tank: error against wall time]({image})", ""]


def buoyancy(records, plt):
    rows, points = [], []
    for name, _, dx, _ in CASES["buoyancy"]:
        rec = records.get(name)
        if not rec:
            continue
        s = rec["summary"]
        e = abs(s["metrics"].get("buoyancy_error", math.nan))
        rows.append([f"{dx:g}", s["total_particles"], s["steps"], wall(rec), f"{100 * e:.3f} %"])
        points.append((rec["wall_s"], e, f"{dx:g}"))
    image = chart(plt, "buoyancy", [("plunge, Courant 0.2", points, "o-")], "|F_y − ρgπr²| / ρgπr²",
                  "Fixed cylinder 0.15 m deep: error against wall time (labels: dx in mm)")
    return ["### Buoyancy of the fixed cylinder", "", "The vertical load's mean over the second half of 0.5 s against "
            "ρgπr² = 93.23 N/m.", "", "dx [mm] | particles | steps | wall time [s] | |error|",
            "---: | ---: | ---: | ---: | ---:", *(" | ".join(map(str, r)) for r in rows), "",
            f"![Buoyancy: error against wall time]({image})", ""]


def reference_drop(records, plt, reports):
    report = reports["reference_drop_20_10_5"]
    if report is None:
        return []
    quantities = {q["name"]: q for q in report["quantities"]}
    wall = {round(r["dx"] * 1e3, 6): records[f"reference_drop_dx{r['dx'] * 1e3:g}"]["wall_s"] for r in report["runs"]}
    rows, series = [], []
    for key, label, style in (("wall_right_force_peak", "peak right-wall load", "o-"),
                              ("runup_right_peak", "peak run-up, right wall", "s--")):
        q = quantities[key]
        ext = q["extrapolated"]
        points = []
        for dx, v in zip(q["dx"], q["values"]):
            err = abs(v - ext) / abs(ext) if ext is not None and v is not None else None
            points.append((wall[round(dx * 1e3, 6)], err, f"{dx * 1e3:g}"))
        rows.append([label, " / ".join(f"{v:.4g}" for v in q["values"]), q["convergence"],
                     "—" if q["order"] is None else f"{q['order']:.2f}", "—" if ext is None else f"{ext:.4g}",
                     "—" if q["gci_fine"] is None else f"{100 * q['gci_fine']:.1f} %"])
        if ext is not None:
            series.append((f"{label}, against its extrapolation", points, style))
    lines = ["### The reference drop: peak wall load and run-up", "",
             "scenes/seed_rho500.toml to 1.5 s at dx " + " / ".join(f"{r['dx'] * 1e3:g}" for r in report["runs"])
             + " mm (fine to coarse), estimated by `plunge converge --runs …` (Celik et al. 2008): no closed form "
             "exists, so the error is the distance from the series' own extrapolation, where the series converges "
             "monotonically.", "",
             "quantity | values, fine to coarse | convergence | order | extrapolated | GCI fine",
             "--- | --- | --- | ---: | ---: | ---:", *(" | ".join(map(str, r)) for r in rows), ""]
    if series:
        image = chart(plt, "reference_drop", series, "|value − extrapolated| / |extrapolated|",
                      "Reference drop: error against wall time (labels: dx in mm)")
        lines += [f"![Reference drop: error against wall time]({image})", ""]
    else:
        lines += ["Neither series converges monotonically over these spacings: no extrapolation, no error against "
                  "wall time to draw; the finest pair's difference is in docs/converge/reference_drop_20_10_5/.", ""]
    return lines


def study(plunge, records, name):
    """`plunge converge --runs` on one of STUDIES (None if one of its runs is missing or failed); its
    convergence.json, convergence.md and the plots the page shows are copied to docs/converge/<name>/."""
    _, scene, runs, times, _, plots = next(x for x in STUDIES if x[0] == name)
    if any(r not in records or records[r].get("exit") for r in runs):
        return None
    out = OUT / f"converge_{name}"
    command = [str(plunge), "converge", scene, "--runs", ",".join(str((OUT / r).relative_to(ROOT)) for r in runs),
               "--out", str(out.relative_to(ROOT))]
    if times:
        command += ["--times", ",".join(f"{t:g}" for t in times)]
    # The runs' own settings, so that the report names them (the spacing is each run's own).
    sets = next(sets for case in CASES.values() for n, _, _, sets in case if n == runs[0])
    command += [a for s in sets for a in ("--set", s)]
    subprocess.run(command, cwd=ROOT, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    target = PUBLISHED / name
    target.mkdir(parents=True, exist_ok=True)
    for old in target.iterdir():
        old.unlink()
    for file in ["convergence.json", "convergence.md"] + plots:
        (target / file).write_bytes((out / file).read_bytes())
    return json.loads((out / "convergence.json").read_text())


def number(v):
    return "—" if v is None else f"{v:.5g}"


def converge_studies(reports):
    """The section on `plunge converge` run on this page's runs: per study, the shown quantities' values,
    verdict, order, extrapolation and GCI, with links to the full report and its plots."""
    lines = ["### `plunge converge` on these runs", "",
             "`plunge converge SCENE --runs DIR1,DIR2,DIR3 [--times …]` on the runs above (nothing recomputed): per "
             "quantity the values fine to coarse, the verdict from R = ε21/ε32 (monotone 0 < R < 1, oscillatory R < 0, "
             "divergent R ≥ 1), and for a monotone series the apparent order, the extrapolated value and the fine-grid "
             "convergence index (Celik et al. 2008). A series that is not monotone gets no order and no error bar, "
             "only the finest pair's difference. Each study's full convergence.json, convergence.md and plots are in "
             "docs/converge/<study>/; penetrations are at the given times after first contact.", "",
             "How to read a verdict: the procedure assumes the three spacings are in the asymptotic range, where the "
             "error falls as dxᵖ with p near the method's order (1–2 here). A monotone series with an apparent order "
             "far from that (p < 0.5 or p > 4) is not in that range and its extrapolation is not to be trusted (its GCI then "
             "comes out large); differences below 1e-5 of the value are of the size of the pressure solve's tolerance (`numerics.ppe_tolerance`), and a "
             "verdict on them says nothing of the discretisation. `plunge converge` says both in its caution column "
             "(convergence.json `caution`); the tables' cases of each are listed after them.", ""]
    shallow, tiny = [], []
    for name, scene, runs, times, shown, plots in STUDIES:
        report = reports[name]
        if report is None:
            lines += [f"**{name}**: not made (a run is missing or failed).", ""]
            continue
        quantities = {q["name"]: q for q in report["quantities"]}
        spacings = " / ".join(f"{r['dx'] * 1e3:g}" for r in report["runs"])
        lines += [f"**{name}** ({scene}, dx {spacings} mm, runs {', '.join(runs)}):", "",
                  "quantity | unit | values, fine to coarse | convergence | order | extrapolated | GCI fine | finest − second",
                  "--- | --- | --- | --- | ---: | ---: | ---: | ---:"]
        for key in shown:
            q = quantities.get(key)
            if q is None:
                continue
            # The tool's own caution (convergence.json), sorted into the page's two lists.
            if q.get("caution") and q["order"] is not None and "order" in q["caution"]:
                shallow.append(f"{name}: {key} (p = {q['order']:.2f}, GCI {100 * q['gci_fine']:.0f} %, finest "
                               f"{q['values'][0]:.5g} {q['unit']})")
            elif q.get("caution"):
                tiny.append(f"{name}: {key} ({q['difference_fine'] / q['values'][0]:.1e} of its value)")
            lines.append(" | ".join([key, q["unit"], " / ".join(number(v) for v in q["values"]), str(q["convergence"]),
                                     "—" if q["order"] is None else f"{q['order']:.2f}", number(q["extrapolated"]),
                                     "—" if q["gci_fine"] is None else f"{100 * q['gci_fine']:.2f} %",
                                     number(q["difference_fine"])]))
        lines += ["", f"[convergence.md](converge/{name}/convergence.md), [convergence.json](converge/{name}/convergence.json); "
                  + ", ".join(f"[{Path(f).stem}](converge/{name}/{f})" for f in plots), ""]
    lines += ["Monotone with p outside 0.5–4, not in the asymptotic range: " + ("; ".join(shallow) or "none") + ".", "",
              "The finest pair within 1e-5 of the value: " + ("; ".join(tiny) or "none") + ".", ""]
    return lines


def driven(plt):
    """The driven cylinder's Ca against linear potential flow from rest, and the part of the force the
    added-mass-and-damping fit leaves unexplained, against wall time: scripts/convergence.py's runs
    (out/convergence/results.json), not run here."""
    path = ROOT / "out" / "convergence" / "results.json"
    if not path.is_file():
        return []
    results = json.loads(path.read_text())
    rows = results.get("driven", [])
    if not rows:
        return []
    series, table = [], []
    for k, (axis, f) in enumerate(sorted({(r["axis"], r["f"]) for r in rows})):
        case = sorted((r for r in rows if r["axis"] == axis and r["f"] == f), key=lambda r: -r["dx"])
        series.append((f"{axis}, {f:g} Hz: Ca against potential flow", [(r["wall_time_s"], r["transient_off"], f"{r['dx']:g}") for r in case], f"C{k}o-"))
        series.append((f"{axis}, {f:g} Hz: unexplained part", [(r["wall_time_s"], r["worst"], f"{r['dx']:g}") for r in case], f"C{k}s--"))
        for r in case:
            table.append([f"{axis}, {f:g} Hz", f"{r['dx']:g}", r["particles"], r["steps"], f"{r['wall_time_s']:.1f} ‡",
                          f"{100 * r['transient_off']:.1f} %", f"{r['worst']:.3f}"])
    image = chart(plt, "driven_cylinder", series, "relative error",
                  "Driven cylinder, periods 2–10: error against wall time (labels: dx in mm)")
    return ["### The driven cylinder", "",
            "Forced 1 cm along x or y at 2 or 3 Hz for 10 periods, from rest (scenes/driven_cylinder.toml): the largest "
            "relative difference of Ca per period from linear potential flow from rest (scripts/potential_flow_transient.py), "
            "and the largest share of the force the fit −Ca ρπr² a + B v + c leaves unexplained, periods 2–10 "
            "(docs/validation.md has the plot of the force; the runs are scripts/convergence.py's, and their wall times, "
            f"marked ‡, the solver's own as its summary.json gives them, {results.get('threads', '?')} "
            "thread(s)).", "",
            "case | dx [mm] | particles | steps | wall time [s] | Ca against potential flow | unexplained",
            "--- | ---: | ---: | ---: | ---: | ---: | ---:", *(" | ".join(map(str, r)) for r in table), "",
            f"![Driven cylinder: error against wall time]({image})", ""]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--fresh", action="store_true")
    ap.add_argument("--plunge", type=Path, default=ROOT / "target" / "release" / "plunge")
    ap.add_argument("--dualsphysics", type=Path, default=ROOT / "out" / "dualsphysics")
    ap.add_argument("--only", default="",
                    help="runs to make here, comma-separated case names or run-name prefixes (e.g. "
                         "greenhow_lin_dx5_cfl0.2); the others from the cache or adopted")
    ap.add_argument("--runs-only", action="store_true", help="make the --only runs and write no report")
    ap.add_argument("--conditions", default="",
                    help="a sentence on how the runs were made when not one at a time on a quiet machine")
    args = ap.parse_args()
    binary = digest(args.plunge)
    prefixes = [c for c in args.only.split(",") if c]

    def own(name):
        return any(name.startswith(p) for p in prefixes)
    records = {}
    missing = []
    adopted = OUT / "adopted.json"
    known = json.loads(adopted.read_text()) if adopted.is_file() and not args.fresh else {}
    for case, runs in CASES.items():
        for name, scene, dx, sets in runs:
            cached = OUT / name / "record.json"
            if prefixes and not own(name):
                if args.runs_only:
                    continue
                if name in known:
                    records[name] = known[name]
                    continue
                if cached.is_file():
                    records[name] = json.loads(cached.read_text())
                    continue
            other = elsewhere(name)
            if not own(name) and other and (other / "summary.json").is_file():
                records[name] = known[name] = adopt(name, other, "adopted")
                continue
            if prefixes and not own(name):
                # Named by no --only prefix and made by no other script: not run here (the report says so).
                missing.append(name)
                continue
            records[name] = run(args.plunge, binary, name, scene, dx, sets, args.threads, args.fresh)
            known.pop(name, None)
    if args.runs_only:
        return 0
    OUT.mkdir(parents=True, exist_ok=True)
    adopted.write_text(json.dumps(known, indent=1) + "\n")
    plt = plotting()
    stamps = {r["binary"] for r in records.values() if not r.get("adopted_from")}
    origins = sorted({str(Path(r["adopted_from"]).parent) for r in records.values() if r.get("adopted_from")})
    provenance = ROOT / "out" / "validation" / "provenance.txt"
    made = dict(line.split("=", 1) for line in provenance.read_text().split() if "=" in line) if provenance.is_file() else {}
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True,
                            text=True).stdout.strip()
    lines = [TITLE, "",
             f"Generated by `scripts/error_vs_time.py` (runs of plunge binary {', '.join(sorted(stamps)) or '—'}, checkout "
             f"`{commit}`, {time.strftime('%Y-%m-%d')}; {args.threads} solver threads, one run at a time on the shared "
             "2-core machine). Each error is measured against what its case converges to; each chart is log-log, "
             "error against wall time, each point labelled with its dx; Courant 0.2 (the default) unless said. "
             "" + (f"Wall times marked ‡ are those of the same runs made for docs/validation.md ({', '.join(origins)}: "
                f"scripts/validation-runs.sh and scripts/convergence.py, commit `{made.get('commit', '?')}`, "
                f"{made.get('threads', '?')} threads, one run at a time beside other work), adopted rather than run twice; "
                "the solver's own wall time, without the process start." if origins else ""), ""]
    if args.conditions:
        lines += [args.conditions, ""]
    if missing:
        lines += ["Not run for this page (each listed with the command that would make it, "
                  "`scripts/error_vs_time.py --only NAME`): " + ", ".join(f"`{m}`" for m in missing) + ".", ""]
    lines += greenhow_lin(records, plt, args.dualsphysics)
    lines += still_tank(records, plt)
    lines += buoyancy(records, plt)
    # Each `plunge converge` study once: the reference drop's section and the studies' section read the same.
    reports = {name: study(args.plunge, records, name) for name, *_ in STUDIES}
    lines += reference_drop(records, plt, reports)
    lines += converge_studies(reports)
    lines += driven(plt)
    replace_section(REPORT, TITLE, lines)
    print(f"wrote {REPORT}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
