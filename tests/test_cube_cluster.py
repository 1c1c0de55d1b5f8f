"""Cube builds on a real Dask cluster: a ``dask scheduler`` and ``dask worker`` processes on the
loopback interface (ephemeral ports, the address read from a scheduler file), driven by
``polarguide cube build ... --scheduler tcp://127.0.0.1:PORT``.

* an "hp" cube built on two workers equals the in-process build bit for bit;
* a worker killed (SIGKILL) in the middle of a task: the build finishes on the other worker
  with the same cube;
* the scheduler killed mid-build: the command stops with one message, and the same command on a
  new cluster resumes from the finished sea states to the same cube;
* a worker that runs another polarguide version is refused before any task runs (exit status 2,
  one line naming the worker and both versions).

Every process is started here and stopped by its pid in a fixture finaliser (also when a test
fails); every wait has a timeout.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import cloudpickle
import numpy as np
import pytest
import xarray as xr

import polarguide
from polarguide.cube.build import build_cube

DATA = Path(__file__).resolve().parent / "data"
GRID_HP = DATA / "grid_cluster_hp.toml"
GRID_FAULTS = DATA / "grid_cluster_faults.toml"
PRELOAD_OTHER = DATA / "preload_other_version.py"
OTHER_VERSION = "0.0.0+other"

START_TIMEOUT_S = 60.0
BUILD_TIMEOUT_S = 150.0
#: Attributes that name the moment or the duration of a build, not its results.
TIME_ATTRS = {"created", "history", "build_wall_time_s", "build_cpu_time_s"}


class DaskProcesses:
    """A scheduler and workers as separate processes on 127.0.0.1, stopped by their pids."""

    def __init__(self, folder: Path):
        self.folder = folder
        self.folder.mkdir(parents=True, exist_ok=True)
        self.procs: dict[str, subprocess.Popen] = {}
        self.address = None
        self._client = None

    def _spawn(self, name, args, env=None):
        log = open(self.folder / f"{name}.log", "wb")
        proc = subprocess.Popen([sys.executable, "-m", "dask", *args], stdout=log,
                                stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                                env=env, start_new_session=True)
        log.close()
        self.procs[name] = proc
        return proc

    def start_scheduler(self):
        sfile = self.folder / "scheduler.json"
        proc = self._spawn("scheduler", ["scheduler", "--host", "127.0.0.1", "--port", "0",
                                         "--no-dashboard", "--scheduler-file", str(sfile)])
        deadline = time.monotonic() + START_TIMEOUT_S
        while time.monotonic() < deadline:
            if proc.poll() is not None:
                raise RuntimeError(f"dask scheduler exited: {self.log('scheduler')}")
            if sfile.exists():
                try:
                    self.address = json.loads(sfile.read_text())["address"]
                    break
                except (ValueError, KeyError):
                    pass
            time.sleep(0.1)
        else:
            raise TimeoutError(f"no scheduler file after {START_TIMEOUT_S} s")
        assert self.address.startswith("tcp://127.0.0.1:")
        return self.address

    def start_worker(self, name, preload=None):
        args = ["worker", "--scheduler-file", str(self.folder / "scheduler.json"), "--host",
                "127.0.0.1", "--nthreads", "1", "--no-nanny", "--no-dashboard", "--name", name,
                "--death-timeout", "30"]
        if preload:
            args += ["--preload", str(preload)]
        env = dict(os.environ, NUMBA_NUM_THREADS="1")
        return self._spawn(name, args, env=env)

    def client(self):
        from dask.distributed import Client

        if self._client is None:
            self._client = Client(self.address, timeout=START_TIMEOUT_S, set_as_default=False)
        return self._client

    def wait_for_workers(self, n):
        self.client().wait_for_workers(n, timeout=START_TIMEOUT_S)

    def workers(self) -> dict:
        """Worker name -> address."""
        info = self.client().scheduler_info(n_workers=-1)["workers"]
        return {w["name"]: addr for addr, w in info.items()}

    def executed(self) -> dict:
        """Worker name -> tasks it has run."""
        got = self.client().run(_executed_count)
        return {name: got[addr] for name, addr in self.workers().items()}

    def log(self, name) -> str:
        p = self.folder / f"{name}.log"
        return p.read_text(errors="replace")[-2000:] if p.exists() else ""

    def kill(self, name, sig=signal.SIGKILL):
        proc = self.procs[name]
        if proc.poll() is None:
            os.kill(proc.pid, sig)
        return proc.wait(timeout=30)

    def stop(self):
        if self._client is not None:
            try:
                self._client.close(timeout=5)
            except Exception:  # noqa: BLE001 - the scheduler may be gone already
                pass
            self._client = None
        for proc in self.procs.values():
            if proc.poll() is None:
                os.kill(proc.pid, signal.SIGTERM)
        for proc in self.procs.values():
            try:
                proc.wait(timeout=5)
            except subprocess.TimeoutExpired:
                os.kill(proc.pid, signal.SIGKILL)
                proc.wait(timeout=10)


def _executed_count(dask_worker):
    return dask_worker.state.executed_count


# the workers cannot import this test module: its functions travel by value
cloudpickle.register_pickle_by_value(sys.modules[__name__])


@pytest.fixture
def dask_procs(tmp_path):
    """Start clusters with ``dask_procs(name)``; all of them are stopped at the end."""
    made = []

    def start(name, n_workers=2, preload_last=None):
        cl = DaskProcesses(tmp_path / name)
        made.append(cl)
        cl.start_scheduler()
        for k in range(n_workers):
            last = k == n_workers - 1
            cl.start_worker(f"w{k}", preload=preload_last if last else None)
        cl.wait_for_workers(n_workers)
        return cl

    yield start
    for cl in made:
        cl.stop()


def cli_build(grid, out, scheduler, wait=True, timeout=BUILD_TIMEOUT_S):
    """``polarguide cube build demo --grid GRID --out OUT --scheduler ADDRESS --quiet``."""
    cmd = [sys.executable, "-m", "polarguide", "cube", "build", "demo", "--grid", str(grid),
           "--out", str(out), "--scheduler", scheduler, "--quiet"]
    if wait:
        return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout,
                              stdin=subprocess.DEVNULL)
    return subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            stdin=subprocess.DEVNULL, start_new_session=True)


@pytest.fixture
def popen_guard():
    """Popen objects registered here are killed by pid at the end if still running."""
    procs = []
    yield procs.append
    for p in procs:
        if p.poll() is None:
            os.kill(p.pid, signal.SIGKILL)
            p.wait(timeout=10)


def assert_same_cube(path_a, path_b):
    """Every data variable and coordinate equal bit for bit (NaN where NaN), the same names,
    and the same attributes apart from the build's moment and duration."""
    with xr.open_dataset(path_a) as a, xr.open_dataset(path_b) as b:
        assert set(a.data_vars) == set(b.data_vars)
        assert set(a.coords) == set(b.coords)
        for name in list(a.data_vars) + list(a.coords):
            va, vb = a[name].values, b[name].values
            assert va.dtype == vb.dtype and va.shape == vb.shape, name
            assert np.array_equal(va, vb, equal_nan=va.dtype.kind == "f"), name
            assert a[name].attrs == b[name].attrs, name
        keys = (set(a.attrs) | set(b.attrs)) - TIME_ATTRS
        assert {k: a.attrs.get(k) for k in keys} == {k: b.attrs.get(k) for k in keys}


