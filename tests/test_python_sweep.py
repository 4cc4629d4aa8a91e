"""The Python module `fosmc` (python/, installed into the venv by `make test`) against the `fosmc`
command: one run, sweeps on local cores and on a 2-worker Dask LocalCluster (also with a worker killed
mid-sweep), error messages, and the GIL released while Rust computes.

Every comparison is exact (byte-identical runs.csv, equal floats): both paths run the same Rust code and
the CSV holds shortest round-trip floats.
"""

from __future__ import annotations

import csv
import io
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

import fosmc

REPO = Path(__file__).resolve().parent.parent
FOSMC = REPO / "target" / "release" / "fosmc"

# 8 runs of 2 trials × 1 s; sample_time = 0.05 makes ismc diverge (a row with empty metrics).
SPEC = """
methods = ["ismc", "rfismsc"]
[base]
trials = 2
[base.controller]
trial_length = 1.0
[axes]
"controller.beta" = [0.6, 0.8]
"controller.sample_time" = [0.001, 0.05]
"""

SPEC_DICT = {
    "methods": ["ismc", "rfismsc"],
    "base": {"trials": 2, "controller": {"trial_length": 1.0}},
    "axes": {"controller.beta": [0.6, 0.8], "controller.sample_time": [0.001, 0.05]},
}


@pytest.fixture(scope="module")
def cli(tmp_path_factory):
    """The spec file and the CLI's runs.csv for it."""
    subprocess.run(["cargo", "build", "--release", "--quiet", "-p", "fosmc-report", "--bin", "fosmc"], cwd=REPO, check=True)
    root = tmp_path_factory.mktemp("cli")
    spec = root / "sweep.toml"
    spec.write_text(SPEC)
    subprocess.run([str(FOSMC), "sweep", "--no-maps", "--config", str(spec), "--out", str(root / "out")], check=True, capture_output=True)
    return spec, (root / "out" / "runs.csv").read_text()


def parse(text: str) -> list[dict]:
    """runs.csv rows with the types fosmc.sweep returns (empty cells None, numbers as int/float)."""
    rows = []
    for r in csv.DictReader(io.StringIO(text)):
        row = {}
        for k, v in r.items():
            if v == "":
                row[k] = None
            elif k in ("run", "trial", "joint"):
                row[k] = int(v)
            elif k == "method":
                row[k] = v
            else:
                row[k] = float(v)
        rows.append(row)
    return rows


def test_local_sweep_writes_the_cli_file_and_returns_its_rows(cli, tmp_path):
    spec, expected = cli
    rows = fosmc.sweep(spec, out=tmp_path / "py")
    assert (tmp_path / "py" / "runs.csv").read_text() == expected
    assert (tmp_path / "py" / "summary.md").is_file()
    assert rows == parse(expected)
    # The diverged run: ismc at sample_time 0.05 — empty metrics, a time, the joint None.
    diverged = [r for r in rows if r["diverged_at"] is not None]
    assert diverged and all(r["max_abs_e"] is None and r["joint"] is None for r in diverged)
    # A dict spec, one thread, no output directory: the same rows.
    assert fosmc.sweep(SPEC_DICT, threads=1) == rows


def test_sweep_out_writes_every_file_of_the_cli_byte_for_byte(cli, tmp_path):
    """`fosmc.sweep(spec, out=DIR)` writes runs.csv, summary.md and sweep.toml exactly as
    `fosmc sweep --config spec --out DIR2` (the `cli` fixture's directory) does, from the file and from the
    equivalent dict spec; only the PNG maps (not built into the wheel) are missing."""
    spec, _ = cli
    cli_out = spec.parent / "out"
    for name, given in (("file", spec), ("dict", SPEC_DICT)):
        out = tmp_path / name
        fosmc.sweep(given, out=out)
        for f in ("runs.csv", "summary.md", "sweep.toml"):
            assert (out / f).read_bytes() == (cli_out / f).read_bytes(), f"{name} spec: {f} differs from the CLI's"
        assert sorted(p.name for p in out.iterdir()) == ["runs.csv", "summary.md", "sweep.toml"]


