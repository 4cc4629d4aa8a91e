"""Controller FMU + plant FMU under a plain fmpy master loop, 10 trials with the SPEC defaults, against
the native library (`fosmc reproduce`'s metrics.csv), for every method.

Tolerances:
- max|e| and max|ė| per trial and joint: exact (0). The FMUs run the same library code on the same
  numbers in the same order as the native experiment, and metrics.csv prints shortest round-trip floats,
  so even the last bit must agree (the brief asks ≤ 1e-12; any difference would be a real divergence).
- RMSE(e): relative 1e-12. numpy sums pairwise, the library left to right; for ~5000 positive terms the
  two orders differ by at most ~n·eps ≈ 5.5e-13 relative.
"""

from __future__ import annotations

import numpy as np
import pytest

from conftest import METHODS, SAMPLES_PER_TRIAL, TRIALS


@pytest.mark.parametrize("method", METHODS)
def test_ten_trials_equal_the_native_numbers(method, open_fmu, loop, trial_max, native_metrics):
    ctrl = open_fmu("controller", f"cosim-ctrl-{method}", {"method": method})
    plant = open_fmu("plant", f"cosim-plant-{method}")
    record = loop(ctrl, plant, 0, TRIALS * SAMPLES_PER_TRIAL)
    trials = record[:, -1].astype(int)
    assert list(np.unique(trials)) == list(range(1, TRIALS + 1))
    assert all(np.count_nonzero(trials == k) == SAMPLES_PER_TRIAL for k in range(1, TRIALS + 1))
    for joint in (1, 2):
        e_max = trial_max(record, f"e{joint}")
        de_max = trial_max(record, f"de{joint}")
        for trial in range(1, TRIALS + 1):
            native = native_metrics[(method, trial, joint)]
            assert e_max[trial] == native["max_abs_e"], (method, trial, joint, e_max[trial], native["max_abs_e"])
            assert de_max[trial] == native["max_abs_de"], (method, trial, joint)
            e = record[trials == trial, 1 + joint]
            rmse = float(np.sqrt(np.mean(e * e)))
            assert rmse == pytest.approx(native["rmse_e"], rel=1e-12, abs=0), (method, trial, joint)
    # The paper's claim (c) as the loop shows it: the last trial tracks better than the first.
    assert trial_max(record, "e1")[TRIALS] < trial_max(record, "e1")[1]
