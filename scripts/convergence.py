#!/usr/bin/env python3
"""Convergence of the entry and the driven cylinder's force in Δt and dx: makes the runs and writes their
figures to out/convergence/results.json, from which scripts/validation-report.py renders the section
"Convergence" of docs/validation.md (this script writes nothing under docs/).

    .venv/bin/python scripts/convergence.py [--dt-dx 10,5] [--cfl 0.2,0.1,0.05] [--dx 10,5,2.5]
        [--dx-cfl 0.1] [--driven-dx 10,5] [--set KEY=VALUE ...] [--fresh] [--plunge PATH] [--threads N]

- Greenhow & Lin (scenes/greenhow_lin_rho500.toml): in Δt at each of --dt-dx over the Courant numbers --cfl,
  and in dx over --dx at Courant --dx-cfl: penetration at 0.12 s and its RMS difference up to 0.12 s from the
  boundary-element curve (Sun & Faltinsen 2006) and the experiment.
- The driven cylinder (scenes/driven_cylinder.toml), horizontal and vertical, 2 and 3 Hz, 1 cm: per period
  the fit F = −Ca ρπr² a + B v + c (scripts/driven_cylinder.py) against the same fit of linear potential flow
  from rest (scripts/potential_flow_transient.py), and the fluid's energy against the body's work.
Runs go to out/convergence/<name>/ and are reused while their summary.json is there (--fresh reruns), one at a
time with --threads solver threads (default $THREADS or 1; `--set numerics.threads=N` comes first, so a
--set of the caller wins). --plunge (default $PLUNGE or target/release/plunge) is the binary. --set passes scene
settings to every run of the study, and results.json names them. Every figure is computed from the runs' own
outputs.
"""
import argparse
import csv
import functools
import importlib.util
import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "out" / "convergence"
RESULTS = OUT / "results.json"
# The layout of results.json; scripts/validation-report.py refuses another.
RESULTS_FORMAT = 1

spec = importlib.util.spec_from_file_location("driven", ROOT / "scripts" / "driven_cylinder.py")
driven = importlib.util.module_from_spec(spec)
spec.loader.exec_module(driven)
spec = importlib.util.spec_from_file_location("second", ROOT / "scripts" / "driven_second_harmonic.py")
second_harmonic = importlib.util.module_from_spec(spec)
spec.loader.exec_module(second_harmonic)
spec = importlib.util.spec_from_file_location("transient", ROOT / "scripts" / "potential_flow_transient.py")
pf_transient = importlib.util.module_from_spec(spec)
spec.loader.exec_module(pf_transient)


def load_curve(path):
    rows = [l for l in open(path) if not l.startswith("#")]
    return np.array([[float(r["t_s"]), float(r["H_m"])] for r in csv.DictReader(rows)])


EXTRA_SETS = []
THREADS = [1]
# Each run's command (for the report), by run name.
COMMANDS = {}


def quoted(args):
    return " ".join(a if all(c.isalnum() or c in "_./=,:+-" for c in a) else f"'{a}'" for a in args)


def run(plunge, name, scene, sets, fresh):
    sets = list(sets) + EXTRA_SETS
    out = OUT / name
    COMMANDS[name] = "plunge run " + quoted([scene] + [a for s in sets for a in ("--set", s)])
    if fresh or not (out / "summary.json").is_file():
        # The thread count first: a later --set of the same key replaces it.
        cmd = [str(plunge), "run", scene, "--out", str(out), "--no-snapshots", "--no-plots",
               "--set", f"numerics.threads={THREADS[0]}"] + [a for s in sets for a in ("--set", s)]
        print("running", name, flush=True)
        subprocess.run(cmd, cwd=ROOT, check=False, stdout=subprocess.DEVNULL)
    return out


