"""libcosim couples plunge with a rigid body FMU built by pythonfmu (tests/python/rigid_body_slave.py),
connections only: the body's position, velocity and acceleration to plunge, force_mean and added_mass
back. The body's position output is 0.855 m until its initialization ends and 0.33 m (partly under water)
after: libcosim hands plunge the first before and the second only at the first step, so plunge lays the
fluid out again there (no jump warning), and the trajectory is, to the bit, that of an fmpy master that
set the inputs in initialization mode and stepped the same scheme."""
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "python"))
from plunge import Fluid  # noqa: E402

DX, H, STEPS = 0.018, 0.001, 30
MASS, Y0, VY0, G = 4.7517, 0.33, -1.0, 9.81


@pytest.fixture(scope="module")
def body_fmu(tmp_path_factory):
    out = tmp_path_factory.mktemp("body")
    pythonfmu = Path(sys.executable).with_name("pythonfmu")
    subprocess.run([str(pythonfmu), "build", "-f", str(ROOT / "tests" / "python" / "rigid_body_slave.py"),
                    "--dest", str(out)], check=True, capture_output=True)
    return out / "RigidBody.fmu"


def libcosim_trajectory(plunge_fmu, body_fmu):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    execution = CosimExecution.from_step_size(step_size=int(H * 1e9))
    fluid = execution.add_local_slave(CosimLocalSlave(fmu_path=str(plunge_fmu), instance_name="plunge"))
    body = execution.add_local_slave(CosimLocalSlave(fmu_path=str(body_fmu), instance_name="body"))
    f = {v.name.decode(): v.reference for v in execution.slave_variables(fluid)}
    b = {v.name.decode(): v.reference for v in execution.slave_variables(body)}
    for source, target in [("x", "body.x"), ("y", "body.y"), ("vx", "body.vx"), ("vy", "body.vy"),
                           ("ax", "body.ax"), ("ay", "body.ay")]:
        execution.connect_real_variables(body, b[source], fluid, f[target])
    for source, target in [("force_mean.x", "force_x"), ("force_mean.y", "force_y"), ("added_mass", "added_mass")]:
        execution.connect_real_variables(fluid, f[source], body, b[target])
    execution.real_initial_value(fluid, f["numerics.dx"], DX)
    execution.real_initial_value(body, b["y0"], Y0)
    execution.real_initial_value(body, b["vy0"], VY0)
    last = CosimObserver.create_last_value()
    execution.add_observer(last)
    heights = []
    for _ in range(STEPS):
        assert execution.step()
        heights.append(last.last_real_values(body, [b["y"]])[0])
    return heights


def libcosim_time(step):
    """libcosim's time of communication point `step` as a double: it counts integer nanoseconds and
    converts with std::chrono (the count divided by 1e9), and hands each model the step size as the
    difference of two such times (`cosim::to_double_duration`), which is not always 0.001 to the bit."""
    return (step * round(H * 1e9)) / 1e9


def fmpy_trajectory(plunge_fmu):
    """The same scheme with the fluid's inputs set in initialization mode: at each step both models step
    with what the other gave at the last communication point (libcosim's fixed-step algorithm), at
    libcosim's communication points and step sizes (`libcosim_time`): with t += 0.001 and h = 0.001 the
    fluid's force came one ulp apart at some steps, as any model's output does when h moves by one."""
    x, y, vx, vy, ax, ay = 0.5, Y0, 0.0, VY0, 0.0, -G
    force, added = (0.0, 0.0), 0.0
    heights = []
    with Fluid(plunge_fmu) as fluid:
        fluid.initialize({"numerics.dx": DX}, {"body.x": x, "body.y": y, "body.vx": vx, "body.vy": vy,
                                               "body.ax": ax, "body.ay": ay})
        for k in range(STEPS):
            fluid.set_kinematics((x, y), (vx, vy), (ax, ay))
            fluid.t = libcosim_time(k)
            h = libcosim_time(k + 1) - fluid.t
            fluid.do_step(h)
            out = fluid.outputs()
            m_a = max(added, 0.0)
            ax = (force[0] + m_a * ax) / (MASS + m_a)
            ay = (force[1] + m_a * ay - MASS * G) / (MASS + m_a)
            x, y = x + (vx * h + 0.5 * ax * h * h), y + (vy * h + 0.5 * ay * h * h)  # as the slave adds
            vx, vy = vx + ax * h, vy + ay * h
            force, added = (out["force_mean.x"], out["force_mean.y"]), out["added_mass"]
            heights.append(y)
    return heights


def test_libcosim_with_a_pythonfmu_body_starts_where_it_was_told(fmu_path, body_fmu, capfd):
    cosim = libcosim_trajectory(fmu_path, body_fmu)
    log = capfd.readouterr()
    text = log.out + log.err
    assert "the body jumps there" not in text
    assert "laid out again around it (it was laid out at (0.5, 0.855) m)" in text
    reference = fmpy_trajectory(fmu_path)
    assert cosim == reference, max(abs(a - b) for a, b in zip(cosim, reference))
    assert reference[-1] < Y0 - 0.015  # it entered the water
