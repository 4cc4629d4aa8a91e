"""Figures of merit of the sweep (README): runs per second with the default trial settings (10 trials
of 5 s at 1 ms), measured side by side in one process — `fosmc sweep` (CLI, all cores), `fosmc.sweep`
(Python, all cores) and `fosmc.sweep` on a Dask LocalCluster of 2 single-threaded worker processes —
plus the Python path's overhead over the CLI. Each path runs the same sweep `--repeat` times (fresh
output directories), interleaved, and the best time counts; all runs.csv files must be byte-identical.

    cargo build --release -p fosmc-report --bin fosmc && make python-module
    tests/.venv/bin/python tests/bench_sweep.py [--points 4] [--repeat 3]
"""

from __future__ import annotations

import argparse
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
    best = {name: float("inf") for name in paths}
    files = set()
    for k in range(args.repeat):
        for i, (name, go) in enumerate(paths.items()):
            out = root / f"{i}-{k}"
            t = time.perf_counter()
            go(out)
            best[name] = min(best[name], time.perf_counter() - t)
            files.add((out / "runs.csv").read_bytes())
    client.close()
    cluster.close()
    assert len(files) == 1, "the three paths wrote different runs.csv files"
    n = len(runs)
    base = best["CLI `fosmc sweep` (2 threads)"]
    print(f"{n} runs (6 methods × {args.points} values of controller.beta, 10 trials × 5 s each), best of {args.repeat}:\n")
    print("| path | wall time [s] | runs/s | vs CLI |\n|---|---|---|---|")
    for name, t in best.items():
        print(f"| {name} | {t:.3f} | {n / t:.2f} | {100 * (t / base - 1):+.1f} % |")
    print(f"\nLocalCluster start-up (not included): {startup:.2f} s; every runs.csv byte-identical.")


if __name__ == "__main__":
    main()
