#!/usr/bin/env python3
"""Convergence of the force and the entry in Δt and dx: writes the section "Convergence" of docs/validation.md
and docs/images/convergence_greenhow_lin.png.

    .venv/bin/python scripts/convergence.py [--dt-dx 10,5] [--cfl 0.2,0.1,0.05] [--dx 10,7.5,5,3.5,2.5]
        [--dx-cfl 0.1] [--driven-dx 10,5] [--set KEY=VALUE ...] [--fresh]

- Greenhow & Lin (scenes/greenhow_lin_rho500.toml): in Δt at each of --dt-dx over the Courant numbers --cfl,
  and in dx over --dx at Courant --dx-cfl: penetration at 0.12 s and its RMS difference up to 0.12 s from the
  boundary-element curve (Sun & Faltinsen 2006) and the experiment.
- The driven cylinder (scenes/driven_cylinder.toml), horizontal and vertical, 2 and 3 Hz, 1 cm: per period
  the fit F = −Ca ρπr² a + B v + c (scripts/driven_cylinder.py), and the fluid's energy against the body's work.
Runs go to out/convergence/<name>/ and are reused while their summary.json is there (--fresh reruns), one at a
time with 2 solver threads. --set passes scene settings to every run of the study (not to the seed rows of the
energy budget), and the section names them. Every figure is computed from the runs' own outputs.
"""
import argparse
import csv
import functools
import importlib.util
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from report_sections import replace_section  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "out" / "convergence"
REPORT = ROOT / "docs" / "validation.md"
TITLE = "## Convergence in Δt and dx, and the driven cylinder"

spec = importlib.util.spec_from_file_location("driven", ROOT / "scripts" / "driven_cylinder.py")
driven = importlib.util.module_from_spec(spec)
spec.loader.exec_module(driven)
spec = importlib.util.spec_from_file_location("transient", ROOT / "scripts" / "potential_flow_transient.py")
transient = importlib.util.module_from_spec(spec)
spec.loader.exec_module(transient)


def load_curve(path):
    rows = [l for l in open(path) if not l.startswith("#")]
    return np.array([[float(r["t_s"]), float(r["H_m"])] for r in csv.DictReader(rows)])


EXTRA_SETS = []


def run(plunge, name, scene, sets, fresh, study=True):
    sets = list(sets) + (EXTRA_SETS if study else [])
    out = OUT / name
    if fresh or not (out / "summary.json").is_file():
        cmd = [str(plunge), "run", scene, "--out", str(out), "--no-snapshots", "--no-plots",
               "--set", "numerics.threads=2"] + [a for s in sets for a in ("--set", s)]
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
    table = {}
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
        table[(dx, cfl)] = dict(h012=float(np.interp(0.12, t, h)), bem=rms(bem), exp=rms(exp),
                                steps=summary.get("steps"), wall=summary.get("wall_time_s"), t=t, h=h,
                                particles=summary.get("total_particles"), threads=summary.get("threads"))
    return table, bem, exp


@functools.lru_cache(maxsize=None)
def transient_ca(axis, frequency):
    """Ca per period of linear potential flow from rest (the same at every dx: computed once per case)."""
    return {p["period"]: p["Ca"] for p in transient.reference_periods(axis, frequency)}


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
                periods = driven.fit_periods(ts, axis, frequency, 0.055)
                en = driven.energy(ts)
                later = periods[1:]
                reference = transient_ca(axis, frequency)
                off = max(abs(p["Ca"] / reference[p["period"]] - 1) for p in later)
                rows.append(dict(dx=dx, axis=axis, f=frequency, transient_off=off,
                                 worst=max(p["unexplained"] for p in later),
                                 ca=np.mean([p["Ca"] for p in later]),
                                 ca_spread=np.std([p["Ca"] for p in later]),
                                 excess=float(np.max(en["excess"])) if en else math.nan,
                                 excess_t=float(en["t"][int(np.argmax(en["excess"]))]) if en else math.nan,
                                 per_period=[p["unexplained"] for p in periods]))
    return rows


# The seed's recipe: repulsion on surface pairs, no density-invariant source, the water never leaves the
# body and the dry ring keeps the Neumann extrapolation.
SEED = ['free_surface.repulsion_pairs="surface"', "numerics.density_invariance=0", "numerics.body_separation=false",
        "numerics.dry_body_atmosphere=false"]


