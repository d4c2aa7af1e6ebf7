#!/usr/bin/env python3
"""Error against run time: runs the benchmark cases at dx = 10, 7.5, 5, 3.5, 2.5 mm with the plunge CLI and
writes docs/benchmarks.md and docs/images/work_precision.png.

    .venv/bin/python scripts/benchmarks.py                  # everything (about 1 h on the shared 2 cores)
    .venv/bin/python scripts/benchmarks.py --dx 10,7.5,5    # some spacings only
    .venv/bin/python scripts/benchmarks.py --jobs 1 --threads 2

Cases (every error is computed from the run's own outputs, nothing is typed in):
- greenhow_lin: the Greenhow & Lin (1983) entry, density 500 at 2.955 m/s; error = RMS penetration error
  against the experiment up to t = 0.12 s (metrics.penetration_rms_m of summary.json);
- buoyancy: a fixed cylinder, centre 0.15 m deep, 0.5 s; error = |mean F_y over the settled window − ρgπr²| / ρgπr²;
- still_tank: 1 s of still water; error = ‖p − ρg(d − y)‖₂ / ‖ρg(d − y)‖₂ over the fluid;
- constant_speed: the cylinder forced down at 1 m/s from 2 mm above the surface for 0.15 s; error = RMS of
  F_y − F_y(finest dx) over the output times, relative to the finest run's peak |F_y|.
Then the solver's options (tolerance, kernel, shifting, CFL) on greenhow_lin and constant_speed at dx = 7.5 mm.
Then the reference run (scenes/seed_rho500.toml, dx = 5 mm, t_end = 1 s) with 2 solver threads and with 1, one
run at a time, for the performance budget and the thread scaling (--reference-only runs just these and keeps
the other sections of the report from their cached runs).

Then the cost of one step split by pass (examples/step_cost_by_pass.rs) for the still tank (also with the
optional passes off), the sloshing tank, the buoyancy case and the reference drop in the water, at dx = 5 mm
with 2 threads, one case at a time; --pass-cost-only measures just that and replaces its section of the
existing report, and --log-only copies scripts/optimisation_log.md into its section of the existing report.

Each run goes to out/benchmarks/<run>/ and is reused while its summary.json is there and was made by the
same plunge binary (--fresh reruns). Peak memory is the run's maximum resident set (wait4 rusage).
"""

import argparse
import hashlib
import json
import math
import os
import platform
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from report_sections import replace_section  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "out" / "benchmarks"
SPACINGS_MM = [10.0, 7.5, 5.0, 3.5, 2.5]
OPTION_DX_MM = 7.5
BUOYANCY = 1000.0 * 9.81 * math.pi * 0.055**2

CASES = {
    "greenhow_lin": ("scenes/greenhow_lin_rho500.toml", ["run.picture_times=[]"]),
    "buoyancy": ("scenes/buoyancy.toml", ["run.t_end=0.5", "run.output_interval=0.01"]),
    "still_tank": ("scenes/still_tank.toml", []),
    "reference": ("scenes/seed_rho500.toml", ["run.t_end=1.0", "run.picture_times=[]"]),
    "constant_speed": ("scenes/seed_rho500.toml", [
        "body.motion=prescribed", "body.velocity=[0.0, -1.0]", "body.center=[0.5, 0.357]", "run.t_end=0.15",
        "run.output_interval=0.001", "run.picture_times=[]"]),
}
OPTIONS = {
    "default": [],
    "ppe_tolerance=1e-4": ["numerics.ppe_tolerance=1e-4"],
    "ppe_tolerance=1e-5": ["numerics.ppe_tolerance=1e-5"],
    "ppe_tolerance=1e-8": ["numerics.ppe_tolerance=1e-8"],
    "kernel=wendland_c2": ["numerics.kernel=\"wendland_c2\""],
    "shifting=false": ["numerics.shifting=false"],
    "cfl=0.1": ["numerics.cfl=0.1"],
    "cfl=0.3": ["numerics.cfl=0.3"],
}


def binary_digest(plunge):
    return hashlib.sha256(Path(plunge).read_bytes()).hexdigest()[:16]


