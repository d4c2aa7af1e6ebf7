#!/usr/bin/env python3
"""The cost of plunge: the reference run, the cost of a step by pass, the solver's options, the log of
optimisations; writes those sections of docs/benchmarks.md (the section "Error against run time" is
scripts/error_vs_time.py's, "Pressure solve against resolution" scripts/pressure_scaling.py's; they are kept).

    .venv/bin/python scripts/benchmarks.py                  # everything (about 15 min on the shared 2 cores)
    .venv/bin/python scripts/benchmarks.py --no-options     # the options study from its cache
    .venv/bin/python scripts/benchmarks.py --threads 2

- The solver's options (tolerance, kernel, shifting, Courant number) on the Greenhow & Lin entry at dx = 5 mm
  (a spacing that divides the basin), each against the default: penetration RMS from the boundary-element
  curve up to 0.12 s (computed here from timeseries.csv), steps, iterations and wall time.
- The reference run (scenes/seed_rho500.toml, dx = 5 mm, t_end = 1 s) with 2 solver threads and with 1, one
  run at a time, for the performance budget and the thread scaling (--reference-only runs just these).
- The cost of one step split by pass (examples/step_cost_by_pass.rs) for the still tank (also with the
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
OPTION_DX_MM = 5.0
BEM = ROOT / "data" / "sun_faltinsen_2006_bem_rho500_penetration.csv"

CASES = {
    "greenhow_lin": ("scenes/greenhow_lin_rho500.toml", ["run.picture_times=[]"]),
    "reference": ("scenes/seed_rho500.toml", ["run.t_end=1.0", "run.picture_times=[]"]),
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
    (folder / "summary.json").unlink(missing_ok=True)
    with open(folder / "log.txt", "w") as log:
        proc = subprocess.Popen(command, cwd=ROOT, stdout=log, stderr=subprocess.STDOUT)
        # A run whose steps collapse (a particle thrown: Δt falls by decades) would hold the study for
        # hours: it is stopped at RUN_TIME_LIMIT and reported as stopped, with the time it reached.
        while True:
            pid, status, usage = os.wait4(proc.pid, os.WNOHANG)
            if pid != 0:
                break
            if time.perf_counter() - started > RUN_TIME_LIMIT:
                proc.kill()
                _, status, usage = os.wait4(proc.pid, 0)
                break
            time.sleep(0.2)
    wall = time.perf_counter() - started
    exit_code = os.waitstatus_to_exitcode(status)
    if wall > RUN_TIME_LIMIT:
        exit_code = f"stopped after {RUN_TIME_LIMIT:.0f} s, {last_progress(folder / 'log.txt')}"
    summary = json.loads((folder / "summary.json").read_text()) if (folder / "summary.json").is_file() else {}
    record = {"name": name, "case": case, "dx_mm": dx_mm, "extra": extra, "binary": digest,
              "exit": exit_code, "wall_s": wall, "peak_mb": usage.ru_maxrss / 1024.0, "summary": summary}
    record_path.write_text(json.dumps(record, indent=1) + "\n")
    return record


RUN_TIME_LIMIT = 300.0


def exit_note(code):
    """Nothing for a run that ended well; its exit code, or why it was stopped."""
    if code == 0:
        return ""
    return f" ({code})" if isinstance(code, str) else f" (exit {code})"


def last_progress(log):
    """The last progress line of a run's log ("t = …/… s, N steps, Δt = …"), without what follows the Δt."""
    text = log.read_text(errors="replace").replace("\r", "\n") if log.is_file() else ""
    lines = [line.strip() for line in text.split("\n") if line.strip().startswith("t = ")]
    return lines[-1].split(", next step")[0] if lines else "no progress line"


