"""The Python package `plunge` (python/): its wheel from scripts/build-wheel.sh in a fresh venv, its API
and docstrings, and its coupling classes against the example code they were moved from."""

import importlib.util
import json
import os
import re
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest

import plunge
from conftest import COARSE_DX, ROOT

# The last commit with the coupling code in examples/python/plunge_coupling.py, before it moved into
# the package: the reference of the bit-for-bit test.
BEFORE_THE_MOVE = "aea2851"


@pytest.fixture(scope="session")
def wheel(tmp_path_factory, fmu_path) -> Path:
    """The wheel scripts/build-wheel.sh builds (once per session; `fmu_path` has built the FMU)."""
    out = tmp_path_factory.mktemp("dist")
    run = subprocess.run(["bash", str(ROOT / "scripts" / "build-wheel.sh"), "--out", str(out)],
                         env={**os.environ, "PYTHON": sys.executable}, capture_output=True, text=True, cwd=ROOT)
    assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-3000:]
    path = Path(run.stdout.strip().splitlines()[-1])
    assert path.is_file() and path.parent == out, run.stdout
    return path


def test_the_wheel_is_a_manylinux_wheel_named_by_version_and_tags_and_carries_the_fmu(wheel, fmu_path):
    version = plunge.__version__
    # manylinux_<glibc major>_<minor>, the policy auditwheel found: never linux_x86_64, which no index takes.
    tag = re.fullmatch(rf"plunge-{re.escape(version)}-(py3-none-manylinux_2_\d+_x86_64)\.whl", wheel.name)
    assert tag, f"{wheel.name}: not a manylinux wheel"
    cargo_version = next(line.split('"')[1] for line in (ROOT / "Cargo.toml").read_text().splitlines()
                         if line.startswith("version = "))
    assert version == cargo_version, "the package's version is the workspace's"
    with zipfile.ZipFile(wheel) as z:
        names = z.namelist()
        info = z.read(f"plunge-{version}.dist-info/WHEEL").decode()
        assert "Root-Is-Purelib: false" in info and f"Tag: {tag[1]}" in info.splitlines(), info
        assert "linux_x86_64" not in info.replace("manylinux_", ""), info
        with zipfile.ZipFile(z.open("plunge/plunge.fmu")) as fmu:
            assert "binaries/linux64/plunge.so" in fmu.namelist()
            assert "modelDescription.xml" in fmu.namelist()
            # The plain copy auditwheel inspected is the FMU's library, untouched by the repair.
            assert z.read("plunge/_binaries/libplunge.so") == fmu.read("binaries/linux64/plunge.so")
        assert z.read("plunge/plunge.fmu") == fmu_path.read_bytes(), "the FMU `plunge fmu` writes, as it is"
    assert {"plunge/__init__.py", "plunge/__main__.py", "plunge/sweep.py"} <= set(names)


def _site_files(venv: Path) -> set:
    site = next((venv / "lib").glob("python3*/site-packages"))
    return {str(p.relative_to(venv)) for p in venv.rglob("*") if p.is_file() or p.is_symlink()} | {str(site)}


API_CHECK = """
import inspect, json, plunge
names = ["fmu_path", "Fluid", "RigidBody", "ExplicitCoupling", "AddedMassCoupling", "ImplicitCoupling", "drop",
         "forced_motion", "sweep", "grid", "SweepError", "FMUError", "run_free_fall", "FreeFallCase"]
missing = [n for n in names if not hasattr(plunge, n)]
undocumented = []
for name in plunge.__all__:
    item = getattr(plunge, name)
    if (inspect.isclass(item) or inspect.isfunction(item)) and not inspect.getdoc(item):
        undocumented.append(name)
    if inspect.isclass(item):
        for attr, member in vars(item).items():
            if inspect.isfunction(member) and not attr.startswith("_") and not inspect.getdoc(member):
                undocumented.append(f"{name}.{attr}")
schemes = (plunge.ExplicitCoupling, plunge.AddedMassCoupling, plunge.ImplicitCoupling)
steps = {c.name: c.step.__qualname__ for c in schemes}
print(json.dumps({"fmu": str(plunge.fmu_path()), "file": plunge.__file__, "missing": missing,
                  "undocumented": undocumented, "module_doc": bool(plunge.__doc__), "steps": steps}))
"""