def run_one(plunge, digest, name, case, dx_mm, extra, threads, fresh):
    """Runs one case (or reuses it); returns its record."""
    folder = OUT / name
    record_path = folder / "record.json"
    if record_path.is_file() and not fresh:
        record = json.loads(record_path.read_text())
        if record.get("binary") == digest:
            return record
    scene, overrides = CASES[case]
    sets = overrides + [f"numerics.dx={dx_mm / 1000!r}", f"numerics.threads={threads}"] + extra
    command = [str(plunge), "run", scene, "--out", str(folder), "--no-plots", "--no-snapshots"]
    for s in sets:
        command += ["--set", s]
    folder.mkdir(parents=True, exist_ok=True)
    started = time.perf_counter()
    with open(folder / "log.txt", "w") as log:
        proc = subprocess.Popen(command, cwd=ROOT, stdout=log, stderr=subprocess.STDOUT)
        _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - started
    proc.returncode = os.waitstatus_to_exitcode(status)
    summary = json.loads((folder / "summary.json").read_text()) if (folder / "summary.json").is_file() else {}
    record = {"name": name, "case": case, "dx_mm": dx_mm, "extra": extra, "binary": digest,
              "exit": proc.returncode, "wall_s": wall, "peak_mb": usage.ru_maxrss / 1024.0, "summary": summary}
    record_path.write_text(json.dumps(record, indent=1) + "\n")
    return record


def series(record, column):
    import csv
    with open(OUT / record["name"] / "timeseries.csv") as f:
        rows = list(csv.DictReader(f))
    return np.array([float(r["t"]) for r in rows]), np.array([float(r[column]) for r in rows])


def error_of(record, finest_force=None):
    s = record["summary"]
    m = s.get("metrics", {})
    case = record["case"]
    if not s or s.get("t_reached", 0) < s.get("t_end", 1) - 1e-9:
        return math.nan
    if case == "greenhow_lin":
        return m.get("penetration_rms_m", math.nan)
    if case == "buoyancy":
        return abs(m.get("buoyancy_error", math.nan))
    if case == "still_tank":
        return m.get("hydrostatic_pressure_error", math.nan)
    if case == "constant_speed" and finest_force is not None:
        t_ref, f_ref = finest_force
        t, f = series(record, "force_y")
        keep = (t > 0) & (t <= t_ref[-1] + 1e-12)
        ref = np.interp(t[keep], t_ref, f_ref)
        return float(np.sqrt(np.mean((f[keep] - ref) ** 2)) / np.abs(f_ref).max())
    return math.nan


ERROR_LABEL = {
    "greenhow_lin": "RMS penetration error [m]",
    "buoyancy": "|F_y − ρgπr²| / ρgπr²",
    "still_tank": "‖p − p_hydrostatic‖₂ / ‖p_hydrostatic‖₂",
    "constant_speed": "RMS(F_y − F_y finest) / max|F_y finest|",
}
SWEPT_CASES = [c for c in CASES if c != "reference"]
REFERENCE_THREADS = [2, 1]


