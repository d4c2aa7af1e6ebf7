#!/usr/bin/env python3
"""The pressure solve against resolution (issue 15): writes the section "Pressure solve against resolution"
of docs/benchmarks.md.

    .venv/bin/python scripts/pressure_scaling.py --baseline /path/to/plunge-118c9e7   # about 40 min
    .venv/bin/python scripts/pressure_scaling.py --cached                             # rewrite from out/

1. The pressure system of the Greenhow & Lin entry 5 ms after contact at dx = 10 / 5 / 2.5 mm, solved cold
   with each preconditioner (`examples/pressure_solvers.rs`): set-up, iterations, solve time.
2. The Greenhow & Lin entry (0.13 s) at dx = 10 / 5 / 2.5 mm with the multigrid (the default) and with
   ILU(0), 2 solver threads, one run at a time: PPE iterations per step, wall time, ns per particle-step,
   peak memory, and the largest difference of the penetration and of the wall loads between the two.
3. The reference drop (scenes/seed_rho500.toml) to t = 0.5 s (contact at 0.32 s) at the same spacings:
   PPE iterations per step.
4. The reference run (seed_rho500, dx 5 mm, 1 s, 2 threads) with the baseline binary and with this one,
   back to back.

Runs go to out/benchmarks/<name>/ and are reused while made by the same binary (scripts/benchmarks.py's
cache); --fresh reruns them.
"""

import argparse
import csv
import os
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import benchmarks  # noqa: E402
from report_sections import replace_section  # noqa: E402

ROOT = benchmarks.ROOT
OUT = benchmarks.OUT
TITLE = "## Pressure solve against resolution"
SPACINGS_MM = [10.0, 5.0, 2.5]
THREADS = 2
PRECONDITIONERS = ["multigrid", "ilu0"]
benchmarks.CASES["reference_entry"] = ("scenes/seed_rho500.toml", ["run.t_end=0.5", "run.picture_times=[]"])


def columns(record):
    with open(OUT / record["name"] / "timeseries.csv") as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in ("t", "penetration", "wall_left_force", "wall_right_force")}


def largest_differences(a, b):
    """Largest |Δ penetration| (m) and largest |Δ wall load| relative to the load (over both walls), up to
    t = 0.12 s (the window of the penetration's error against the experiment)."""
    ca, cb = columns(a), columns(b)
    n = min(len(ca["t"]), len(cb["t"]), sum(1 for t in ca["t"] if t <= 0.12 + 1e-9))
    pen = max(abs(ca["penetration"][k] - cb["penetration"][k]) for k in range(n))
    wall = max(abs(ca[w][k] - cb[w][k]) / max(abs(ca[w][k]), 1.0)
               for w in ("wall_left_force", "wall_right_force") for k in range(1, n))
    return pen, wall


def largest_jump(record):
    """Largest change of the left-wall load between consecutive outputs up to t = 0.12 s, relative."""
    c = columns(record)
    v = [w for t, w in zip(c["t"], c["wall_left_force"]) if 0.01 < t <= 0.12 + 1e-9]
    return max((abs(b - a) / max(abs(a), 1.0) for a, b in zip(v, v[1:])), default=float("nan"))


def matrix_table(fresh):
    cache = OUT / "pressure_solvers.md"
    if fresh or not cache.is_file():
        subprocess.run(["cargo", "build", "--release", "--example", "pressure_solvers"], cwd=ROOT, check=True)
        table = subprocess.run([str(ROOT / "target" / "release" / "examples" / "pressure_solvers"),
                                "--threads", str(THREADS)], cwd=ROOT, check=True, capture_output=True,
                               text=True).stdout
        commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True,
                                text=True).stdout.strip()
        cache.parent.mkdir(parents=True, exist_ok=True)
        cache.write_text(f"<!-- commit {commit}, {time.strftime('%Y-%m-%d')} -->\n" + table)
    body = cache.read_text().rstrip("\n").split("\n")
    return body[0].removeprefix("<!-- ").removesuffix(" -->"), body[1:]