def series(out):
    with open(out / "timeseries.csv") as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def greenhow_lin(plunge, cases, fresh):
    bem = load_curve(ROOT / "data" / "sun_faltinsen_2006_bem_rho500_penetration.csv")
    exp = load_curve(ROOT / "data" / "greenhow_lin_1983_rho500_penetration.csv")
    rows = []
    for dx, cfl in cases:
        name = f"gl_dx{dx:g}_cfl{cfl:g}"
        out = run(plunge, name, "scenes/greenhow_lin_rho500.toml",
                  [f"numerics.dx={dx / 1000}", f"numerics.cfl={cfl}", "run.picture_times=[]"], fresh)
        ts = series(out)
        t, h = ts["t"], ts["penetration"]

        def rms(ref):
            sel = (ref[:, 0] > 0) & (ref[:, 0] <= min(0.12, t[-1]) + 1e-9)
            return math.sqrt(np.mean((np.interp(ref[sel, 0], t, h) - ref[sel, 1]) ** 2))

        summary = json.loads((out / "summary.json").read_text())
        keep = t <= 0.13 + 1e-9
        rows.append(dict(name=name, command=COMMANDS[name], dx=dx, cfl=cfl, h012=float(np.interp(0.12, t, h)),
                         rms_bem=rms(bem),
                         rms_exp=rms(exp), t_reached=float(t[-1]), steps=summary.get("steps"),
                         wall_time_s=summary.get("wall_time_s"), particles=summary.get("total_particles"),
                         threads=summary.get("threads"), ppe_iterations=summary.get("ppe_iterations_mean"),
                         t=[float(x) for x in t[keep]], h=[float(x) for x in h[keep]]))
    return rows, float(np.interp(0.12, bem[:, 0], bem[:, 1]))


@functools.lru_cache(maxsize=None)
def transient(axis, frequency):
    """Linear potential flow from rest (the same at every dx: computed once per case): the fit per period and
    the force's time series, in the fit's form."""
    args = pf_transient.parser().parse_args(["--axis", axis, "--frequency", str(frequency), "--periods", "10"])
    rows, _, _ = pf_transient.simulate(args)
    periods = pf_transient.fit(rows, args)
    return periods, rows


def driven_runs(plunge, spacings, fresh):
    rows = []
    for dx in spacings:
        for axis, amplitude in (("x", "[0.01, 0.0]"), ("y", "[0.0, 0.01]")):
            for frequency in (3.0, 2.0):
                name = f"driven_dx{dx:g}_{axis}_{frequency:g}hz"
                out = run(plunge, name, "scenes/driven_cylinder.toml",
                          [f"numerics.dx={dx / 1000}", f"body.oscillation_amplitude={amplitude}",
                           f"body.oscillation_frequency={frequency}", f"run.t_end={10 / frequency}"], fresh)
                ts = series(out)
                summary = json.loads((out / "summary.json").read_text())
                periods = driven.fit_periods(ts, axis, frequency, 0.055)
                en = driven.energy(ts)
                later = periods[1:]
                # The fit with the second harmonic 2ω beside the linear model (scripts/driven_second_harmonic.py).
                with_second = second_harmonic.periods(ts, axis, frequency, 0.055)
                reference = {p["period"]: p["Ca"] for p in transient_periods(axis, frequency)}
                off = max(abs(p["Ca"] / reference[p["period"]] - 1) for p in later)
                rows.append(dict(name=name, command=COMMANDS[name], dx=dx, axis=axis, f=frequency, transient_off=off,
                                 worst=max(p["unexplained"] for p in later),
                                 worst_with_second=float(max(p[3] for p in with_second)),
                                 second_cos=float(np.mean([p[4] for p in with_second])),
                                 ca=float(np.mean([p["Ca"] for p in later])),
                                 ca_spread=float(np.std([p["Ca"] for p in later])),
                                 excess=float(np.max(en["excess"])) if en else math.nan,
                                 excess_t=float(en["t"][int(np.argmax(en["excess"]))]) if en else math.nan,
                                 fluid_change=float(en["change"][-1]) if en else math.nan,
                                 work={k[5:]: float(v) for k, v in en["passes"].items()} if en else {},
                                 steps=summary.get("steps"), wall_time_s=summary.get("wall_time_s"),
                                 threads=summary.get("threads"), particles=summary.get("total_particles"),
                                 periods=[{k: float(v) for k, v in p.items()} for p in periods],
                                 reference=[{"period": k, "Ca": float(v)} for k, v in sorted(reference.items())]))
    return rows


def transient_periods(axis, frequency):
    return transient(axis, frequency)[0]