def cpu_model():
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--dx", default=",".join(f"{d:g}" for d in SPACINGS_MM), help="spacings in mm")
    ap.add_argument("--jobs", type=int, default=2, help="runs at a time (default 2)")
    ap.add_argument("--threads", type=int, default=1, help="solver threads per run (default 1)")
    ap.add_argument("--no-options", action="store_true",
                    help="do not run the options study (its rows come from the cache, whatever binary made them)")
    ap.add_argument("--cached", default="",
                    help="runs (e.g. greenhow_lin_dx2.5) that come from the cache only (whatever binary), never run")
    ap.add_argument("--fresh", action="store_true", help="rerun everything")
    ap.add_argument("--reference-only", action="store_true", help="run only the reference run (1 and 2 threads)")
    ap.add_argument("--log-only", action="store_true",
                    help="only copy scripts/optimisation_log.md into its section of the existing report")
    ap.add_argument("--pass-cost-only", action="store_true",
                    help="measure only the per-pass cost table and replace its section in the report")
    ap.add_argument("--plunge", type=Path, default=ROOT / "target" / "release" / "plunge")
    ap.add_argument("--report", type=Path, default=ROOT / "docs" / "benchmarks.md")
    args = ap.parse_args()
    if not args.plunge.is_file():
        subprocess.run(["cargo", "build", "--release", "-p", "plunge-cli"], cwd=ROOT, check=True)
    if args.log_only:
        replace_section(args.report, LOG_TITLE, optimisation_log())
        print(f"wrote {args.report}")
        return 0
    if args.pass_cost_only:
        replace_section(args.report, PASS_COST_TITLE, pass_cost_section(fresh=True))
        print(f"wrote {args.report}")
        return 0
    digest = binary_digest(args.plunge)
    spacings = [float(d) for d in args.dx.split(",")]
    cached_names = {n for n in args.cached.split(",") if n}

    jobs = []
    for dx in sorted(spacings):  # finest first: it is the longest, and the reference of constant_speed
        for case in SWEPT_CASES:
            jobs.append((f"{case}_dx{dx:g}", case, dx, []))
    option_jobs = [(f"{case}_dx{OPTION_DX_MM:g}_{label.replace('=', '_')}", case, OPTION_DX_MM, extra)
                   for case in ("greenhow_lin", "constant_speed")
                   for label, extra in OPTIONS.items() if label != "default"]
    if not args.no_options:
        jobs += option_jobs
    # Runs taken from the cache (whatever binary made them), never rerun: the named ones, the options
    # study with --no-options, everything but the reference run with --reference-only.
    cached_jobs = [j for j in jobs if j[0] in cached_names or args.reference_only]
    cached_jobs += option_jobs if args.no_options else []
    jobs = [j for j in jobs if j not in cached_jobs]
    started = time.time()
    records = {}
    for (n, c, d, e) in cached_jobs:
        path = OUT / n / "record.json"
        if path.is_file():
            records[n] = json.loads(path.read_text())
    with ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        futures = {pool.submit(run_one, args.plunge, digest, n, c, d, e, args.threads, args.fresh): n
                   for (n, c, d, e) in jobs}
        for k, fut in enumerate(futures, 1):
            name = futures[fut]
            rec = fut.result()
            records[name] = rec
            print(f"[{k}/{len(jobs)}] {name}: exit {rec['exit']}, {rec['wall_s']:.1f} s, {rec['peak_mb']:.0f} MB "
                  f"(elapsed {time.time() - started:.0f} s)", flush=True)

    # The reference run alone on the machine (one at a time), so the thread scaling is not our own contention.
    for threads in REFERENCE_THREADS:
        name = f"reference_dx5_threads{threads}"
        rec = run_one(args.plunge, digest, name, "reference", 5.0, [], threads, args.fresh)
        records[name] = rec
        print(f"{name}: exit {rec['exit']}, {rec['wall_s']:.1f} s, {rec['peak_mb']:.0f} MB", flush=True)

    # The constant-speed reference: the finest spacing that has a constant-speed run.
    finest = min((d for d in spacings if f"constant_speed_dx{d:g}" in records), default=min(spacings))
    ref_name = f"constant_speed_dx{finest:g}"
    finest_force = series(records[ref_name], "force_y") if ref_name in records else None
    for rec in records.values():
        rec["error"] = error_of(rec, finest_force if rec["name"] != ref_name else None)

    write_report(args, records, spacings, finest, digest)
    return 0


def fmt(x, spec):
    return "–" if x is None or (isinstance(x, float) and not math.isfinite(x)) else format(x, spec)


