"""plunge.sweep on Dask: 12 drops at dx = 20 mm on a LocalCluster of 2 workers give the serial table; a
worker killed mid-sweep loses and duplicates nothing; an interrupted sweep resumes; bad input is refused
before any case runs."""

import json
import os
import signal
import subprocess
import sys
import threading
import time

import pandas
import pytest

import plunge
from conftest import ROOT

# 3 densities × 2 drop heights × 2 schemes, short: contact at 0 and 0.045 s, 0.1 s of run.
CASES = plunge.grid(density=[250.0, 500.0, 750.0], drop_height=[0.0, 0.01], scheme=["added-mass", "implicit"],
                    dx=0.02, t_end=0.1, h=0.002)
TIMING = ["wall_time_s"]  # the one column that differs from run to run


def physics(table):
    return table.drop(columns=TIMING).reset_index(drop=True)


def case_files(out):
    return sorted(p.name for p in (out / "cases").iterdir()), sorted(p.name for p in (out / "timeseries").iterdir())


@pytest.fixture(scope="module")
def serial(fmu_path, tmp_path_factory):
    """The 12 cases run one after another in this process."""
    out = tmp_path_factory.mktemp("serial")
    started = time.perf_counter()
    table = plunge.sweep(CASES, out=out, scheduler="serial", fmu=fmu_path)
    print(f"serial sweep: {time.perf_counter() - started:.1f} s")
    return out, table


def test_the_serial_sweep_writes_one_row_and_one_time_series_per_case(serial):
    out, table = serial
    assert len(table) == 12 and table["case_id"].is_unique and table["completed"].all(), table
    assert list(table["case_id"]) == [plunge.case_id(c) for c in CASES], "rows in the order of the cases"
    cases, series = case_files(out)
    assert len(cases) == 12 and len(series) == 12
    assert (table["max_force_y"] > 0).all() and (table["max_wall_load"] > 0).all()
    assert table["penetration_50ms"].notna().all() and (table["penetration_50ms"] > 0).all()
    # The heavier body goes deeper.
    implicit = table[(table.scheme == "implicit") & (table.drop_height == 0.01)].sort_values("density")
    assert implicit["penetration_50ms"].is_monotonic_increasing, implicit
    parquet = pandas.read_parquet(out / "table.parquet")
    assert parquet.equals(table)
    assert pandas.read_csv(out / "table.csv")["case_id"].tolist() == table["case_id"].tolist()
    assert (out / "summary.png").stat().st_size > 20_000


def test_a_local_cluster_of_two_workers_gives_the_serial_table(serial, fmu_path, tmp_path):
    _, expected = serial
    started = time.perf_counter()
    table = plunge.sweep(CASES, out=tmp_path, workers=2, fmu=fmu_path)
    print(f"LocalCluster(2) sweep: {time.perf_counter() - started:.1f} s")
    pandas.testing.assert_frame_equal(physics(table), physics(expected), check_exact=True)
    pids = {json.loads(p.read_text())["pid"] for p in (tmp_path / "cases").iterdir()}
    assert len(pids) == 2 and os.getpid() not in pids, "the cases ran on the two worker processes"


def test_a_worker_killed_mid_sweep_has_its_case_rerun_and_every_case_is_written_once(serial, fmu_path, tmp_path):
    from dask.distributed import Client, LocalCluster

    _, expected = serial
    killed = {}
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        pids = client.run(os.getpid)
        result = {}
        thread = threading.Thread(target=lambda: result.update(table=plunge.sweep(CASES, out=tmp_path, client=client,
                                                                                  fmu=fmu_path)))
        thread.start()
        deadline = time.time() + 120
        while time.time() < deadline and not killed:
            written = len(list((tmp_path / "cases").glob("*.json"))) if (tmp_path / "cases").is_dir() else 0
            busy = {worker: tasks for worker, tasks in client.processing().items() if tasks}
            if written >= 2 and busy:
                worker, tasks = next(iter(busy.items()))
                os.kill(pids[worker], signal.SIGKILL)
                killed = {"worker": worker, "tasks": list(tasks), "written": written}
            time.sleep(0.05)
        thread.join(timeout=300)
    assert killed, "no worker was killed"
    print(f"killed {killed['worker']} while it ran {killed['tasks']}, {killed['written']} cases written")
    table = result["table"]
    pandas.testing.assert_frame_equal(physics(table), physics(expected), check_exact=True)
    cases, series = case_files(tmp_path)
    assert cases == sorted(f"{i}.json" for i in table["case_id"]), "each case once, no temporary files"
    assert series == sorted(f"{i}.csv" for i in table["case_id"])
    rerun = [key.split("-")[2] for key in killed["tasks"]]
    writers = {i: json.loads((tmp_path / "cases" / f"{i}.json").read_text())["pid"] for i in rerun}
    assert pids[killed["worker"]] not in writers.values(), "the killed worker's cases were written by another"