def wait_for_parts(parts: Path, proc, n_min=1, timeout=BUILD_TIMEOUT_S) -> int:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        n = len(list(parts.glob("seastate_*.npz")))
        if n >= n_min:
            return n
        if proc.poll() is not None:
            raise AssertionError(f"the build ended early: {proc.communicate()}")
        time.sleep(0.05)
    raise TimeoutError(f"no finished sea state in {parts} after {timeout} s")


@pytest.fixture(scope="module")
def faults_reference(tmp_path_factory):
    out = tmp_path_factory.mktemp("faults") / "reference.nc"
    build_cube("demo", GRID_FAULTS, out, in_process=True, progress=False)
    return out


@pytest.mark.equivalence
def test_hp_cube_on_two_worker_processes_equals_the_local_build(tmp_path, dask_procs,
                                                                monkeypatch):
    """An hp cube built by ``polarguide cube build --scheduler`` on a dask scheduler and two
    dask worker processes equals the in-process build bit for bit (every data variable and
    coordinate, and the attributes apart from the build's time)."""
    # the GZ tables made once here, into a cache of this test's own; the build on the cluster
    # reads them from there, and so do its workers
    monkeypatch.setenv("POLARGUIDE_CACHE_DIR", str(tmp_path / "tables"))
    local = tmp_path / "local.nc"
    build_cube("demo", GRID_HP, local, in_process=True, progress=False)
    cl = dask_procs("hp")
    out = tmp_path / "cluster.nc"
    res = cli_build(GRID_HP, out, cl.address)
    assert res.returncode == 0, res.stderr
    assert_same_cube(out, local)
    with xr.open_dataset(out) as ds:
        assert ds.attrs["model"] == "hp"
        assert float(ds["max_roll_deg"].max()) > 0.1
    # both sea states ran, one on each worker process
    assert sorted(cl.executed().values()) == [1, 1]