def write_report(args, records, spacings, finest, digest):
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True,
                            text=True).stdout.strip()
    lines = ["# Benchmarks: error against run time", "",
             f"Generated by `scripts/benchmarks.py` (do not edit by hand); {time.strftime('%Y-%m-%d')}, commit "
             f"`{commit}`, plunge binary {digest}. Machine: {cpu_model()}, {os.cpu_count()} cores (shared with "
             f"other work: wall times are indicative), {args.threads} solver thread(s) per run, {args.jobs} run(s) "
             f"at a time. Peak memory = the run's maximum resident set. A row ending in † was made by an earlier "
             f"binary (its digest follows) and reused from the cache of out/benchmarks/. The sections this script does "
             f"not write (from \"Pressure solve against resolution\" on: scripts/pressure_scaling.py and the FMU's "
             f"step cost) are kept from their own runs and dates, which may have been on another machine (the "
             f"shared machine reported an Intel Xeon on 2026-12-14, an AMD EPYC on 2026-12-18): compare wall times within "
             f"one table only.", ""]
    lines += reference_section(records, digest)
    lines += pass_cost_section(fresh=args.fresh)
    lines += optimisation_log()
    for case in SWEPT_CASES:
        lines += [f"## {case}", "", f"error: {ERROR_LABEL[case]}" + (
            f" (reference: dx = {finest:g} mm)" if case == "constant_speed" else ""), "",
            "dx [mm] | particles | steps | PPE iterations/step | wall time [s] | ns/particle-step | peak memory [MB] | error",
            "--- | --- | --- | --- | --- | --- | --- | ---"]
        for dx in sorted(spacings, reverse=True):
            rec = records.get(f"{case}_dx{dx:g}")
            if not rec:
                continue
            s = rec["summary"]
            lines.append(f"{dx:g} | {s.get('total_particles', '–')} | {s.get('steps', '–')} | "
                         f"{fmt(s.get('ppe_iterations_mean'), '.1f')} | {rec['wall_s']:.1f} | "
                         f"{fmt(s.get('ns_per_particle_step'), '.0f')} | {rec['peak_mb']:.0f} | "
                         f"{'(reference)' if case == 'constant_speed' and dx == finest else fmt(rec['error'], '.3g')}"
                         + ("" if rec["exit"] == 0 else f" (exit {rec['exit']})") + made_by(rec, digest))
        lines.append("")
    option_rows = []
    for case in ("greenhow_lin", "constant_speed"):
        for label in OPTIONS:
            name = (f"{case}_dx{OPTION_DX_MM:g}" if label == "default"
                    else f"{case}_dx{OPTION_DX_MM:g}_{label.replace('=', '_')}")
            rec = records.get(name)
            if rec:
                s = rec["summary"]
                option_rows.append(f"{case} | {label} | {s.get('steps', '–')} | {fmt(s.get('ppe_iterations_mean'), '.1f')} | "
                                   f"{rec['wall_s']:.1f} | {fmt(rec['error'], '.3g')}{made_by(rec, digest)}")
    if option_rows:
        lines += [f"## The solver's options at dx = {OPTION_DX_MM:g} mm", "",
                  "Errors as above (constant_speed against the default run at the finest dx).", "",
                  "case | option | steps | PPE iterations/step | wall time [s] | error", "--- | --- | --- | --- | --- | ---",
                  *option_rows, ""]
    image = plot(records, spacings)
    if image:
        lines += ["## Error against wall time", "", f"![error against wall time]({image})", ""]
    lines += foreign_sections(args.report, lines)
    args.report.write_text("\n".join(lines).rstrip("\n") + "\n")
    print(f"wrote {args.report}")


def foreign_sections(report, lines):
    """The `## ` sections of the existing report that this script does not write (those of
    scripts/pressure_scaling.py and the FMU's step cost), in their order: a full run rewrites its own
    sections and keeps the others, which carry their own dates."""
    if not report.is_file():
        return []
    own = {line for line in lines if line.startswith("## ")}
    kept, keep = [], False
    for line in report.read_text().rstrip("\n").split("\n"):
        if line.startswith("## "):
            keep = line not in own
        if keep:
            kept.append(line)
    return kept + [""] if kept else []


PASS_COST_TITLE = "## Cost of one step by pass, dx = 5 mm"
LOG_TITLE = "## Optimisations: what each predicted and what it gave"


