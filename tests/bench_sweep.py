"""Figures of merit of the sweep (README): runs per second with the default trial settings (10 trials
of 5 s at 1 ms), measured side by side in one process — `fosmc sweep` (CLI, all cores), `fosmc.sweep`
(Python, all cores) and `fosmc.sweep` on a Dask LocalCluster of 2 single-threaded worker processes —
plus the Python path's overhead over the CLI. Each path runs the same sweep `--repeat` times (fresh
output directories), interleaved, and the best time counts; all runs.csv files must be byte-identical.

Besides wall time it reports the CPU time each path used (getrusage: the CLI child; this process for
the local Python path; this process, which hosts the LocalCluster's scheduler, plus both workers for
Dask): on a machine shared with other work, wall time measures the machine's load as much as the code,
CPU time much less so.

    cargo build --release -p fosmc-report --bin fosmc && make python-module
    tests/.venv/bin/python tests/bench_sweep.py [--points 4] [--repeat 3]
"""

from __future__ import annotations

import argparse
import os
import resource
import subprocess
import tempfile
import time
from pathlib import Path

import fosmc

REPO = Path(__file__).resolve().parent.parent
FOSMC = REPO / "target" / "release" / "fosmc"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--points", type=int, default=4, help="values of controller.beta (runs = 6 × points)")
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    from distributed import Client, LocalCluster

    root = Path(tempfile.mkdtemp(prefix="fosmc-bench-"))
    spec = root / "sweep.toml"
    spec.write_text(f'[axes]\n"controller.beta" = {{ linspace = [0.5, 0.8, {args.points}] }}\n')
    runs = fosmc.sweep_runs(spec)
    start = time.perf_counter()
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    client = Client(cluster)
    startup = time.perf_counter() - start

    def cli(out: Path) -> None:
        subprocess.run([str(FOSMC), "sweep", "--no-maps", "--config", str(spec), "--out", str(out)], check=True, capture_output=True)

    paths = {
        "CLI `fosmc sweep` (2 threads)": cli,
        "Python `fosmc.sweep` (2 threads)": lambda out: fosmc.sweep(spec, out=out),
        "Python `fosmc.sweep`, LocalCluster(2)": lambda out: fosmc.sweep(spec, client=client, out=out),
    }
    def cpu(dask: bool) -> float:
        """CPU seconds so far of this process and its waited-for children (and of the Dask workers)."""
        total = 0.0
        for who in (resource.RUSAGE_SELF, resource.RUSAGE_CHILDREN):
            r = resource.getrusage(who)
            total += r.ru_utime + r.ru_stime
        if dask:
            usage = client.run(lambda: sum(resource.getrusage(resource.RUSAGE_SELF)[:2]))
            total += sum(usage.values())
        return total

    best = {name: float("inf") for name in paths}
    best_cpu = {name: float("inf") for name in paths}
    files = set()
    for k in range(args.repeat):
        for i, (name, go) in enumerate(paths.items()):
            out = root / f"{i}-{k}"
            dask = "LocalCluster" in name
            c, t = cpu(dask), time.perf_counter()
            go(out)
            best[name] = min(best[name], time.perf_counter() - t)
            best_cpu[name] = min(best_cpu[name], cpu(dask) - c)
            files.add((out / "runs.csv").read_bytes())
    client.close()
    cluster.close()
    assert len(files) == 1, "the three paths wrote different runs.csv files"
    n = len(runs)
    base = best["CLI `fosmc sweep` (2 threads)"]
    base_cpu = best_cpu["CLI `fosmc sweep` (2 threads)"]
    load = os.getloadavg()[0]
    print(f"{n} runs (6 methods × {args.points} values of controller.beta, 10 trials × 5 s each), best of {args.repeat}, load average {load:.1f}:\n")
    print("| path | wall [s] | runs/s | wall vs CLI | CPU [s] | CPU ms per run | CPU vs CLI |\n|---|---|---|---|---|---|---|")
    for name, t in best.items():
        c = best_cpu[name]
        print(f"| {name} | {t:.3f} | {n / t:.2f} | {100 * (t / base - 1):+.1f} % | {c:.3f} | {1000 * c / n:.1f} | {100 * (c / base_cpu - 1):+.1f} % |")
    print(f"\nLocalCluster start-up (not included): {startup:.2f} s; every runs.csv byte-identical.")


if __name__ == "__main__":
    main()