@pytest.mark.regression
def test_a_worker_killed_mid_build_the_other_finishes_the_same_cube(tmp_path, dask_procs,
                                                                    popen_guard,
                                                                    faults_reference):
    """A worker killed with SIGKILL while it runs a sea state: the build finishes on the other
    worker, and the cube equals the in-process build bit for bit."""
    cl = dask_procs("kill")
    out = tmp_path / "cube.nc"
    parts = tmp_path / "cube.nc.parts"
    proc = cli_build(GRID_FAULTS, out, cl.address, wait=False)
    popen_guard(proc)
    wait_for_parts(parts, proc)
    # the victim is a worker running a task now
    names = {addr: name for name, addr in cl.workers().items()}
    busy = [names[a] for a, keys in cl.client().processing().items() if keys]
    assert busy, "a worker should be running a sea state"
    victim = busy[-1]
    n_before = len(list(parts.glob("seastate_*.npz")))
    assert cl.kill(victim) == -signal.SIGKILL
    assert n_before < 8, "the kill should land before the last sea state"
    _, err = proc.communicate(timeout=BUILD_TIMEOUT_S)
    assert proc.returncode == 0, err
    assert_same_cube(out, faults_reference)
    assert not parts.exists()
    # the victim is gone from the cluster; the survivor ran what was left
    assert victim not in cl.workers() and len(cl.workers()) == 1


@pytest.mark.regression
def test_the_scheduler_killed_mid_build_the_same_command_resumes(tmp_path, dask_procs,
                                                                 popen_guard, faults_reference):
    """The scheduler killed mid-build: one message and exit status 2, the finished sea states
    kept; the same command on a new cluster runs only the missing ones, to the same cube."""
    first = dask_procs("first")
    out = tmp_path / "cube.nc"
    parts = tmp_path / "cube.nc.parts"
    proc = cli_build(GRID_FAULTS, out, first.address, wait=False)
    popen_guard(proc)
    wait_for_parts(parts, proc)
    first.kill("scheduler")
    _, err = proc.communicate(timeout=BUILD_TIMEOUT_S)
    assert proc.returncode == 2, err
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1, err
    assert "lost the Dask scheduler" in lines[0] and "run the same command" in lines[0]
    kept = len(list(parts.glob("seastate_*.npz")))
    assert 1 <= kept < 8 and not out.exists()
    first.stop()
    second = dask_procs("second")
    res = cli_build(GRID_FAULTS, out, second.address)
    assert res.returncode == 0, res.stderr
    assert f"resuming: {kept} of 8 sea states" in res.stderr
    assert sum(second.executed().values()) == 8 - kept
    assert_same_cube(out, faults_reference)


@pytest.mark.regression
def test_a_worker_of_another_version_is_refused_before_any_task_runs(tmp_path, dask_procs):
    """A worker that reports another polarguide version: one line naming it and both
    versions, exit status 2, no task run on any worker and nothing written."""
    assert polarguide.__version__ != OTHER_VERSION
    cl = dask_procs("version", preload_last=PRELOAD_OTHER)
    other = cl.workers()["w1"]
    out = tmp_path / "cube.nc"
    res = cli_build(GRID_FAULTS, out, cl.address, timeout=60)
    assert res.returncode == 2, res.stderr
    lines = [ln for ln in res.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1, res.stderr
    assert other in lines[0]
    assert OTHER_VERSION in lines[0] and polarguide.__version__ in lines[0]
    assert cl.executed() == {"w0": 0, "w1": 0}
    assert not (tmp_path / "cube.nc.parts").exists() and not out.exists()