def budgets(plunge, fresh):
    """The energy budget (probes.energy_budget) of the driven cylinder (3 Hz, x, dx 10 mm) and of the 3 s
    density-500 drop (dx 10 mm), with the seed's recipe and with the default scheme."""
    rows = []
    cases = [("driven cylinder, 10 periods", "scenes/driven_cylinder.toml", ["numerics.dx=0.01"]),
             ("drop ρ 500, 3 s", "scenes/seed_rho500.toml",
              ["numerics.dx=0.01", "run.t_end=3.0", "run.output_interval=0.01", "probes.energy_budget=true",
               "run.picture_times=[]"])]
    for label, scene, sets in cases:
        for scheme, extra in (("seed (surface pairs, γ = 0)", SEED), ("default", [])):
            name = ("driven" if "driven" in scene else "drop500") + ("_seed" if extra else "_default") + "_budget"
            ts = series(run(plunge, name, scene, sets + extra, fresh, study=not extra))
            e = ts["kinetic_energy"] + ts["potential_energy"]
            work = {k[5:]: ts[k][-1] for k in ts if k.startswith("work_")}
            body_e = ts["body_energy"] - ts["body_energy"][0] if "body_energy" in ts else 0 * e
            total = e - e[0] + body_e
            rows.append(dict(case=label, scheme=scheme, work=work, change=e[-1] - e[0],
                             max_total=float(np.max(total)), free="drop" in name))
    return rows


def potential_flow():
    """Ca along x and y from scripts/potential_flow_added_mass.py (linearised free surface at 3 and 2 Hz)."""
    spec = importlib.util.spec_from_file_location("pf", ROOT / "scripts" / "potential_flow_added_mass.py")
    pf = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(pf)
    out = {}
    for f in (3.0, 2.0):
        k = (2 * math.pi * f) ** 2 / 9.81
        out[f] = pf.added_mass([0.5, 0.15], 0.055, 1.0, 0.3, 5e-3, 128, k)
    out["inf"] = pf.added_mass([0.5, 0.15], 0.055, 1.0, 0.3, 5e-3, 128, math.inf)
    return out


def plot(table, bem, exp):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for (dx, cfl), r in sorted(table.items()):
        sel = r["t"] <= 0.13
        ax.plot(r["t"][sel], r["h"][sel], label=f"dx {dx:g} mm, Courant {cfl:g}", lw=1)
    ax.plot(bem[:, 0], bem[:, 1], "k--", label="boundary elements (Sun & Faltinsen 2006)")
    ax.plot(exp[:, 0], exp[:, 1], "ko", label="experiment (Greenhow & Lin 1983)")
    ax.set_xlabel("t after contact [s]")
    ax.set_ylabel("penetration [m]")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    path = ROOT / "docs" / "images" / "convergence_greenhow_lin.png"
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    return path.relative_to(ROOT / "docs")


def section(table, bem, exp, study, driven_rows, pf, image, commit):
    (dt_spacings, cfls), (spacings, dx_cfl) = study
    lines = [TITLE, "",
             f"Generated by `scripts/convergence.py` (commit `{commit}`, default scheme: repulsion on all close "
             f"pairs, density-invariant source γ = 0.02, measured next to the body too (`density_near_body = "
             f"\"disc_integral\"`), the water free to leave the body (`body_separation`), the ring in air at the "
             f"atmosphere's pressure (`dry_body_atmosphere`)"
             + (f"; with {', '.join('`' + s + '`' for s in EXTRA_SETS)}" if EXTRA_SETS else "")
             + "); every figure from the runs' own outputs.", "",
             "### Greenhow & Lin in Δt: penetration at 0.12 s, and RMS difference up to 0.12 s", "",
             "dx [mm] | Courant | steps | H(0.12 s) [m] | change from the larger Δt [mm] | RMS vs boundary elements [mm] | RMS vs experiment [mm]",
             "---: | ---: | ---: | ---: | ---: | ---: | ---:"]
    for dx in dt_spacings:
        previous = None
        for cfl in cfls:
            r = table[(dx, cfl)]
            change = "" if previous is None else f"{(r['h012'] - previous) * 1e3:+.2f}"
            lines.append(f"{dx:g} | {cfl:g} | {r['steps']} | {r['h012']:.4f} | {change} | {r['bem'] * 1e3:.2f} | "
                         f"{r['exp'] * 1e3:.2f}")
            previous = r["h012"]
    lines += ["", f"### Greenhow & Lin in dx at Courant {dx_cfl:g}", "",
              "dx [mm] | D/dx | particles | steps | wall time [s] (threads) | H(0.12 s) [m] | RMS vs boundary elements [mm] | "
              "RMS vs experiment [mm]", "---: | ---: | ---: | ---: | ---: | ---: | ---: | ---:"]
    for dx in spacings:
        r = table[(dx, dx_cfl)]
        lines.append(f"{dx:g} | {110 / dx:.0f} | {r['particles']} | {r['steps']} | {r['wall']:.0f} ({r['threads']}) | "
                     f"{r['h012']:.4f} | "
                     f"{r['bem'] * 1e3:.2f} | {r['exp'] * 1e3:.2f}")
    lines += ["", "Wall times on this shared 2-core machine with the threads given, with other work running: a "
              "cost indication only (docs/benchmarks.md has the timed runs).", ""]
    lines += [f"Boundary-element curve at 0.12 s: {np.interp(0.12, bem[:, 0], bem[:, 1]):.4f} m.", "",
              f"![Greenhow & Lin penetration]({image})", "",
              "### The driven cylinder: centre (0.5, 0.15) m, 1 cm amplitude, 10 periods", "",
              "Potential flow (scripts/potential_flow_added_mass.py, boundary elements in this basin, linearised free "
              "surface): Ca_x = {:.3f} / {:.3f}, Ca_y = {:.3f} / {:.3f} at 3 / 2 Hz ({:.3f}, {:.3f} in the "
              "high-frequency limit φ = 0). These are the periodic state's; the runs start from rest, and in the closed "
              "basin the sloshing the start sets off never dies out, so the reference for Ca period by period is the "
              "same fit applied to the linear potential-flow force of the same start (scripts/potential_flow_transient.py, "
              "boundary elements with the linearised free surface stepped in time).".format(
                  pf[3.0][0], pf[2.0][0], pf[3.0][1], pf[2.0][1], pf["inf"][0], pf["inf"][1]), "",
              "dx [mm] | axis | f [Hz] | Ca (mean of periods 2–10 ± std) | Ca's largest difference from the transient "
              "reference, periods 2–10 | worst unexplained fraction, periods 2–10 | "
              "max of fluid energy change − body work [J/m] (at t) | unexplained per period",
              "---: | --- | ---: | ---: | ---: | ---: | ---: | ---"]
    for r in driven_rows:
        lines.append(f"{r['dx']:g} | {r['axis']} | {r['f']:g} | {r['ca']:.3f} ± {r['ca_spread']:.3f} | "
                     f"{100 * r['transient_off']:.1f} % | {r['worst']:.3f} | {r['excess']:+.3f} ({r['excess_t']:.2f} s) | "
                     + " ".join(f"{u:.2f}" for u in r["per_period"]))
    return lines + [""]


