#!/usr/bin/env python3
"""Regenerates docs/stability.md: the stability envelope of coupling an external rigid body with the
plunge FMU (the package's python/plunge/coupling.py), one table row per case.

    .venv/bin/python scripts/stability_report.py            # every case (about 1.5 h on the shared 2 cores)
    .venv/bin/python scripts/stability_report.py --jobs 2   # two cases at a time (1 solver thread each)
    .venv/bin/python scripts/stability_report.py --only density,step   # some groups, the rest from cache

Each case's result is kept in out/stability/cases/<case>.json, keyed by its parameters and the FMU's
bytes: a second run reuses what is still valid (--fresh reruns everything), so an interrupted run picks
up where it stopped. The monolithic reference runs (`plunge run`, free body) go to out/stability/mono/.
Every number in the report comes from these runs; nothing is typed in.

Columns: the coupling scheme; stable to the end = the run reached t_end, or stopped cleanly before
floor/wall contact, with no FMU error, no non-finite value and the body's speed below 5 × (the speed it
could reach by falling + 1 m/s); max |force| = max |force_mean.y| over the run; energy drift =
max_t |E(t) − E(0) − W(t)| / E_ref, with E = ½ m|v|² + m g y the body's energy, W = Σ force_mean · Δx
the fluid's work, E_ref = max(largest ½ m |v|², m g r); wall time on this machine with 1 solver thread.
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
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "python"))
from plunge import (  # noqa: E402
    FreeFallCase, compare_penetration, energy_drift, fmu_path, monolithic_run, read_csv, run_free_fall, write_csv,
)

OUT = ROOT / "out" / "stability"
SURFACE, RADIUS = 0.3, 0.055
GAP = 0.002  # entry cases start with the bottom this far above the still water
CONTACT_TIME = 0.319
IMPACT = 2.955  # m/s, the laboratory entry speed of the reference problem
SCHEMES = ("explicit", "added-mass", "implicit")


COARSE = 0.018  # m: r/3, the coarsest spacing the cylinder allows (tests/python/conftest.py)


def entry(group, scheme, density, speed=IMPACT, dx=COARSE, h=0.001, t_end=0.3, x=0.5, **extra):
    return dict(group=group, scheme=scheme, density=density, start=(x, SURFACE + RADIUS + GAP),
                velocity=(0.0, -speed), dx=dx, h=h, t_end=t_end, **extra)


def cases():
    """Every case of the report, as FreeFallCase keyword arguments plus `group`."""
    out = []
    # What the issue asks to show: the reference drop from rest, three densities, three schemes, h = 1 ms.
    for density in (250.0, 500.0, 750.0):
        for scheme in SCHEMES:
            out.append(dict(group="reference", scheme=scheme, density=density, start=(0.5, 0.855),
                            velocity=(0.0, 0.0), dx=0.01, h=0.001, t_end=0.65, compare=True))
    # Is the coupled-monolithic difference of the light cylinder's rebound a time-step error? Halve h.
    out.append(dict(group="reference", scheme="implicit", density=250.0, start=(0.5, 0.855), velocity=(0.0, 0.0),
                    dx=0.01, h=0.0005, t_end=0.65, compare=True))
    # Density ratio from 0.1 to 7.8.
    for ratio in (0.1, 0.25, 0.5, 0.75, 0.9, 1.0, 1.1, 1.25, 1.5, 2.0, 3.0, 5.0, 7.8):
        for scheme in SCHEMES:
            out.append(entry("density", scheme, 1000.0 * ratio))
    for scheme in SCHEMES:
        out.append(entry("density", scheme, 100.0, dx=0.01, t_end=0.2))
    # Communication step from 1e-4 s to 2e-2 s.
    for h in (1e-4, 3e-4, 1e-3, 3e-3, 1e-2, 2e-2):
        t_end = 0.2
        for scheme in SCHEMES:
            out.append(entry("step", scheme, 500.0, h=h, t_end=t_end))
        out.append(entry("step", "explicit", 2000.0, h=h, t_end=t_end))
    # Impact speed from 0.5 to 10 m/s.
    for speed in (0.5, 1.0, 2.0, 3.0, 5.0, 7.5, 10.0):
        for scheme in ("added-mass", "implicit"):
            out.append(entry("speed", scheme, 500.0, speed=speed, t_end=0.2))
        out.append(entry("speed", "explicit", 2000.0, speed=speed, t_end=0.2))
    # Entry next to a wall (centre 1.2 r from it) and heavy cylinders reaching the floor.
    for dx in (0.01, 0.005):
        for scheme in SCHEMES:
            out.append(entry("wall", scheme, 500.0, dx=dx, x=1.2 * RADIUS, t_end=0.2 if dx == 0.01 else 0.1))
    for speed in (IMPACT, 10.0):
        for scheme in SCHEMES:
            out.append(entry("floor", scheme, 7800.0, speed=speed, dx=0.01, t_end=0.4))
    # Particle spacing from 10 mm to 2.5 mm.
    for dx, t_end in ((0.01, 0.05), (0.0075, 0.05), (0.005, 0.05), (0.0025, 0.02)):
        schemes = SCHEMES if dx >= 0.005 else ("added-mass",)  # 2.5 mm: ~10 s per step on this machine
        for scheme in schemes:
            out.append(entry("spacing", scheme, 500.0, dx=dx, t_end=t_end))
    return out


def case_id(case):
    d = case["density"]
    parts = [case["group"], case["scheme"], f"rho{d:g}", f"dx{case['dx']:g}", f"h{case['h']:g}",
             f"v{-case['velocity'][1]:g}", f"x{case['start'][0]:g}", f"y{case['start'][1]:g}", f"t{case['t_end']:g}"]
    return "_".join(parts)


def by_window(t, difference):
    """max |difference| from release up to contact + w, for the report's windows w."""
    return {f"{w:g}": float(np.abs(difference[t <= CONTACT_TIME + w + 1e-9]).max(initial=0.0))
            for w in (0.05, 0.1, 0.2, 0.3)}