def test_the_wheel_in_a_fresh_venv_runs_a_drop_exposes_the_api_and_uninstalls_cleanly(wheel, tmp_path):
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
    python = venv / "bin" / "python"
    pip = [str(python), "-m", "pip", "--disable-pip-version-check", "--quiet"]
    # The wheel with the dependencies it declares, nothing else: then without it, the venv as it was
    # before, to compare with after the uninstall.
    subprocess.run(pip + ["install", str(wheel)], check=True)
    subprocess.run(pip + ["uninstall", "--yes", "plunge"], check=True)
    before = _site_files(venv)
    subprocess.run(pip + ["install", "--no-deps", str(wheel)], check=True)
    env = {"PATH": "/usr/bin:/bin", "HOME": str(tmp_path), "MPLCONFIGDIR": str(tmp_path / "mpl")}
    out = tmp_path / "drop out"
    run = subprocess.run([str(python), "-m", "plunge", "drop", "--density", "500", "--dx", "0.02", "--t-end", "0.5",
                          "--out", str(out)], capture_output=True, text=True, env=env, cwd=tmp_path, timeout=300)
    assert run.returncode == 0, run.stdout + run.stderr
    print(run.stdout.strip())
    columns = (out / "timeseries.csv").read_text().splitlines()
    data = [line for line in columns if not line.startswith("#")]
    assert data[0].startswith("t,x,y,") and len(data) == 1 + 501
    assert float(data[-1].split(",")[0]) == pytest.approx(0.5)
    assert (out / "drop.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and (out / "drop.png").stat().st_size > 20_000
    summary = json.loads((out / "summary.json").read_text())
    assert summary["completed"] and summary["final_penetration"] > 0.05, summary  # it entered the water

    api = subprocess.run([str(python), "-c", API_CHECK], capture_output=True, text=True, env=env, cwd=tmp_path)
    assert api.returncode == 0, api.stderr
    api = json.loads(api.stdout)
    assert "site-packages" in api["file"] and api["fmu"].endswith("site-packages/plunge/plunge.fmu"), api
    assert api["missing"] == [] and api["undocumented"] == [] and api["module_doc"], api
    assert set(api["steps"].values()) == {"CouplingScheme.step"}, "one step() interface"

    subprocess.run(pip + ["uninstall", "--yes", "plunge"], check=True)
    after = _site_files(venv)
    assert after == before, f"left behind: {sorted(after - before)}; removed: {sorted(before - after)}"
    assert not any("plunge" in name for name in after)


def _module_before_the_move(tmp_path):
    """examples/python/plunge_coupling.py as it was before the move, from git."""
    show = subprocess.run(["git", "show", f"{BEFORE_THE_MOVE}:examples/python/plunge_coupling.py"], cwd=ROOT,
                          capture_output=True, text=True)
    if show.returncode != 0:
        pytest.skip(f"no git history with {BEFORE_THE_MOVE}: {show.stderr.strip()}")
    path = tmp_path / "plunge_coupling_before.py"
    path.write_text(show.stdout)
    spec = importlib.util.spec_from_file_location("plunge_coupling_before", path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # the dataclasses look their module up
    spec.loader.exec_module(module)
    return module


def _cases(module):
    """The runs of the comparison: each scheme at density 500 and 3000 (an entry at 2.955 m/s), and one
    with an external force (the controller's path)."""
    runs = []
    for scheme in module.SCHEMES:
        for density in (500.0, 3000.0):
            runs.append((module.FreeFallCase(scheme=scheme, density=density, dx=COARSE_DX, start=(0.5, 0.357),
                                             velocity=(0.0, -2.955), t_end=0.025, threads=1), None))
    runs.append((module.FreeFallCase(scheme="implicit", density=500.0, dx=0.02, start=(0.35, 0.36), t_end=0.05,
                                     threads=1),
                 lambda t, p, v: (3.0 * (0.35 - p[0]), 40.0 + 10 * np.sin(30 * t) - 5 * v[1])))
    return runs


def test_the_package_coupling_reproduces_the_example_code_it_replaced_bit_for_bit(fmu_path, tmp_path):
    """Bit for bit up to the first step the implicit scheme accepts on a jump of the force: there the body
    now follows the force the fluid gave (python/plunge/coupling.py, 2026-12-17), where the example kept the
    bracket's acceleration."""
    before = _module_before_the_move(tmp_path)
    for (old_case, external), (new_case, _) in zip(_cases(before), _cases(plunge)):
        old = before.run_free_fall(old_case, fmu_path, external=external)
        new = plunge.run_free_fall(new_case, fmu_path, external=external)
        assert old.completed and new.completed and old.stop_reason == new.stop_reason
        assert list(old.columns) == list(new.columns)
        rows = len(old["t"])
        if old.jumps:
            # Row k is the state at the end of step k - 1 (row 0 the start); the jump's step ends at t + h.
            assert new.jumps and new.jumps[0] == old.jumps[0]
            rows = int(np.searchsorted(np.round(old["t"], 9), round(old.jumps[0] + old_case.h, 9)))
        else:
            assert old.fmu_steps == new.fmu_steps and not new.jumps
        assert rows > 5, "enough of the run compared"
        for name in old.columns:
            assert old[name][:rows].tobytes() == new[name][:rows].tobytes(), \
                f"{old_case.scheme} {old_case.density}: column {name}"


def test_a_scheme_steps_fluid_and_body_and_a_saved_state_rolls_the_fluid_back(fmu_path):
    body = plunge.RigidBody.from_density(500.0, 0.055, (0.5, 0.357), (0.0, -2.955))
    with plunge.Fluid(fmu_path) as fluid:
        fluid.initialize({"numerics.dx": COARSE_DX, "numerics.threads": 1},
                         {"body.x": 0.5, "body.y": 0.357, "body.vy": -2.955})
        scheme = plunge.AddedMassCoupling(fluid, body)
        for n in range(5):
            step = scheme.step(n * 0.002, 0.002)
        assert body.position[1] < 0.357 - 0.02 and step.outputs["penetration"] > 0
        with fluid.saved_state() as saved:
            fluid.set_kinematics(body.position, body.velocity, step.acceleration)
            fluid.do_step(0.002)
            first = fluid.outputs()
            saved.restore()
            fluid.set_kinematics(body.position, body.velocity, step.acceleration)
            fluid.do_step(0.002)
            assert fluid.outputs() == first, "the step from the restored state is the same step"
        with pytest.raises(plunge.BodyContact):
            plunge.ExplicitCoupling(fluid, plunge.RigidBody.from_density(500.0, 0.055, (0.5, 0.056), (0.0, -1.0),
                                                                          clearance=0.01)).step(0.0, 0.002)


def test_forced_motion_and_drop_return_numpy_columns_and_dataframes(fmu_path):
    entry = plunge.forced_motion(lambda t: (0.357 - 1.0 * t, -1.0, 0.0), 0.02, COARSE_DX, 0.002, threads=1,
                                 fmu=fmu_path)
    assert entry.stop_reason == "completed" and len(entry["t"]) == 10 and entry["penetration"][-1] > 0
    assert entry.to_dataframe().shape == (10, len(entry.columns))
    result = plunge.drop(density=500.0, dx=0.02, drop_height=0.005, t_end=0.02, scheme="added-mass", threads=1,
                         fmu=fmu_path)
    assert isinstance(result["y"], np.ndarray) and result.to_dataframe()["t"].iloc[-1] == pytest.approx(0.02)
    assert result["y"][0] == pytest.approx(0.3 + 0.055 + 0.005)
    with pytest.raises(KeyError, match="heigth"):
        plunge.drop(heigth=0.1, fmu=fmu_path)
