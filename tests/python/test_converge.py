"""`plunge converge` and `plunge.converge`: the study's report, a run folder reused, spacings refused.

Coarse and short (the still tank to 0.05 s at dx 20 / 10 / 5 mm): what is checked is the report's
content and the program's behaviour, not the solver's accuracy (docs/validation.md)."""
import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "python"))
import plunge  # noqa: E402

CLI = ROOT / "target" / "release" / "plunge"
SCENE = ROOT / "scenes" / "still_tank.toml"
SHORT = ["run.t_end=0.05", "run.output_interval=0.01"]

pytestmark = pytest.mark.skipif(not CLI.is_file(), reason="needs target/release/plunge")


def test_a_study_reports_every_quantity_with_its_verdict(tmp_path):
    report = plunge.converge(SCENE, [0.02, 0.01, 0.005], sets=SHORT, out=tmp_path, plunge=CLI, quiet=True)
    assert [r["dx"] for r in report["runs"]] == [0.005, 0.01, 0.02]
    names = {q["name"]: q for q in report["quantities"]}
    assert {"wall_left_force_peak", "wall_right_force_settled", "runup_right_peak"} <= set(names)
    for q in report["quantities"]:
        assert q["dx"] == [0.005, 0.01, 0.02] and len(q["values"]) == 3
        assert q["convergence"] in ("monotone", "oscillatory", "divergent")
        assert q["difference_fine"] == pytest.approx(q["values"][0] - q["values"][1], abs=1e-12)
        if q["convergence"] == "monotone" and q["order"] is not None:
            # The extrapolated value lies beyond the finest, on the far side from the second.
            assert (q["extrapolated"] - q["values"][0]) * (q["values"][0] - q["values"][1]) >= 0
            assert q["gci_fine"] >= 0
        else:
            assert q["gci_fine"] is None and q["extrapolated"] is None
    # The still tank's settled load tends to ρgd²/2 = 441.45 N/m.
    settled = names["wall_right_force_settled"]
    assert abs(settled["values"][0] - 441.45) < abs(settled["values"][2] - 441.45)
    assert (tmp_path / "convergence.md").read_text().count("\n") > 8
    assert (tmp_path / "quantity_wall_right_force_settled.png").stat().st_size > 1000
    assert (tmp_path / "series_wall_right_force.png").stat().st_size > 1000


def test_given_run_folders_are_not_run_again(tmp_path):
    first = tmp_path / "first"
    plunge.converge(SCENE, [0.02, 0.01, 0.005], sets=SHORT, out=first, plunge=CLI, quiet=True)
    given = [first / "dx_20mm", first / "dx_10mm"]
    stamps = [(g / "timeseries.csv").stat().st_mtime_ns for g in given]
    second = tmp_path / "second"
    report = plunge.converge(SCENE, [0.005], runs=given, sets=SHORT, out=second, plunge=CLI, quiet=True)
    assert [(g / "timeseries.csv").stat().st_mtime_ns for g in given] == stamps
    assert sorted(p.name for p in second.iterdir() if p.is_dir()) == ["dx_5mm"]
    again = json.loads((first / "convergence.json").read_text())
    # The same runs give the same estimates, bit for bit.
    assert report["quantities"] == again["quantities"]


def test_a_spacing_that_does_not_divide_the_basin_is_refused_with_the_ones_that_do(tmp_path):
    with pytest.raises(plunge.ConvergeError, match=r"does not divide basin.width = 1 m.*12.5, 10, 6.25, 5"):
        plunge.converge(SCENE, [0.02, 0.0075, 0.005], sets=SHORT, out=tmp_path, plunge=CLI, quiet=True)
    assert not (tmp_path / "dx_20mm").exists()
    with pytest.raises(plunge.ConvergeError, match="needs three"):
        plunge.converge(SCENE, [0.02, 0.01], sets=SHORT, out=tmp_path, plunge=CLI, quiet=True)
    done = subprocess.run([str(CLI), "converge", str(SCENE), "--dx", "0.02,0.01,0.005", "--set", "numerics.bogus=1",
                           "--out", str(tmp_path)], capture_output=True, text=True)
    assert done.returncode == 2 and "bogus" in done.stderr


GL_SCENE = ROOT / "scenes" / "greenhow_lin_rho500.toml"
GL_SHORT = ["run.t_end=0.03", "run.output_interval=0.001", "run.picture_times=[]", "numerics.threads=2"]


def _columns(folder):
    """timeseries.csv as float columns, read here without the program's own reader."""
    lines = (folder / "timeseries.csv").read_text().splitlines()
    names = lines[0].split(",")
    rows = [[float(v) for v in line.split(",")] for line in lines[1:]]
    return {n: [r[k] for r in rows] for k, n in enumerate(names)}


def _at(t, y, at):
    """Linear interpolation, the same arithmetic as any two-point formula y0 + (y1 − y0)(t − t0)/(t1 − t0)."""
    k = next(i for i, v in enumerate(t) if v >= at)
    k = min(max(k, 1), len(t) - 1)
    return y[k - 1] + (y[k] - y[k - 1]) * (at - t[k - 1]) / (t[k] - t[k - 1])