def fmu_overhead(fresh):
    """The FMU's step overhead and real-time factor (fmu/examples/step_overhead.rs) at dx 10 and 5 mm."""
    cache = OUT / "step_overhead.md"
    if fresh or not cache.is_file():
        subprocess.run(["cargo", "build", "--release", "-p", "plunge-fmu", "--lib", "--example", "step_overhead"],
                       cwd=ROOT, check=True)
        env = dict(os.environ, PLUNGE_FMU_LIBRARY=str(ROOT / "target" / "release" / "libplunge.so"))
        text = [f"<!-- {time.strftime('%Y-%m-%d')} -->"]
        for dx in ("0.01", "0.005"):
            out = subprocess.run([str(ROOT / "target" / "release" / "examples" / "step_overhead"), dx], cwd=ROOT,
                                 env=env, check=True, capture_output=True, text=True).stdout
            text += [f"    {line}" for line in out.rstrip("\n").split("\n")] + [""]
        cache.write_text("\n".join(text) + "\n")
    body = cache.read_text().rstrip("\n").split("\n")
    return body[0].removeprefix("<!-- ").removesuffix(" -->"), body[1:]


def row(rec, digest):
    s = rec["summary"]
    return (f"{s.get('total_particles', '–')} | {s.get('steps', '–')} | {benchmarks.fmt(s.get('ppe_iterations_mean'), '.1f')}"
            f" | {rec['wall_s']:.1f} | {benchmarks.fmt(s.get('ns_per_particle_step'), '.0f')} | {rec['peak_mb']:.0f}"
            + ("" if rec["exit"] == 0 else f" (exit {rec['exit']})") + benchmarks.made_by(rec, digest))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--plunge", type=Path, default=ROOT / "target" / "release" / "plunge")
    ap.add_argument("--baseline", type=Path, help="plunge binary of the baseline commit (118c9e7)")
    ap.add_argument("--baseline-name", default="118c9e7")
    ap.add_argument("--ilu-plunge", type=Path,
                    help="binary for the ILU(0) runs (default --plunge): an earlier build whose ILU(0) path is "
                         "unchanged keeps its cached runs")
    ap.add_argument("--fresh", action="store_true")
    ap.add_argument("--cached", action="store_true", help="only rewrite the section from the cached runs")
    ap.add_argument("--report", type=Path, default=ROOT / "docs" / "benchmarks.md")
    args = ap.parse_args()
    digest = benchmarks.binary_digest(args.plunge)

    def run(name, case, dx, extra, binary=args.plunge, binary_digest=digest):
        if args.cached:
            import json
            path = OUT / name / "record.json"
            return json.loads(path.read_text()) if path.is_file() else None
        print(f"running {name}", flush=True)
        return benchmarks.run_one(binary, binary_digest, name, case, dx, extra, THREADS, args.fresh)

    stamp, matrix = matrix_table(args.fresh and not args.cached)
    lines = [TITLE, "",
             "Made by `scripts/pressure_scaling.py`. 2 solver threads, one run at a time on the shared 2-core "
             "machine (wall times indicative; iterations and steps exact). Default tolerance 1e-5.", "",
             f"### The pressure system alone ({stamp})", "",
             "The Greenhow & Lin entry 5 ms after contact, the free surface where ∇·r < 1.5, a divergence source "
             "of the size a step sees; BiCGSTAB from x = 0 (`cargo run --release --example pressure_solvers`, the "
             "fastest of 3). Operator complexity: non-zeros of all levels over those of the finest.", "",
             *matrix, ""]
    crates = OUT.parent / "amg_crates" / "table.md"
    lines += ["### Another crate's multigrid on the same systems", ""]
    if crates.is_file():
        lines += ["`peers/amg_crates/run.sh` (its own cargo project outside the workspace: the crate is not a "
                  "dependency of plunge) dumps the three systems above and runs nalgebra-sparse-linalg's AMG "
                  "(classical coarsening, Gauss–Seidel smoothing) as that crate offers it, V-cycles as a "
                  "stationary solver, one thread, to the same relative residual. Its smoother stops on a row "
                  "whose diagonal is below its absolute tolerance, which our Neumann rows (diagonal 1) trip on "
                  "every cycle with the residual never moving; the rows are scaled to a unit diagonal for it.",
                  "", *crates.read_text().rstrip("\n").split("\n"), "",
                  "plunge keeps its own multigrid (`src/solver/multigrid.rs`): on the same systems it needs fewer "
                  "cycles at every spacing and their number does not grow with refinement, where the crate's does "
                  "(the two tables above); and every part of it runs on the solver's threads with the same bits "
                  "for any thread count.", ""]
    else:
        lines += ["(not measured here: run peers/amg_crates/run.sh)", ""]
    lines += ["### Greenhow & Lin (0.13 s), multigrid against ILU(0)", "",
             "dx [mm] | preconditioner | particles | steps | PPE iterations/step | wall time [s] | "
             "ns/particle-step | peak memory [MB]", "--- | --- | --- | --- | --- | --- | --- | ---"]
    pairs = {}
    for dx in SPACINGS_MM:
        for pc in PRECONDITIONERS:
            binary = args.ilu_plunge if pc == "ilu0" and args.ilu_plunge else args.plunge
            rec = run(f"scaling_gl_dx{dx:g}_{pc}", "greenhow_lin", dx, [f'numerics.preconditioner="{pc}"'],
                      binary=binary, binary_digest=benchmarks.binary_digest(binary))
            if rec:
                pairs.setdefault(dx, {})[pc] = rec
                lines.append(f"{dx:g} | {pc} | " + row(rec, digest))
    lines += ["", "Largest difference up to t = 0.12 s of each run from the multigrid run at tolerance 1e-7 (the "
              "solution the tolerance approximates): the solver's error, not a change of method. Outputs every "
              "1 ms; where a run's own wall load jumps between two outputs by more than the difference, the "
              "difference is a transient met at another instant, not an error of the solve.", "",
              "dx [mm] | preconditioner (tolerance 1e-5) | penetration [mm] | wall load [% of the load] | "
              "largest jump of its wall load between outputs [%] | same, the 1e-7 run [%]",
              "--- | --- | --- | --- | --- | ---"]
    for dx, p in pairs.items():
        tight = run(f"scaling_gl_dx{dx:g}_multigrid_tol1e-7", "greenhow_lin", dx,
                    ['numerics.preconditioner="multigrid"', "numerics.ppe_tolerance=1e-7"])
        for pc, rec in p.items():
            if tight and rec["exit"] == 0 and tight["exit"] == 0:
                pen, wall = largest_differences(tight, rec)
                lines.append(f"{dx:g} | {pc} | {pen * 1e3:.4f} | {100 * wall:.3f} | "
                             f"{100 * largest_jump(rec):.1f} | {100 * largest_jump(tight):.1f}")
    lines += ["", "### Reference drop to t = 0.5 s (entry at 0.32 s), multigrid", "",
              "dx [mm] | particles | steps | PPE iterations/step | wall time [s] | ns/particle-step | "
              "peak memory [MB]", "--- | --- | --- | --- | --- | --- | ---"]
    for dx in SPACINGS_MM:
        rec = run(f"scaling_reference_entry_dx{dx:g}", "reference_entry", dx, [])
        if rec:
            lines.append(f"{dx:g} | " + row(rec, digest))
    lines += ["", f"### The reference run against {args.baseline_name}, back to back", "",
              "binary | particles | steps | PPE iterations/step | wall time [s] | ns/particle-step | "
              "peak memory [MB]", "--- | --- | --- | --- | --- | --- | ---"]
    if args.baseline or args.cached:
        base_digest = benchmarks.binary_digest(args.baseline) if args.baseline else None
        base = run(f"scaling_reference_{args.baseline_name}", "reference", 5.0, [],
                   binary=args.baseline, binary_digest=base_digest)
        new = run("scaling_reference_new", "reference", 5.0, [])
        if base:
            lines.append(f"{args.baseline_name} | " + row(base, base["binary"]))
        if new:
            lines.append("this commit | " + row(new, digest))
        if base and new:
            lines += ["", f"Wall time ratio {new['wall_s'] / base['wall_s']:.2f} (this commit / {args.baseline_name})."]
    stamp, overhead = fmu_overhead(args.fresh and not args.cached)
    lines += ["", f"### The FMU stepped by a master, h = 1 ms ({stamp})", "",
              "`PLUNGE_FMU_LIBRARY=target/release/libplunge.so cargo run --release -p plunge-fmu --example "
              "step_overhead DX`: the cost of an fmi2DoStep with no sub-step and with one, and the real-time "
              "factor (simulated seconds per wall second), the cylinder held above still water and forced into "
              "it at 1 m/s:", "", *overhead]
    lines.append("")
    replace_section(args.report, TITLE, lines)
    print(f"wrote the section of {args.report}")


if __name__ == "__main__":
    main()