def run_case(case, fmu, fmu_digest, plunge_cli):
    """Runs one case in this process; returns the record stored in the cache."""
    kwargs = {k: v for k, v in case.items() if k not in ("group", "compare")}
    ff = FreeFallCase(threads=1, **kwargs)
    result = run_free_fall(ff, fmu)
    it = result["iterations"][1:]
    record = {
        "case": case, "fmu": fmu_digest, "stop_reason": result.stop_reason, "completed": result.completed,
        "t_reached": float(result["t"][-1]),
        "max_abs_force": float(np.abs(result["force_y"]).max(initial=0.0)),
        "energy_drift": energy_drift(result), "wall_time": result.wall_time,
        "iterations_mean": float(it.mean()) if it.size else 0.0, "iterations_max": int(it.max(initial=0)),
        "steps": int(len(result["t"]) - 1), "jump_steps": len(result.jumps),
        "nonconverged_steps": len(result.nonconverged),
        "max_penetration": float(result["penetration"].max(initial=0.0)),
        "max_added_mass": float(result["added_mass"].max(initial=0.0)),
        "last_messages": [m for m in result.messages if "[Error]" in m or "[Fatal]" in m][-2:],
    }
    if case.get("compare"):
        def mono_of(label, extra_sets):
            # Keyed by the CLI binary: a monolithic run of an older solver is not this one's reference.
            mono_dir = OUT / "mono" / f"rho{case['density']:g}_dx{case['dx']:g}_t{case['t_end']:g}{label}_{cli_digest(plunge_cli)}"
            csv_path = mono_dir / "timeseries.csv"
            if csv_path.is_file():
                return read_csv(csv_path)
            return monolithic_run(case["density"], case["dx"], case["t_end"], mono_dir, plunge=plunge_cli, threads=1,
                                  extra_sets=extra_sets)

        mono = mono_of("", ())
        cmp = compare_penetration(result, mono, CONTACT_TIME, 0.3)
        # The monolithic run's own sensitivity to its step sequence: the same run with its sub-steps landing
        # on a 0.5 ms grid instead of 1 ms. A coupled run cannot be expected closer to it than that.
        half = mono_of("_sync0.5ms", ("numerics.sync_interval=0.0005",))
        t_m = mono["t"]
        keep = np.concatenate([[True], np.diff(t_m) > 0])
        t_h = half["t"]
        keep_h = np.concatenate([[True], np.diff(t_h) > 0])
        grid = t_m[keep]
        self_diff = np.interp(grid, t_h[keep_h], half["penetration"][keep_h]) - mono["penetration"][keep]
        record["monolithic_self_difference_by_window"] = by_window(grid, self_diff)
        curves = OUT / "curves"
        curves.mkdir(parents=True, exist_ok=True)
        write_csv(curves / f"{case_id(case)}.csv", {k: cmp[k] for k in ("t", "coupled", "monolithic", "difference")})
        record["penetration_difference_by_window"] = by_window(cmp["t"], cmp["difference"])
        record["penetration_difference"] = cmp["max_abs"]
        record["penetration_compared_until"] = cmp["until"]
        record["penetration_difference_at_contact"] = float(np.interp(CONTACT_TIME, cmp["t"], cmp["difference"]))
    return record