def error_of(record):
    """The Greenhow & Lin penetration's RMS from the boundary-element curve up to 0.12 s (contact at t = 0)."""
    import csv
    s = record["summary"]
    if not s or s.get("t_reached", 0) < s.get("t_end", 1) - 1e-9:
        return math.nan
    with open(OUT / record["name"] / "timeseries.csv") as f:
        rows = list(csv.DictReader(f))
    t = np.array([float(r["t"]) for r in rows])
    h = np.array([float(r["penetration"]) for r in rows])
    ref = [line for line in open(BEM) if not line.startswith("#")]
    rt, rh = np.array([(float(r["t_s"]), float(r["H_m"])) for r in csv.DictReader(ref)]).T
    keep = rt <= 0.12 + 1e-9
    return float(np.sqrt(np.mean((np.interp(rt[keep], t, h) - rh[keep]) ** 2)))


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
    ap.add_argument("--jobs", type=int, default=2, help="runs at a time (default 2)")
    ap.add_argument("--threads", type=int, default=1, help="solver threads per run (default 1)")
    ap.add_argument("--no-options", action="store_true",
                    help="do not run the options study (its rows come from the cache, whatever binary made them)")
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
    option_jobs = [(f"greenhow_lin_dx{OPTION_DX_MM:g}" + ("" if label == "default" else f"_{label.replace('=', '_')}"),
                    "greenhow_lin", OPTION_DX_MM, extra) for label, extra in OPTIONS.items()]
    records = {}
    # The options study from its cache (whatever binary made it) with --no-options or --reference-only.
    from_cache = args.no_options or args.reference_only
    jobs = [] if from_cache else option_jobs
    for (n, c, d, e) in option_jobs if from_cache else []:
        path = OUT / n / "record.json"
        if path.is_file():
            records[n] = json.loads(path.read_text())
    started = time.time()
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
    for rec in records.values():
        rec["error"] = error_of(rec) if rec["case"] == "greenhow_lin" else math.nan

    write_report(args, records, digest)
    return 0


def fmt(x, spec):
    return "–" if x is None or (isinstance(x, float) and not math.isfinite(x)) else format(x, spec)


def write_report(args, records, digest):
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True,
                            text=True).stdout.strip()
    lines = ["# Benchmarks: cost, and error against run time", "",
             f"Generated by `scripts/benchmarks.py` (do not edit by hand); {time.strftime('%Y-%m-%d')}, commit "
             f"`{commit}`, plunge binary {digest}. Machine: {cpu_model()}, {os.cpu_count()} cores (shared with "
             f"other work: wall times are indicative), {args.threads} solver thread(s) per run, {args.jobs} run(s) "
             f"at a time. Peak memory = the run's maximum resident set. A row ending in † was made by an earlier "
             f"binary (its digest follows) and reused from the cache of out/benchmarks/. The sections this script does "
             f"not write (\"Error against run time\": scripts/error_vs_time.py; \"Pressure solve against "
             f"resolution\": scripts/pressure_scaling.py; the FMU's step cost) are kept from their own runs and "
             f"dates: compare wall times within one table only.", ""]
    lines += reference_section(records, digest)
    lines += pass_cost_section(fresh=args.fresh)
    lines += optimisation_log()
    option_rows = []
    for label in OPTIONS:
        name = f"greenhow_lin_dx{OPTION_DX_MM:g}" + ("" if label == "default" else f"_{label.replace('=', '_')}")
        rec = records.get(name)
        if rec:
            s = rec["summary"]
            error = rec["error"] * 1e3 if math.isfinite(rec["error"]) else math.nan
            option_rows.append(f"{label} | {s.get('steps', '–')} | {fmt(s.get('ppe_iterations_mean'), '.1f')} | "
                               f"{rec['wall_s']:.1f} | {fmt(error, '.2f')}"
                               + exit_note(rec["exit"]) + made_by(rec, digest))
    if option_rows:
        lines += [f"## The solver's options on the Greenhow & Lin entry, dx = {OPTION_DX_MM:g} mm", "",
                  "Each option against the default (first row): penetration RMS from the boundary-element curve up "
                  "to 0.12 s.", "",
                  "option | steps | PPE iterations/step | wall time [s] | RMS from the boundary elements [mm]",
                  "--- | ---: | ---: | ---: | ---:", *option_rows, ""]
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


if __name__ == "__main__":
    sys.exit(main())
