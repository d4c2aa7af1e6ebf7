#!/usr/bin/env python3
"""Free fall of the reference cylinder, the body written here and the fluid in the plunge FMU.

The body (2 translational degrees of freedom, gravity, the FMU's force) is released from rest with its
centre at (0.5, 0.855) m, so it reaches the water at about 3.13 m/s after 0.319 s, as in the reference
problem. Three coupling schemes (the package `plunge`, python/plunge/coupling.py): explicit, added-mass, implicit. The run is
compared with the solver's own monolithic free-fall (`plunge run scenes/seed_rho500.toml` with the same
density and dx), penetration against time from release.

    .venv/bin/python examples/python/free_fall.py --scheme implicit
    .venv/bin/python examples/python/free_fall.py --scheme explicit --density 250 --dx 0.02

Writes OUT/free_fall.csv (one row per communication point), OUT/free_fall.png (with matplotlib) and
OUT/summary.json; OUT defaults to out/examples/free_fall_<scheme>_rho<density>_dx<dx>.
"""

import argparse
import json
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "python"))  # the package from the checkout (or an installed wheel)
from plunge import (  # noqa: E402
    SCHEMES, FreeFallCase, compare_penetration, energy_drift, fmu_path, monolithic_run, pyplot, run_free_fall,
    write_csv,
)

CONTACT_TIME = 0.319  # s from release: the bottom falls 0.5 m in free fall


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scheme", choices=SCHEMES, default="implicit")
    ap.add_argument("--density", type=float, default=500.0, help="body density, kg/m³ (default 500)")
    ap.add_argument("--dx", type=float, default=0.01, help="particle spacing, m (default 0.01)")
    ap.add_argument("--step", type=float, default=0.001, help="communication step, s (default 0.001)")
    ap.add_argument("--t-end", type=float, default=0.65, help="end time from release, s (default 0.65)")
    ap.add_argument("--rtol", type=float, default=1e-3, help="implicit: relative residual tolerance (1e-3)")
    ap.add_argument("--max-iterations", type=int, default=50, help="implicit: iterations per step (50)")
    ap.add_argument("--threads", type=int, default=0, help="solver threads (0 = all)")
    ap.add_argument("--window", type=float, default=0.3,
                    help="compare penetration with the monolithic run up to contact + WINDOW s (0.3)")
    ap.add_argument("--no-compare", action="store_true", help="skip the monolithic run")
    ap.add_argument("--fmu", help="the FMU (default $PLUNGE_FMU or target/fmu/plunge.fmu)")
    ap.add_argument("--out", type=Path)
    args = ap.parse_args(argv)

    out = args.out or ROOT / "out" / "examples" / f"free_fall_{args.scheme}_rho{args.density:g}_dx{args.dx:g}"
    out.mkdir(parents=True, exist_ok=True)
    case = FreeFallCase(scheme=args.scheme, density=args.density, dx=args.dx, h=args.step, t_end=args.t_end,
                        threads=args.threads, rtol=args.rtol, max_iterations=args.max_iterations)

    def progress(n, total):
        if n % 50 == 0 or n == total:
            print(f"\r  step {n}/{total}", end="", flush=True)

    print(f"free fall, scheme {args.scheme}, density {args.density:g} kg/m³ (ratio {args.density / 1000:g}), "
          f"dx = {args.dx:g} m, h = {args.step:g} s, t_end = {args.t_end:g} s")
    result = run_free_fall(case, fmu_path(args.fmu), progress=progress)
    print()
    write_csv(out / "free_fall.csv", result.columns,
              f"plunge free fall, scheme {args.scheme}, density {args.density:g} kg/m3, dx {args.dx:g} m, "
              f"h {args.step:g} s; force_* = force_mean (impulse / h); energy_drift = E - E0 - W_fluid\n"
              f"stop: {result.stop_reason}")
    it = result["iterations"][1:]
    summary = {
        "scheme": args.scheme, "density": args.density, "density_ratio": args.density / 1000.0, "dx": args.dx,
        "step": args.step, "t_end": args.t_end, "stop_reason": result.stop_reason,
        "completed": result.completed, "wall_time_s": round(result.wall_time, 2),
        "fmu_steps": result.fmu_steps, "max_abs_force_y": float(np.abs(result["force_y"]).max()),
        "energy_drift": energy_drift(result),
        "iterations_mean": float(it.mean()) if it.size else 0.0, "iterations_max": int(it.max(initial=0)),
        "final_penetration": float(result["penetration"][-1]),
    }
    comparison = None
    if not args.no_compare:
        print("  monolithic run (plunge run, body motion free) ...", flush=True)
        mono = monolithic_run(args.density, args.dx, args.t_end, out / "monolithic", threads=args.threads)
        comparison = compare_penetration(result, mono, CONTACT_TIME, args.window)
        summary["penetration_difference_max_m"] = comparison["max_abs"]
        summary["penetration_compared_until_s"] = comparison["until"]
        write_csv(out / "penetration_comparison.csv",
                  {k: comparison[k] for k in ("t", "coupled", "monolithic", "difference")})
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    for k, v in summary.items():
        print(f"  {k}: {v}")
    plot(result, comparison, out / "free_fall.png")
    print(f"wrote {out}")
    return 0 if result.completed else 1


def plot(result, comparison, path):
    plt = pyplot()
    if plt is None:
        print("  (matplotlib not installed: no PNG)")
        return
    c = result.case
    fig, ax = plt.subplots(3, 1, figsize=(8, 10), sharex=True)
    t = result["t"]
    ax[0].plot(t, result["penetration"], label=f"coupled ({c.scheme})")
    if comparison is not None:
        ax[0].plot(comparison["t"], comparison["monolithic"], "--", label="monolithic (plunge run)")
        ax0b = ax[0].twinx()
        ax0b.plot(comparison["t"], 1000 * comparison["difference"], ":", color="gray")
        ax0b.set_ylabel("coupled − monolithic [mm]", color="gray")
    ax[0].set_ylabel("penetration [m]")
    ax[0].legend(loc="upper left")
    ax[0].set_title(f"free fall, density {c.density:g} kg/m³, dx = {c.dx:g} m, h = {c.h:g} s: {result.stop_reason}",
                    fontsize=9)
    ax[1].plot(t, result["force_y"], label="force_mean.y (used)")
    ax[1].plot(t, result["force_end_y"], alpha=0.5, label="force.y (step end)")
    ax[1].set_ylabel("fluid force [N/m]")
    ax[1].legend()
    ax[2].plot(t, result["energy_drift"], label="energy drift E − E₀ − W_fluid [J/m]")
    if c.scheme == "implicit":
        ax2b = ax[2].twinx()
        ax2b.step(t, result["iterations"], where="post", color="C1", alpha=0.6)
        ax2b.set_ylabel("iterations per step", color="C1")
    ax[2].set_ylabel("[J/m]")
    ax[2].set_xlabel("t from release [s]")
    ax[2].legend(loc="upper left")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    sys.exit(main())