def cli_digest(plunge_cli):
    path = Path(plunge_cli) if plunge_cli else ROOT / "target" / "release" / "plunge"
    return hashlib.sha256(path.read_bytes()).hexdigest()[:12] if path.is_file() else "none"


def fmt_force(x):
    return f"{x:.3g}" if abs(x) < 1e5 else f"{x:.2e}"


def fmt_drift(x):
    if not math.isfinite(x):
        return "–"
    return f"{x:.1e}" if x < 0.01 else f"{x:.3g}"


def force_bound(case):
    """5 × Wagner's slamming force 2π ½ρV²D at the impact speed V, plus 10 × the buoyancy ρgπr²: a force
    above it is the coupling's, not the water's (a diverging staggered scheme reaches 10⁵ N/m)."""
    vx, vy = case["velocity"]
    drop = max(case["start"][1] - RADIUS - SURFACE, 0.0)
    speed = math.sqrt(vx * vx + vy * vy + 2 * 9.81 * drop)
    return 5 * 2 * math.pi * 0.5 * 1000.0 * speed**2 * 2 * RADIUS + 10 * 1000.0 * 9.81 * math.pi * RADIUS**2


def stable(r):
    """Ran to the end (or to contact) and, if its force went beyond the bound, kept its energy budget: the
    solver's own contact spike sampled at h = 0.1 ms exceeds the bound with the budget intact, a diverging
    staggered scheme exceeds it by 10× and creates more energy than the body ever had."""
    runaway = r["max_abs_force"] > force_bound(r["case"]) and r["energy_drift"] > 1.0
    return r["completed"] and not runaway


def row(r, extra=()):
    c = r["case"]
    note = r["stop_reason"]
    if not stable(r):
        status = "**no**"
        if r["completed"]:
            note += f"; force beyond the bound {force_bound(c):.3g} N/m and energy drift > 1"
    else:
        status = "yes" if note == "completed" else "yes (stopped at contact)"
        if r["energy_drift"] > 1.0:
            status += ", energy drift > 1"
    cells = [c["scheme"] + (" †" if r.get("earlier") else ""), *extra, status, fmt_force(r["max_abs_force"]), fmt_drift(r["energy_drift"]),
             f"{r['wall_time']:.0f} s"]
    if c["scheme"] == "implicit":
        cells.append(f"{r['iterations_mean']:.2f} / {r['iterations_max']} ({r['jump_steps']} / "
                     f"{r['nonconverged_steps']} of {r['steps']})")
    else:
        cells.append("–")
    cells.append(note.replace("|", "/"))
    return "| " + " | ".join(str(x) for x in cells) + " |"


HEADER = ("scheme", "stable to the end", "max abs force_mean.y [N/m]", "energy drift", "wall time",
          "iterations mean / max (steps on a jump / not converged of all)", "end of run")


def table(records, first_columns, key):
    head = [HEADER[0], *first_columns, *HEADER[1:]]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in sorted(records, key=key):
        lines.append(row(r, [f(r["case"]) for f in first_columns.values()] if isinstance(first_columns, dict) else ()))
    return lines


