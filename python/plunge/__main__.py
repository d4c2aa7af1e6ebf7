"""`python -m plunge drop ...` (a coupled free fall: timeseries.csv, drop.png, summary.json) and
`python -m plunge sweep ...` (a table of drops on Dask); `python -m plunge fmu-path` prints the FMU."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from .coupling import SCHEMES


def _number_or_text(text: str):
    """A float if the text is one, else the text."""
    try:
        return float(text)
    except ValueError:
        return text


def _list(text: str) -> list:
    """A comma-separated list of numbers or words."""
    return [_number_or_text(t) for t in text.split(",") if t]


def drop_command(args) -> int:
    """Runs one drop and writes OUT/timeseries.csv, OUT/drop.png and OUT/summary.json."""
    from .drop import drop, drop_summary, plot_drop
    from .tables import write_csv

    out = args.out or Path("out") / f"drop_rho{args.density:g}_dx{args.dx:g}"
    out.mkdir(parents=True, exist_ok=True)
    extra = dict(_setting(s) for s in args.set)
    result = drop(density=args.density, dx=args.dx, drop_height=args.drop_height, t_end=args.t_end,
                  scheme=args.scheme, h=args.step, threads=args.threads, fmu=args.fmu, **extra)
    write_csv(out / "timeseries.csv", result.columns,
              f"plunge drop, scheme {args.scheme}, density {args.density:g} kg/m3, dx {args.dx:g} m, "
              f"h {args.step:g} s; force_* = force_mean (impulse / h)\nstop: {result.stop_reason}")
    summary = drop_summary(result)
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    if not plot_drop(result, out / "drop.png"):
        print("(matplotlib not installed: no PNG)", file=sys.stderr)
    print(f"{result.stop_reason}: {summary['fmu_steps']} FMU steps in {summary['wall_time_s']:.1f} s, "
          f"max |force_y| {summary['max_abs_force_y']:.1f} N/m, penetration {summary['final_penetration']:.4f} m; "
          f"wrote {out}")
    return 0 if result.completed else 1


def _setting(text: str):
    """KEY=VALUE as (key, number or text)."""
    key, sep, value = text.partition("=")
    if not sep:
        raise SystemExit(f"--set {text}: KEY=VALUE expected")
    return key, _number_or_text(value)


def sweep_command(args) -> int:
    """Runs the grid of the options' values (comma-separated lists) as a sweep."""
    from .sweep import SweepError, grid, sweep

    axes = {"density": args.density, "drop_height": args.drop_height, "dx": args.dx, "scheme": args.scheme,
            "t_end": args.t_end, "h": args.step}
    for text in args.set:
        key, _, values = text.partition("=")
        axes[key] = _list(values)
    cases = grid(**{k: v for k, v in axes.items() if v is not None})
    scheduler = "serial" if args.serial else args.scheduler
    try:
        table = sweep(cases, out=args.out, scheduler=scheduler, workers=args.workers, fmu=args.fmu)
    except SweepError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    print(f"wrote {args.out}/table.csv, table.parquet, summary.png ({len(table)} cases)")
    return 0 if bool(table["completed"].all()) else 1


def main(argv=None) -> int:
    """The command line: `drop`, `sweep` or `fmu-path`."""
    ap = argparse.ArgumentParser(prog="python -m plunge", description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="command", required=True)
    d = sub.add_parser("drop", help="a coupled free fall of the cylinder into the basin")
    d.add_argument("--density", type=float, default=500.0, help="body density, kg/m³ (500)")
    d.add_argument("--dx", type=float, default=0.01, help="particle spacing, m (0.01)")
    d.add_argument("--drop-height", type=float, default=0.5, help="bottom above the still water at release, m (0.5)")
    d.add_argument("--t-end", type=float, default=0.65, help="end time from release, s (0.65)")
    d.add_argument("--scheme", choices=SCHEMES, default="implicit")
    d.add_argument("--step", type=float, default=0.001, help="communication step, s (0.001)")
    d.add_argument("--threads", type=int, default=0, help="solver threads (0 = all)")
    d.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="an FMU parameter (repeatable)")
    d.add_argument("--fmu", help="the FMU (default: the one the package carries)")
    d.add_argument("--out", type=Path, help="output folder (out/drop_rho<density>_dx<dx>)")
    d.set_defaults(run=drop_command)
    s = sub.add_parser("sweep", help="every combination of the values given, as Dask tasks")
    s.add_argument("--density", type=_list, default=[500.0], help="comma-separated, kg/m³")
    s.add_argument("--drop-height", type=_list, default=[0.5], help="comma-separated, m")
    s.add_argument("--dx", type=_list, default=[0.02], help="comma-separated, m")
    s.add_argument("--scheme", type=_list, default=["implicit"], help="comma-separated")
    s.add_argument("--t-end", type=_list, default=[0.5], help="comma-separated, s")
    s.add_argument("--step", type=_list, default=[0.001], help="communication step, comma-separated, s")
    s.add_argument("--set", action="append", default=[], metavar="KEY=V1,V2", help="an FMU parameter axis")
    s.add_argument("--scheduler", help="a Dask scheduler address, e.g. tcp://host:8786 (default: a LocalCluster)")
    s.add_argument("--workers", type=int, default=2, help="LocalCluster worker processes (2)")
    s.add_argument("--serial", action="store_true", help="run the cases here, one after another, without Dask")
    s.add_argument("--fmu", help="the FMU as the workers see it (default: each worker's own)")
    s.add_argument("--out", type=Path, default=Path("out/sweep"))
    s.set_defaults(run=sweep_command)
    f = sub.add_parser("fmu-path", help="print the path of the FMU the package uses")
    f.set_defaults(run=lambda args: print(__import__("plunge").fmu_path()) or 0)
    args = ap.parse_args(argv)
    return args.run(args)


if __name__ == "__main__":
    sys.exit(main())