def test_an_interrupted_sweep_resumes_and_skips_the_cases_written(serial, fmu_path, tmp_path):
    _, expected = serial
    command = [sys.executable, "-m", "plunge", "sweep", "--serial", "--out", str(tmp_path), "--fmu", str(fmu_path),
               "--density", "250,500,750", "--drop-height", "0,0.01", "--scheme", "added-mass,implicit",
               "--dx", "0.02", "--t-end", "0.1", "--step", "0.002"]
    env = {**os.environ, "PYTHONPATH": str(ROOT / "python")}
    sweep = subprocess.Popen(command, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        while len(list((tmp_path / "cases").glob("*.json"))) < 3 if (tmp_path / "cases").is_dir() else True:
            assert sweep.poll() is None, sweep.stdout.read()
            time.sleep(0.02)
    finally:
        sweep.send_signal(signal.SIGKILL)
        sweep.wait()
    done = {p.name: p.stat().st_mtime_ns for p in (tmp_path / "cases").glob("*.json")}
    assert 3 <= len(done) < 12
    messages = []
    table = plunge.sweep(CASES, out=tmp_path, scheduler="serial", fmu=fmu_path, log=messages.append)
    assert messages[0] == f"12 cases: {len(done)} already written in {tmp_path}, {12 - len(done)} to run", messages
    assert {name: (tmp_path / "cases" / name).stat().st_mtime_ns for name in done} == done, "not rerun"
    pandas.testing.assert_frame_equal(physics(table), physics(expected), check_exact=True)
    assert len(list((tmp_path / "cases").iterdir())) == 12


@pytest.mark.parametrize("change,words", [
    ({"fluid.viscosty": 1e-6}, ["case 4", "unknown scene key 'fluid.viscosty'"]),
    ({"density": -500.0}, ["case 4", "density = -500.0 must be positive"]),
    ({"fluid.viscosity": -1.0}, ["case 4", "fluid.viscosity", "must be zero or a positive"]),
    ({"dx": 0.03}, ["case 4", "body.radius", "under 2.5 particle spacings"]),
    ({"scheme": "monolithic"}, ["case 4", "scheme 'monolithic' is not one of"]),
])
def test_bad_cases_are_refused_naming_the_case_and_key_before_any_case_runs(fmu_path, tmp_path, change, words):
    cases = [dict(c) for c in CASES]
    cases[4].update(change)
    with pytest.raises(plunge.SweepError) as error:
        plunge.sweep(cases, out=tmp_path, scheduler="serial", fmu=fmu_path)
    assert all(w in str(error.value) for w in words), str(error.value)
    assert not (tmp_path / "cases").exists(), "nothing ran"


def test_an_unreachable_scheduler_is_refused_naming_its_address_before_any_case_runs(fmu_path, tmp_path):
    started = time.perf_counter()
    with pytest.raises(plunge.SweepError, match="cannot reach the Dask scheduler at 'tcp://127.0.0.1:9'"):
        plunge.sweep(CASES, out=tmp_path, scheduler="tcp://127.0.0.1:9", fmu=fmu_path, connect_timeout=2)
    assert time.perf_counter() - started < 30
    assert not (tmp_path / "cases").exists()
    run = subprocess.run([sys.executable, "-m", "plunge", "sweep", "--scheduler", "tcp://127.0.0.1:9", "--fmu",
                          str(fmu_path), "--out", str(tmp_path), "--density", "500", "--dx", "0.02", "--t-end", "0.1",
                          "--set", "fluid.viscosty=1e-6"],
                         env={**os.environ, "PYTHONPATH": str(ROOT / "python")}, capture_output=True, text=True)
    assert run.returncode == 2 and "unknown scene key 'fluid.viscosty'" in run.stderr, run.stderr


def test_a_sweep_runs_on_a_scheduler_given_by_its_address(fmu_path, tmp_path, serial):
    """`dask scheduler` and one `dask worker` started as their own processes, the sweep given only the
    address: what scaling out to other machines takes (with `out` on a shared file system)."""
    _, expected = serial
    scheduler_file = tmp_path / "scheduler.json"
    env = {**os.environ, "PYTHONPATH": str(ROOT / "python")}
    dask = [sys.executable, "-m", "dask"]
    quiet = {"env": env, "stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL}
    processes = [subprocess.Popen(dask + ["scheduler", "--scheduler-file", str(scheduler_file), "--port", "0",
                                          "--no-dashboard"], **quiet)]
    try:
        deadline = time.time() + 60
        while not scheduler_file.is_file() and time.time() < deadline:
            time.sleep(0.1)
        address = json.loads(scheduler_file.read_text())["address"]
        processes.append(subprocess.Popen(dask + ["worker", "--scheduler-file", str(scheduler_file), "--nworkers", "1",
                                                  "--nthreads", "1", "--no-dashboard"], **quiet))
        table = plunge.sweep(CASES[:3], out=tmp_path / "out", scheduler=address, fmu=fmu_path)
    finally:
        for process in reversed(processes):
            process.terminate()
            process.wait(timeout=30)
    assert address.startswith("tcp://")
    pandas.testing.assert_frame_equal(physics(table), physics(expected.iloc[:3]), check_exact=True)