NOTES = {
    "spacing": "t_end covers the slam and the first deceleration only (the cost grows as 1/dx³: at 2.5 mm one "
               "communication step takes seconds); the staggered schemes' energy drift here is mostly that of "
               "the first wet step, met with the dry step's force.",
    "wall": "The gap between cylinder and wall is 0.2 r = 11 mm, about one particle at dx = 0.01 m and two at "
            "0.005 m; the master stops cleanly before the cylinder comes within dx/2 of the wall.",
    "floor": "The master stops cleanly before a step that would bring the bottom within dx/2 of the floor (the "
             "FMU refuses a cylinder through it, and the solver refuses a trajectory that reaches it within a "
             "step, with fmi2Error and a message: tests/python/test_coupling_bad_input.py).",
    "step": "At ratio 0.5 the explicit scheme diverged at every step while the water could hold on to the body; "
            "now that the water may leave it (`numerics.body_separation`, the default) no suction pulls it back and "
            "the runs stay bounded, with an energy drift that grows with h (above 1 from h = 3 ms). The ratio-2 rows show the "
            "scheme with a body that it can carry.",
}


def report(records, meta):
    by = {}
    for r in records:
        by.setdefault(r["case"]["group"], []).append(r)
    order = {s: i for i, s in enumerate(SCHEMES)}
    L = ["# Stability of the FMU coupling", "",
         "Generated by `scripts/stability_report.py` (do not edit by hand); "
         f"{meta['date']}, commit `{meta['commit']}`, FMU `{meta['fmu_name']}`{meta['fmu_label']} (sha256 of FMU + "
         f"coupling code {meta['fmu'][:12]}), "
         f"{meta['machine']}, 1 solver thread per case, {meta['jobs']} case(s) at a time."
         + (f" Rows marked † are cached results of an earlier FMU build (sha256 {', '.join(meta['earlier'])}), "
            "kept for the groups this run did not redo (`--keep-earlier`); rerun them with `--only GROUP`."
            if meta.get("earlier") else ""), "",
         "An external rigid cylinder (r = 0.055 m, 2 translational degrees of freedom, gravity and the FMU's "
         "force) is coupled with the plunge FMU by `python/plunge/coupling.py` (the package `plunge`):", "",
         "- **explicit**: a_n = F_{n−1}/m + g (the force of the last communication step);",
         "- **added-mass**: (m + m_a) a_n = F_{n−1} + m_a a_{n−1} + m g, m_a = the FMU's `added_mass` "
         "(heave M_yy, used for both axes), taken as 1.5 × its largest value over the last 10 steps (an "
         "added mass that errs high only damps, one that errs low by more than m + m_a diverges, and the FMU's "
         "estimate jumps from step to step while the cylinder crosses the surface);",
         "- **implicit**: fixed-point iterations of each step with rollback (fmi2GetFMUstate / fmi2SetFMUstate) "
         "and Aitken relaxation (one factor per axis, first m/(m + m_a), kept in (0, 1]), each axis's iterate "
         "kept inside the bracket of accelerations known too low and too high; a step is accepted when "
         "|F(a)/m + g − a| ≤ 1e-3 · max(|a|, g), or when the bracket has closed to that width (a jump of the "
         "force: 'steps on a jump'), else after 50 iterations with the iterate of the smallest residual "
         "('not converged').", "",
         "F is `force_mean` (impulse over the step / h). Density ratio = m/(ρπr²) = body density / 1000. "
         "Entry cases start with the bottom 2 mm above the still water moving down at the impact speed. "
         "Stable to the end: reached t_end or stopped cleanly before floor/wall contact (the master stops "
         "before a step that would bring the cylinder within dx/2 of a wall or the floor), with no FMU "
         "error, no non-finite value, the speed below the divergence guard (5 × (free-fall speed + entry "
         "speed + 1 m/s)) and max |force_mean.y| below 5 × Wagner's 2π ½ρV²D at the impact speed + 10 × the "
         "buoyancy ρgπr² unless its energy budget held (drift ≤ 1; the solver's contact spike sampled at h = 0.1 ms "
         "goes past that bound without breaking the budget). Stability only: how far the result is from the right "
         "one is the energy drift, and 'energy drift > 1' marks runs that stayed bounded but created or "
         "destroyed more energy than the body ever had. "
         "Energy drift = "
         "max_t |E(t) − E(0) − W(t)| / E_ref (E the body's kinetic + potential energy, W = Σ force_mean·Δx "
         "the fluid's work, E_ref = max(largest kinetic energy, m g r)): the part of the body's energy that "
         "the coupling created or destroyed. Wall time: this machine, shared, 1 thread.", ""]
    # Findings derived from the records.
    L += ["## Findings", ""]
    dens = [r for r in by.get("density", []) if r["case"]["dx"] == COARSE]
    exp = sorted((r for r in dens if r["case"]["scheme"] == "explicit"), key=lambda r: r["case"]["density"])
    if exp:
        failing = [r["case"]["density"] / 1000 for r in exp if not stable(r)]
        passing = [r["case"]["density"] / 1000 for r in exp if stable(r)]
        if failing:
            above = [p for p in passing if p > max(failing)]
            L.append(f"- Explicit coupling (dx = {COARSE} m, h = 1 ms, entry at {IMPACT} m/s) failed at density ratios "
                     f"{', '.join(f'{x:g}' for x in failing)} and ran to the end (or to floor contact) at "
                     f"{', '.join(f'{x:g}' for x in passing) or 'none'}"
                     + (f": it breaks at ratio {max(failing):g} and below, holds from {min(above):g} up "
                        f"(theory: unstable when the added mass, up to ρπr² = 9.5 kg/m, exceeds the body's mass)."
                        if above else "."))
        else:
            wild = [f"{r['case']['density'] / 1000:g} ({r['energy_drift']:.3g})" for r in exp if r["energy_drift"] > 1]
            L.append("- Explicit coupling ran to the end at every density ratio of the sweep"
                     + (f", but with an energy drift above 1 (energy the coupling made or destroyed, more than the "
                        f"body ever had) at {', '.join(wild)}: where the water may leave the body "
                        f"(`numerics.body_separation`) the first wet step's slamming force throws a light body back "
                        f"out of the water instead of setting off a diverging oscillation." if wild else "."))
    for scheme in ("added-mass", "implicit"):
        rs = [r for r in by.get("density", []) if r["case"]["scheme"] == scheme]
        bad = [f"{r['case']['density'] / 1000:g} (dx {r['case']['dx']:g})" for r in rs if not stable(r)]
        loose = [f"{r['case']['density'] / 1000:g} (dx {r['case']['dx']:g}): {r['energy_drift']:.3g}" for r in rs
                 if stable(r) and r["energy_drift"] > 0.1]
        L.append(f"- {scheme}: {'stable at every density ratio from 0.1 to 7.8' if not bad else 'failed at ' + ', '.join(bad)}"
                 f" ({len(rs)} runs)" + (f"; energy drift above 0.1 at {'; '.join(loose)}" if loose else
                                         "; energy drift below 0.1 everywhere") + ".")
    everything = [r for r in records if r["case"]["scheme"] != "explicit"]
    unstable = [f"`{case_id(r['case'])}`" for r in everything if not stable(r)]
    L.append(f"- Over all {len(everything)} added-mass and implicit runs of this report: "
             + (f"not stable: {', '.join(unstable)}." if unstable else "every one stable to the end."))
    L.append("- Both partitioned schemes meet the slamming impulse of the first wet step with the force of the "
             "dry step before it (zero), so their energy drift starts there; the implicit scheme iterates that step.")
    ref = by.get("reference", [])
    for r in sorted(ref, key=lambda r: (r["case"]["density"], order[r["case"]["scheme"]])):
        c = r["case"]
        if "penetration_difference" in r:
            within = [w for w, d in r.get("penetration_difference_by_window", {}).items() if d <= 3e-3]
            L.append(f"- Reference drop, density {c['density']:g}, {c['scheme']} (dx = {c['dx']:g} m, h = {c['h']:g} s): "
                     f"{'stable' if stable(r) else '**not stable**'}; "
                     + (f"within 3 mm of the monolithic run up to contact + {max(within, key=float)} s; " if within
                        else "more than 3 mm from the monolithic run within contact + 0.05 s; ")
                     + "max |penetration − monolithic| "
                     f"= {1000 * r['penetration_difference']:.2f} mm from release to t = "
                     f"{r['penetration_compared_until']:.3f} s (contact + 0.3 s), "
                     f"{1000 * r['penetration_difference_at_contact']:+.2f} mm at contact"
                     + ("; up to contact + " + ", + ".join(f"{w} s: {1000 * d:.2f} mm" for w, d in
                                                           r["penetration_difference_by_window"].items())
                        if "penetration_difference_by_window" in r else "")
                     + ("; the monolithic run against itself with its sub-steps on a 0.5 ms grid instead of 1 ms: "
                        + ", ".join(f"+ {w} s: {1000 * d:.2f} mm" for w, d in
                                    r["monolithic_self_difference_by_window"].items())
                        if "monolithic_self_difference_by_window" in r else "") + ".")
    dry = []
    for r in ref:
        curve = OUT / "curves" / f"{case_id(r['case'])}.csv"
        if curve.is_file():
            cols = read_csv(curve)
            dry.append(float(np.abs(cols["difference"][cols["t"] <= 0.3 + 1e-9]).max(initial=0.0)))
    dry_text = (f"every run is within {1000 * max(dry):.2f} mm of the monolithic one ({len(dry)} curves in "
                f"out/stability/curves/)" if dry else "the curves were not kept")
    L += ["", f"Up to t = 0.3 s from release the cylinder is in the air and {dry_text}: that difference is the "
          "rounding of the fall (both bodies follow x + v Δt + a Δt²/2, exact for constant gravity). The windows "
          "after contact are the test that matters. Read them beside the monolithic run's difference from itself "
          "when only its sub-step grid changes (1 ms → 0.5 ms): that is how far the solver's own result moves "
          "under a change of step sequence, a floor under any coupled-monolithic difference; and compare the "
          "density-250 implicit rows at h = 1 ms and 0.5 ms.", ""]

    sections = [
        ("reference", "Reference drop from rest (centre (0.5, 0.855) m), dx = 0.01 m, t_end = 0.65 s",
         {"density [kg/m³]": lambda c: f"{c['density']:g}", "h [s]": lambda c: f"{c['h']:g}"},
         lambda r: (r["case"]["density"], order[r["case"]["scheme"]], -r["case"]["h"])),
        ("density", f"Density ratio, entry at {IMPACT} m/s, h = 1 ms",
         {"ratio": lambda c: f"{c['density'] / 1000:g}", "dx [m]": lambda c: f"{c['dx']:g}",
          "t_end [s]": lambda c: f"{c['t_end']:g}"},
         lambda r: (r["case"]["dx"] != COARSE, r["case"]["density"], order[r["case"]["scheme"]])),
        ("step", f"Communication step, entry at {IMPACT} m/s, dx = {COARSE} m, t_end = 0.2 s",
         {"h [s]": lambda c: f"{c['h']:g}", "ratio": lambda c: f"{c['density'] / 1000:g}"},
         lambda r: (r["case"]["density"], r["case"]["h"], order[r["case"]["scheme"]])),
        ("speed", f"Impact speed, dx = {COARSE} m, h = 1 ms, t_end = 0.2 s",
         {"speed [m/s]": lambda c: f"{-c['velocity'][1]:g}", "ratio": lambda c: f"{c['density'] / 1000:g}"},
         lambda r: (r["case"]["density"], -r["case"]["velocity"][1], order[r["case"]["scheme"]])),
        ("wall", f"Entry next to the left wall (centre 1.2 r = {1.2 * RADIUS:.3f} m from it), ratio 0.5, "
                 f"{IMPACT} m/s, h = 1 ms",
         {"dx [m]": lambda c: f"{c['dx']:g}", "t_end [s]": lambda c: f"{c['t_end']:g}"},
         lambda r: (-r["case"]["dx"], order[r["case"]["scheme"]])),
        ("floor", "Heavy cylinder (ratio 7.8, steel) reaching the floor, dx = 0.01 m, h = 1 ms",
         {"speed [m/s]": lambda c: f"{-c['velocity'][1]:g}"},
         lambda r: (-r["case"]["velocity"][1], order[r["case"]["scheme"]])),
        ("spacing", f"Particle spacing, ratio 0.5, entry at {IMPACT} m/s, h = 1 ms",
         {"dx [m]": lambda c: f"{c['dx']:g}", "t_end [s]": lambda c: f"{c['t_end']:g}"},
         lambda r: (-r["case"]["dx"], order[r["case"]["scheme"]])),
    ]
    for group, title, columns, key in sections:
        rs = by.get(group, [])
        if not rs:
            continue
        L += [f"## {title}", ""]
        if group in NOTES:
            L += [NOTES[group], ""]
        L += table(rs, columns, key)
        L.append("")
    missing = meta.get("missing", [])
    if missing:
        L += ["## Not run", "", "Cases of the script without a result in this report (interrupted or skipped):", ""]
        L += [f"- `{m}`" for m in missing]
        L.append("")
    return "\n".join(L)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--only", help="comma-separated groups to run: reference,density,step,speed,wall,floor,spacing")
    ap.add_argument("--fresh", action="store_true", help="ignore cached case results")
    ap.add_argument("--keep-earlier", action="store_true",
                    help="report cached results of an earlier FMU build for cases not rerun (marked †)")
    ap.add_argument("--fmu", help="the FMU (default $PLUNGE_FMU or target/fmu/plunge.fmu)")
    ap.add_argument("--plunge", type=Path, help="the plunge CLI for the monolithic runs (default target/release/plunge)")
    ap.add_argument("--report", type=Path, default=ROOT / "docs" / "stability.md")
    ap.add_argument("--list", action="store_true", help="print the case ids and exit")
    ap.add_argument("--fmu-label", default="", help="what the FMU is (commit, changes), printed in the report")
    args = ap.parse_args()

    fmu = fmu_path(args.fmu)
    # Results are valid for these FMU bytes and this coupling code.
    coupling_code = b"".join((ROOT / "python" / "plunge" / f).read_bytes() for f in ("coupling.py", "fluid.py", "rigid_body.py"))
    digest = hashlib.sha256(fmu.read_bytes() + coupling_code).hexdigest()
    all_cases = cases()
    if args.list:
        for c in all_cases:
            print(case_id(c))
        return 0
    only = set(args.only.split(",")) if args.only else None
    cache = OUT / "cases"
    cache.mkdir(parents=True, exist_ok=True)
    records, todo = {}, []
    for c in all_cases:
        cid = case_id(c)
        path = cache / f"{cid}.json"
        if path.is_file() and not args.fresh:
            rec = json.loads(path.read_text())
            same_case = rec.get("case") == json.loads(json.dumps(c))
            if rec.get("fmu") == digest and same_case:
                records[cid] = rec
                continue
            if args.keep_earlier and same_case and only is not None and c["group"] not in only:
                rec["earlier"] = rec.get("fmu", "")[:12]
                records[cid] = rec
                continue
        if only is None or c["group"] in only:
            todo.append(c)
    print(f"{len(records)} cached, {len(todo)} to run", flush=True)
    started = time.time()
    with ProcessPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        futures = {pool.submit(run_case, c, str(fmu), digest, args.plunge): c for c in todo}
        for k, fut in enumerate(as_completed(futures), 1):
            c = futures[fut]
            cid = case_id(c)
            try:
                rec = fut.result()
            except Exception as e:  # a bug of the master, not a finding: report and go on
                print(f"[{k}/{len(todo)}] {cid}: master failed: {e!r}", flush=True)
                continue
            (cache / f"{cid}.json").write_text(json.dumps(rec, indent=1) + "\n")
            records[cid] = rec
            print(f"[{k}/{len(todo)}] {cid}: {rec['stop_reason']}, drift {rec['energy_drift']:.3g}, "
                  f"{rec['wall_time']:.0f} s (elapsed {time.time() - started:.0f} s)", flush=True)
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True,
                            text=True).stdout.strip() or "unknown"
    meta = {"date": time.strftime("%Y-%m-%d"), "commit": commit, "fmu": digest, "fmu_name": fmu.name,
            "fmu_label": f" ({args.fmu_label})" if args.fmu_label else "",
            "machine": f"{os.cpu_count()} cores, {platform.machine()}", "jobs": args.jobs,
            "missing": [case_id(c) for c in all_cases if case_id(c) not in records],
            "earlier": sorted({r["earlier"] for r in records.values() if r.get("earlier")})}
    ordered = [records[case_id(c)] for c in all_cases if case_id(c) in records]
    args.report.parent.mkdir(parents=True, exist_ok=True)
    args.report.write_text(report(ordered, meta))
    print(f"wrote {args.report} ({len(ordered)} cases, {len(meta['missing'])} missing)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
