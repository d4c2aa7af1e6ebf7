"""`plunge converge` and `plunge.converge`: the study's report, a run folder reused, spacings refused.

Coarse and short (the still tank to 0.05 s at dx 20 / 10 / 5 mm): what is checked is the report's
content and the program's behaviour, not the solver's accuracy (docs/validation.md)."""
import json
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