def test_sweep_out_resumes_computing_only_the_missing_runs(cli, tmp_path):
    """A finished runs.csv cut inside run 5's block (as a kill mid-write leaves it): rerunning keeps runs
    0–4 as they are on disk, drops the torn line, computes runs 5–7, and yields the uninterrupted file byte
    for byte. To see that the kept runs are not recomputed, one digit of run 0's max_abs_e is changed on
    disk first: the rerun keeps the changed digit (a recomputation would restore it)."""
    spec, _ = cli
    out = tmp_path / "resume"
    fosmc.sweep(spec, out=out)
    runs = out / "runs.csv"
    full = runs.read_text()
    lines = full.splitlines(keepends=True)
    first_of_5 = next(i for i, line in enumerate(lines) if line.startswith("5,"))
    original = lines[1]
    cells = original.split(",")
    # max_abs_e is the 6th column after the 2 axis columns: run,method,beta,sample_time,trial,joint,max_abs_e
    assert cells[0] == "0" and cells[6] not in ("", None)
    digit = next(i for i, c in enumerate(cells[6]) if c in "123456789")
    cells[6] = cells[6][:digit] + ("2" if cells[6][digit] == "1" else "1") + cells[6][digit + 1:]
    tampered = ",".join(cells)
    torn = lines[first_of_5][: len(lines[first_of_5]) // 2]
    runs.write_text(lines[0] + tampered + "".join(lines[2:first_of_5]) + torn)
    rows = fosmc.sweep(spec, out=out)
    assert runs.read_text() == full.replace(original, tampered, 1), "kept runs recomputed, or missing ones differ"
    assert rows == parse(full.replace(original, tampered, 1))
    # Without the changed digit the resumed file is the uninterrupted one, and so are the other files.
    runs.write_text(lines[0] + "".join(lines[1:first_of_5]) + torn)
    fosmc.sweep(spec, out=out)
    assert runs.read_text() == full
    for f in ("summary.md", "sweep.toml"):
        assert (out / f).read_bytes() == (spec.parent / "out" / f).read_bytes(), f


def test_sweep_runs_and_run_reproduce_the_rows(cli):
    spec, expected = cli
    runs = fosmc.sweep_runs(spec)
    assert [r["run"] for r in runs] == list(range(8))
    assert [r["method"] for r in runs] == ["ismc"] * 4 + ["rfismsc"] * 4
    assert runs[5]["values"] == {"controller.beta": 0.6, "controller.sample_time": 0.05}
    rows = parse(expected)
    for r in (runs[0], runs[6]):
        result = fosmc.run(r["config"])
        got = [dict(m, run=r["run"]) for m in result["metrics"]]
        want = [{k: v for k, v in row.items() if k in got[0]} for row in rows if row["run"] == r["run"] and row["joint"]]
        assert got == want
        traj = result["trajectory"]
        assert list(traj) == fosmc.TRAJECTORY_COLUMNS
        assert traj["trial"].dtype.kind == "i" and traj["t"].dtype.kind == "f"
        assert len(traj["t"]) == 2 * 1000
        # max|e| of joint 1 in trial 2 from the trajectory equals the metric.
        e1 = abs(traj["e1"][traj["trial"] == 2]).max()
        assert e1 == result["metrics"][2]["max_abs_e"]
    # A diverged run: the same trial and time as its runs.csv row.
    result = fosmc.run(runs[7]["config"])
    [row] = [row for row in rows if row["run"] == 7]
    assert (result["diverged"]["trial"], result["diverged"]["time"]) == (row["trial"], row["diverged_at"])


def test_run_reports_divergence_with_the_finished_trials():
    result = fosmc.run({"method": "ismc", "trials": 2, "controller": {"trial_length": 1.0, "sample_time": 0.05}})
    assert result["diverged"]["trial"] == 1 and 0 < result["diverged"]["time"] < 1.0
    assert result["metrics"] == []


def test_errors_are_value_errors_with_the_cli_message(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('[axes]\n"controller.beta" = [0.5, 1.5]\n')
    subprocess.run(["cargo", "build", "--release", "--quiet", "-p", "fosmc-report", "--bin", "fosmc"], cwd=REPO, check=True)
    cli = subprocess.run([str(FOSMC), "sweep", "--config", str(bad), "--out", str(tmp_path / "o")], capture_output=True, text=True)
    assert cli.returncode != 0
    message = cli.stderr.strip().removeprefix("error: ")
    assert "controller.beta" in message and "1.5" in message and "(0, 1)" in message
    with pytest.raises(ValueError) as e:
        fosmc.sweep(bad)
    assert str(e.value) == message
    with pytest.raises(ValueError) as e:
        fosmc.sweep_runs({"axes": {"controller.beta": [0.5, 1.5]}})
    assert str(e.value) == message
    with pytest.raises(ValueError, match="betta"):
        fosmc.run({"method": "ismc", "controller": {"betta": 0.5}})
    with pytest.raises(ValueError, match="invalid value for `beta`: 2"):
        fosmc.run({"method": "ismc", "controller": {"beta": 2.0}})
    with pytest.raises(ValueError, match="method"):
        fosmc.run({"trials": 1})


def _counted_during(call) -> tuple[float, float]:
    """Run `call` on this thread while another Python thread counts; returns (counts per second during the
    call, counts per second of the same thread with this one asleep)."""
    ticks = 0
    done = threading.Event()

    def count():
        nonlocal ticks
        while not done.is_set():
            ticks += 1

    # A thread waiting for the GIL asks for it after this interval: 1 ms instead of the default 5 ms, so a
    # call that holds the GIL lets the counter run for at most about a millisecond before it starts.
    interval = sys.getswitchinterval()
    sys.setswitchinterval(1e-3)
    counter = threading.Thread(target=count)
    counter.start()
    try:
        # Its rate alone: this thread sleeps, so the counter holds the GIL the whole time.
        before, start = ticks, time.perf_counter()
        time.sleep(0.2)
        alone = (ticks - before) / (time.perf_counter() - start)
        before, start = ticks, time.perf_counter()
        call()
        elapsed = time.perf_counter() - start
        during = (ticks - before) / elapsed
    finally:
        done.set()
        counter.join()
        sys.setswitchinterval(interval)
    assert elapsed > 0.1, f"the call took only {elapsed:.3f} s: too short to measure"
    return during, alone


def test_the_gil_is_released_while_a_run_computes():
    """A Python thread keeps counting at a good part of its own rate while another thread is inside
    fosmc.run (10 trials of rfismsc, 0.3–0.8 s of Rust): at least a fifth of it (measured 0.37–0.59 in nine
    runs at load average 9 on the 2 cores: the counter then competes for a core, not for the GIL). A call
    that held the GIL would stop the counter but for a switch interval or two around it: the same
    measurement around one that does (`sum` over a range, one C call that never gives the GIL up) must find
    the counter below a tenth of its rate (measured 0.3–3.2 %), so the measurement tells the two apart."""
    during, alone = _counted_during(lambda: fosmc.run({"method": "rfismsc", "trials": 10}))
    assert during > 0.2 * alone, f"the counter ran at {during / alone:.1%} of its rate during fosmc.run"
    held, alone_held = _counted_during(lambda: sum(range(15_000_000)))
    assert held < 0.1 * alone_held, f"the counter ran at {held / alone_held:.1%} of its rate during sum(range)"


@pytest.fixture(scope="module")
def dask_cluster():
    distributed = pytest.importorskip("distributed")
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    client = distributed.Client(cluster)
    yield cluster, client
    client.close()
    cluster.close()


def test_localcluster_sweep_equals_the_cli(cli, dask_cluster, tmp_path):
    spec, expected = cli
    _, client = dask_cluster
    rows = fosmc.sweep(spec, client=client, out=tmp_path / "dask", batch_size=3)
    assert (tmp_path / "dask" / "runs.csv").read_text() == expected
    assert rows == parse(expected)
    assert fosmc.sweep(SPEC_DICT, client=client) == rows


def test_a_worker_killed_mid_sweep_loses_and_duplicates_nothing(cli, dask_cluster, tmp_path):  # noqa: ARG001 (cli builds the binary)
    """SIGKILL the worker process computing the batch: Dask reschedules it (seen by a plugin on the
    scheduler, which a LocalCluster runs in this process), and runs.csv still equals the CLI's."""
    from distributed.diagnostics.plugin import SchedulerPlugin

    cluster, client = dask_cluster
    scheduler = cluster.scheduler
    # The same sweep with 3 s trials, so that its one batch computes long enough (~0.5 s) to be killed.
    spec = tmp_path / "long.toml"
    spec.write_text(SPEC.replace("trial_length = 1.0", "trial_length = 3.0"))
    subprocess.run([str(FOSMC), "sweep", "--no-maps", "--config", str(spec), "--out", str(tmp_path / "cli")], check=True, capture_output=True)
    expected = (tmp_path / "cli" / "runs.csv").read_text()

    class Transitions(SchedulerPlugin):
        def __init__(self):
            self.seen = []

        def transition(self, key, start, finish, *args, **kwargs):
            if "_dask_batch" in str(key):
                self.seen.append((start, finish))

    plugin = Transitions()
    scheduler.add_plugin(plugin, name="fosmc-test-transitions")
    pids = client.run(os.getpid)
    killed = []
    stop = threading.Event()

    def kill_a_busy_worker():
        # All 8 runs in one batch on one worker: kill that worker while it computes.
        while not stop.is_set() and not killed:
            busy = [addr for addr, ws in list(scheduler.workers.items()) if ws.processing and addr in pids]
            if busy:
                os.kill(pids[busy[0]], signal.SIGKILL)
                killed.append(busy[0])
            time.sleep(0.001)

    killer = threading.Thread(target=kill_a_busy_worker)
    killer.start()
    try:
        fosmc.sweep(spec, client=client, out=tmp_path / "kill", batch_size=8)
    finally:
        stop.set()
        killer.join()
        scheduler.remove_plugin(name="fosmc-test-transitions")
    assert killed, "a busy worker was killed during the sweep"
    # The batch it was computing went back from processing, and was computed again elsewhere.
    assert any(start == "processing" and finish != "memory" for start, finish in plugin.seen), plugin.seen
    # Exactly one complete row set per run, identical to the CLI (Store.finish checks completeness too).
    assert (tmp_path / "kill" / "runs.csv").read_text() == expected
    client.wait_for_workers(2, timeout=60)