def potential_flow():
    """Ca along x and y from scripts/potential_flow_added_mass.py (linearised free surface at 3 and 2 Hz, and
    the high-frequency limit φ = 0)."""
    spec = importlib.util.spec_from_file_location("pf", ROOT / "scripts" / "potential_flow_added_mass.py")
    pf = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(pf)
    out = {}
    for f in (3.0, 2.0):
        k = (2 * math.pi * f) ** 2 / 9.81
        out[f"{f:g}"] = [float(c) for c in pf.added_mass([0.5, 0.15], 0.055, 1.0, 0.3, 5e-3, 128, k)[:2]]
    out["inf"] = [float(c) for c in pf.added_mass([0.5, 0.15], 0.055, 1.0, 0.3, 5e-3, 128, math.inf)[:2]]
    return out


def transient_forces(driven_rows):
    """The linear potential-flow force from rest of each driven case, t and F (for the plot)."""
    out = {}
    for axis, f in sorted({(r["axis"], r["f"]) for r in driven_rows}):
        rows = transient(axis, f)[1]
        out[f"{axis}_{f:g}"] = dict(t=[float(x) for x in rows[:, 0]], force=[float(x) for x in rows[:, 1]])
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--dt-dx", default="10,5", help="spacings [mm] of the study in Δt")
    ap.add_argument("--cfl", default="0.2,0.1,0.05", help="Courant numbers of the study in Δt")
    ap.add_argument("--dx", default="10,5,2.5", help="spacings [mm] of the study in dx (dividing the basin)")
    ap.add_argument("--dx-cfl", type=float, default=0.1, help="Courant number of the study in dx")
    ap.add_argument("--driven-dx", default="10,5")
    ap.add_argument("--set", action="append", default=[], dest="sets", metavar="KEY=VALUE",
                    help="a scene setting for every run of the study (repeatable)")
    ap.add_argument("--fresh", action="store_true")
    ap.add_argument("--plunge", type=Path,
                    default=Path(os.environ.get("PLUNGE", ROOT / "target" / "release" / "plunge")))
    ap.add_argument("--threads", type=int, default=int(os.environ.get("THREADS", "1")))
    args = ap.parse_args()
    EXTRA_SETS.extend(args.sets)
    THREADS[0] = args.threads
    plunge = args.plunge if args.plunge.is_absolute() else (Path.cwd() / args.plunge)
    dt_spacings = [float(d) for d in args.dt_dx.split(",")]
    cfls = [float(c) for c in args.cfl.split(",")]
    spacings = [float(d) for d in args.dx.split(",")]
    cases = [(dx, c) for dx in dt_spacings for c in cfls]
    cases += [(dx, args.dx_cfl) for dx in spacings if (dx, args.dx_cfl) not in cases]
    gl, bem_012 = greenhow_lin(plunge, cases, args.fresh)
    rows = driven_runs(plunge, [float(d) for d in args.driven_dx.split(",") if d], args.fresh)
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True,
                            text=True).stdout.strip()
    results = dict(format=RESULTS_FORMAT, commit=commit, plunge=str(args.plunge), threads=args.threads,
                   sets=EXTRA_SETS, study=dict(dt_dx=dt_spacings, cfl=cfls, dx=spacings, dx_cfl=args.dx_cfl),
                   bem_h012=bem_012, greenhow_lin=gl, driven=rows, potential_flow=potential_flow(),
                   transient_force=transient_forces(rows))
    OUT.mkdir(parents=True, exist_ok=True)
    RESULTS.write_text(json.dumps(results, indent=1))
    for r in gl:
        print(f"G&L dx {r['dx']:g} mm, Courant {r['cfl']:g}: H(0.12 s) {r['h012']:.4f} m, RMS from the boundary "
              f"elements {r['rms_bem'] * 1e3:.2f} mm, from the experiment {r['rms_exp'] * 1e3:.2f} mm")
    for r in rows:
        print(f"driven dx {r['dx']:g} mm {r['axis']} {r['f']:g} Hz: Ca {r['ca']:.3f} ± {r['ca_spread']:.3f}, "
              f"{100 * r['transient_off']:.1f} % off the transient, worst unexplained {r['worst']:.3f}")
    print(f"wrote {RESULTS.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