def _plain_scalars(folder, times):
    """The scalars the converge report names, from a plain run's outputs by the definitions of the CLI's
    help (peak after t = 0, mean over the last quarter, penetration at t after first contact)."""
    c = _columns(folder)
    t = c["t"]
    out = {}
    contact = t[0] if c["penetration"][0] >= 0 else None
    for at in times:
        out[f"penetration_at_{at:g}s"] = _at(t, c["penetration"], contact + at)
    for column in ("force_y", "wall_left_force", "wall_right_force", "runup_left", "runup_right"):
        out[f"{column}_peak"] = max(v for s, v in zip(t, c[column]) if s > 0)
    out["force_y_final"] = c["force_y"][-1]
    start = t[-1] - 0.25 * (t[-1] - t[0])
    for column in ("wall_left_force", "wall_right_force"):
        tail = [v for s, v in zip(t, c[column]) if s >= start]
        total = 0.0
        for v in tail:
            total += v
        out[f"{column}_settled"] = total / len(tail)
    return out


def _celik(h, phi):
    """Celik et al. 2008 (J. Fluids Eng. 130, 078001), eqs. 3–8, written out again for the check: the
    convergence class from R = ε21/ε32, and for a monotone series the order p (fixed point of eq. 3),
    φ_ext (eq. 5) and the fine GCI (eqs. 6–8, safety factor 1.25)."""
    (h1, f1), (h2, f2), (h3, f3) = sorted(zip(h, phi))
    e21, e32 = f2 - f1, f3 - f2
    if e32 == 0 or e21 / e32 < 0 or e21 / e32 >= 1:
        return ("oscillatory" if e32 != 0 and e21 / e32 < 0 else "divergent"), None, None, None
    r21, r32 = h2 / h1, h3 / h2
    s = 1.0 if e32 / e21 > 0 else -1.0
    p = abs(math.log(abs(e32 / e21)) / math.log(r21))
    for _ in range(500):
        p = abs((math.log(abs(e32 / e21)) + math.log((r21 ** p - s) / (r32 ** p - s))) / math.log(r21))
    extrapolated = (r21 ** p * f1 - f2) / (r21 ** p - 1)
    gci = 1.25 * abs((f1 - f2) / f1) / (r21 ** p - 1)
    return "monotone", p, extrapolated, gci


def test_the_study_values_are_plain_runs_values_and_its_verdicts_follow_from_them(tmp_path):
    """The Greenhow & Lin entry to 0.03 s at dx 20 / 10 / 5 mm: the study's runs are byte-equal to plain
    `plunge run`s, every value in convergence.json is the plain run's scalar, and each verdict, order,
    limit and GCI is reproduced from those values by the lines above."""
    spacings = [0.005, 0.01, 0.02]
    times = [0.01, 0.02]
    report = plunge.converge(GL_SCENE, spacings, sets=GL_SHORT, times=times, out=tmp_path / "study", plunge=CLI,
                             quiet=True)
    plain = {}
    for dx in spacings:
        folder = tmp_path / f"plain_{dx * 1e3:g}"
        command = [str(CLI), "run", str(GL_SCENE), "--out", str(folder), "--no-plots", "--no-snapshots",
                   "--no-animation"] + [a for s in GL_SHORT + [f"numerics.dx={dx}"] for a in ("--set", s)]
        subprocess.run(command, check=True, capture_output=True)
        study_run = tmp_path / "study" / f"dx_{dx * 1e3:g}mm"
        assert (study_run / "timeseries.csv").read_bytes() == (folder / "timeseries.csv").read_bytes()
        plain[dx] = _plain_scalars(folder, times)
    quantities = {q["name"]: q for q in report["quantities"]}
    expected = set(plain[0.005])
    assert expected <= set(quantities), expected - set(quantities)
    verdicts = set()
    for name in expected:
        q = quantities[name]
        assert q["dx"] == spacings
        values = [plain[dx][name] for dx in spacings]
        assert q["values"] == values, name  # equal to the bit
        convergence, order, extrapolated, gci = _celik(spacings, values)
        verdicts.add(convergence)
        assert q["convergence"] == convergence, (name, values)
        assert q["difference_fine"] == values[0] - values[1]
        tiny = values[0] != 0 and 0 < abs((values[0] - values[1]) / values[0]) < 1e-5
        assert (q["caution"] is not None) == (tiny or (order is not None and not 0.5 <= order <= 4)), (name, q)
        if convergence == "monotone":
            assert q["order"] == pytest.approx(order, rel=1e-9), name
            assert q["extrapolated"] == pytest.approx(extrapolated, rel=1e-9, abs=1e-12), name
            assert q["gci_fine"] == pytest.approx(gci, rel=1e-9), name
        else:
            assert (q["order"], q["extrapolated"], q["gci_fine"]) == (None, None, None), name
    # The check means something only if the classes it compares occur.
    assert "monotone" in verdicts and len(verdicts) >= 2, verdicts
