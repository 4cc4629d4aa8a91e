"""What reading ahead costs in fmpy: the controller FMU driven in both orders of one sample, side by side.

``set, step, read`` (a Gauss–Seidel master: fmi2SetReal, fmi2DoStep, fmi2GetReal) against ``read ahead``
(fmpy's container FMU: fmi2SetReal, fmi2GetReal — the sample's outputs computed before the step —, then
fmi2DoStep, which commits it), on the same plant states: one closed loop with the plant FMU records them,
then two controller instances replay them, alternating the orders ROUNDS times (the fastest run of each
counts). The outputs of the two orders must be bit-identical. Default: rfismsc, full-memory
Grünwald–Letnikov, 2 trials of 5 s.

Measured side by side (load ≈ 2, fastest of 3, two runs): set, step, read 3.4–3.5 µs/sample, read ahead
3.7 µs (1.07–1.10×); the FMU that kept a copy of the controller before each sample read ahead and rewound to
it: 3.4 µs against 10.7–10.9 µs (3.15×).

    tests/.venv/bin/python tests/bench_read_ahead.py [--method rfismsc] [--trials 2] [--rounds 2] [--fmu-dir DIR]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

import cosim

INPUTS = ("q1", "q2", "dq1", "dq2")
OUTPUTS = ("tau1", "tau2", "e1", "e2", "s1", "s2")


def plant_states(controller_fmu: Path, plant_fmu: Path, method: str, trials: int) -> np.ndarray:
    """The plant states of a closed loop (set, step, read), one per sample."""
    ctl = cosim.Fmu(controller_fmu, "record-controller", {"method": method})
    plant = cosim.Fmu(plant_fmu, "record-plant")
    try:
        h = ctl.get_real("sample_time")
        n = trials * int(ctl.get_integer("samples_per_trial"))
        c_in, c_out, p_out, p_in = ctl.port(INPUTS), ctl.port(OUTPUTS), plant.port(INPUTS), plant.port(("tau1", "tau2"))
        states = np.empty((n, 4))
        for k in range(n):
            states[k] = plant.get(p_out)
            c_in.values[:] = states[k]
            ctl.put(c_in)
            ctl.do_step(k * h, h)
            p_in.values[:] = ctl.get(c_out)[:2]
            plant.put(p_in)
            plant.do_step(k * h, h)
        return states
    finally:
        ctl.close()
        plant.close()


def replay(controller_fmu: Path, method: str, states: np.ndarray, read_ahead: bool) -> tuple[float, np.ndarray]:
    """Seconds per sample, and every sample's outputs, of one instance fed `states` in one order."""
    ctl = cosim.Fmu(controller_fmu, f"replay-{read_ahead}", {"method": method})
    try:
        h = ctl.get_real("sample_time")
        c_in, c_out = ctl.port(INPUTS), ctl.port(OUTPUTS)
        out = np.empty((len(states), len(OUTPUTS)))
        start = time.perf_counter()
        for k, x in enumerate(states):
            c_in.values[:] = x
            ctl.put(c_in)
            if read_ahead:
                out[k] = ctl.get(c_out)
                ctl.do_step(k * h, h)
            else:
                ctl.do_step(k * h, h)
                out[k] = ctl.get(c_out)
        return (time.perf_counter() - start) / len(states), out
    finally:
        ctl.close()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--method", default="rfismsc")
    ap.add_argument("--trials", type=int, default=2)
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--fmu-dir", type=Path, default=cosim.FMU_DIR)
    args = ap.parse_args()
    controller, plant = args.fmu_dir / "fosmc_controller.fmu", args.fmu_dir / "fosmc_plant.fmu"
    states = plant_states(controller, plant, args.method, args.trials)
    best = {False: float("inf"), True: float("inf")}
    outputs = {}
    for _ in range(args.rounds):
        for ahead in (False, True):
            t, outputs[ahead] = replay(controller, args.method, states, ahead)
            best[ahead] = min(best[ahead], t)
    identical = outputs[False].view(np.uint64).tolist() == outputs[True].view(np.uint64).tolist()
    print(f"{controller}: {args.method}, {len(states)} samples, fastest of {args.rounds}")
    print(f"set, step, read: {best[False] * 1e6:.2f} µs/sample")
    print(f"read ahead:      {best[True] * 1e6:.2f} µs/sample")
    print(f"ratio:           {best[True] / best[False]:.3f}")
    print(f"outputs bit-identical in both orders: {identical}")
    if not identical:
        raise SystemExit(1)


if __name__ == "__main__":
    main()