def budget_lines(rows):
    keys = ["gravity", "viscosity", "repulsion", "pressure", "motion", "shifting", "safety", "body"]
    lines = ["### Where the energy came from: the work of each pass on the water [J/m]", "",
             "`probes.energy_budget`: the fluid's energy change split by pass of the step (their sum is the change "
             "exactly); `body` is the work the body did on the water. The seed's repulsion acts on pairs with a "
             "free-surface particle and switches on when a particle becomes one, releasing ½K(r₀ − r)² nobody "
             "stored; the default lets it act on every close pair (a potential), and holds the volume with γ = 0.02.",
             "", "case | scheme | " + " | ".join(keys) + " | fluid ΔE | max of (fluid + body) − initial",
             "--- | --- | " + " | ".join("---:" for _ in keys) + " | ---: | ---:"]
    for r in rows:
        lines.append(f"{r['case']} | {r['scheme']} | " + " | ".join(f"{r['work'].get(k, math.nan):+.2f}" for k in keys)
                     + f" | {r['change']:+.2f} | " + (f"{r['max_total']:+.3f}" if r["free"] else "–"))
    return lines + [""]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--dt-dx", default="10,5", help="spacings [mm] of the study in Δt")
    ap.add_argument("--cfl", default="0.2,0.1,0.05", help="Courant numbers of the study in Δt")
    ap.add_argument("--dx", default="10,7.5,5,3.5,2.5", help="spacings [mm] of the study in dx")
    ap.add_argument("--dx-cfl", type=float, default=0.1, help="Courant number of the study in dx")
    ap.add_argument("--driven-dx", default="10,5")
    ap.add_argument("--set", action="append", default=[], dest="sets", metavar="KEY=VALUE",
                    help="a scene setting for every run of the study (repeatable)")
    ap.add_argument("--fresh", action="store_true")
    ap.add_argument("--plunge", type=Path, default=ROOT / "target" / "release" / "plunge")
    args = ap.parse_args()
    EXTRA_SETS.extend(args.sets)
    dt_spacings = [float(d) for d in args.dt_dx.split(",")]
    cfls = [float(c) for c in args.cfl.split(",")]
    spacings = [float(d) for d in args.dx.split(",")]
    cases = [(dx, c) for dx in dt_spacings for c in cfls]
    cases += [(dx, args.dx_cfl) for dx in spacings if (dx, args.dx_cfl) not in cases]
    table, bem, exp = greenhow_lin(args.plunge, cases, args.fresh)
    rows = driven_runs(args.plunge, [float(d) for d in args.driven_dx.split(",") if d], args.fresh)
    image = plot(table, bem, exp)
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True,
                            text=True).stdout.strip()
    study = ((dt_spacings, cfls), (spacings, args.dx_cfl))
    lines = section(table, bem, exp, study, rows, potential_flow(), image, commit)
    lines += budget_lines(budgets(args.plunge, args.fresh))
    replace_section(REPORT, TITLE, lines)
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