def pass_cost_section(fresh):
    """The per-pass cost table of examples/step_cost_by_pass.rs (cached in out/benchmarks/ unless fresh)."""
    cache = OUT / "step_cost_by_pass.md"
    if fresh or not cache.is_file():
        subprocess.run(["cargo", "build", "--release", "--example", "step_cost_by_pass"], cwd=ROOT, check=True)
        table = subprocess.run([str(ROOT / "target" / "release" / "examples" / "step_cost_by_pass"),
                                "--dx", "0.005", "--steps", "40", "--threads", "2"],
                               cwd=ROOT, check=True, capture_output=True, text=True).stdout
        commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True,
                                text=True).stdout.strip()
        cache.parent.mkdir(parents=True, exist_ok=True)
        cache.write_text(f"<!-- commit {commit}, {time.strftime('%Y-%m-%d')} -->\n" + table)
    body = cache.read_text().rstrip("\n").split("\n")
    stamp = body[0].removeprefix("<!-- ").removesuffix(" -->")
    return [PASS_COST_TITLE, "",
            f"Mean wall time per step in ms over 40 steps taken with the solver's own Δt, 2 threads, one case at "
            f"a time (`cargo run --release --example step_cost_by_pass`; {stamp}). \"—\": the scene does not need "
            f"the pass and it is not run (no body: no body load and no body pass; ν = 0 with no numerical viscosity "
            f"and no repulsion: the prediction is g Δt alone; no shifting). The reference drop is measured from "
            f"t = 0.40 s, with the cylinder in the water; its body load includes the two added-mass response "
            f"solves of every step (`numerics.added_mass_refresh = 1`).", "", *body[1:], ""]


def made_by(rec, digest):
    """A † after a row that an earlier plunge binary made (reused from its cache), with that binary's digest."""
    return "" if rec.get("binary") == digest else f" † {rec.get('binary', '?')}"


def optimisation_log():
    """The hand-kept log of what each optimisation predicted and gave (scripts/optimisation_log.md)."""
    path = ROOT / "scripts" / "optimisation_log.md"
    return path.read_text().rstrip("\n").split("\n") + [""] if path.is_file() else []


def reference_section(records, digest):
    """The performance budget of the reference run and its scaling from 1 to 2 threads."""
    rows = {t: records.get(f"reference_dx5_threads{t}") for t in REFERENCE_THREADS}
    if not any(rows.values()):
        return []
    lines = ["## Reference run: scenes/seed_rho500.toml, dx = 5 mm, t_end = 1 s", "",
             "Targets: at most 30 s of wall time on 2 cores (issue 15; the budget before it was 60 s), under 500 MB "
             "peak memory. The run is one at a time "
             "(no other run of this script beside it).", "",
             "threads | particles | steps | PPE iterations/step | wall time [s] | ns/particle-step | peak memory [MB] "
             "| speed-up over 1 thread", "--- | --- | --- | --- | --- | --- | --- | ---"]
    one = rows.get(1)
    for t, rec in rows.items():
        if not rec:
            continue
        s = rec["summary"]
        speedup = one["wall_s"] / rec["wall_s"] if one and rec["exit"] == 0 and one["exit"] == 0 else math.nan
        lines.append(f"{t} | {s.get('total_particles', '–')} | {s.get('steps', '–')} | "
                     f"{fmt(s.get('ppe_iterations_mean'), '.1f')} | {rec['wall_s']:.1f} | "
                     f"{fmt(s.get('ns_per_particle_step'), '.0f')} | {rec['peak_mb']:.0f} | {fmt(speedup, '.2f')}"
                     + ("" if rec["exit"] == 0 else f" (exit {rec['exit']})") + made_by(rec, digest))
    return lines + [""]


def plot(records, spacings):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return None
    fig, ax = plt.subplots(figsize=(7, 5))
    for case in SWEPT_CASES:
        points = []
        for dx in sorted(spacings, reverse=True):
            rec = records.get(f"{case}_dx{dx:g}")
            if rec and math.isfinite(rec.get("error", math.nan)) and rec["error"] > 0:
                points.append((rec["wall_s"], rec["error"], dx))
        if points:
            w, e, d = zip(*points)
            # Relative to the coarsest run, so the four error measures share one axis.
            ax.loglog(w, np.array(e) / e[0], "o-", label=f"{case} (error / {e[0]:.3g})")
            for wi, ei, di in zip(w, np.array(e) / e[0], d):
                ax.annotate(f"{di:g}", (wi, ei), textcoords="offset points", xytext=(3, 3), fontsize=7)
    ax.set_xlabel("wall time [s]")
    ax.set_ylabel("error / error at the coarsest dx")
    ax.set_title("plunge: error against wall time (labels: dx in mm)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    path = ROOT / "docs" / "images" / "work_precision.png"
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120, bbox_inches="tight")
    return "images/work_precision.png"


if __name__ == "__main__":
    sys.exit(main())
