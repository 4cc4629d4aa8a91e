"""Controller FMU + plant FMU inside third-party FMU containers, wired the way each tool wires by default,
against the native closed loop (`fosmc simulate`: 10 trials, SPEC defaults), for every method.

The containers (both FMI 2.0 Co-Simulation FMUs themselves, run by `fmpy.simulate_fmu` at the sample time):

- **fmpy's container FMU** (`fmpy.container_fmu`, default settings: `parallelDoStep=False`). Its `doStep`
  steps every component, then walks the connections in the order given, getting each source and setting
  each destination (and once at `exitInitializationMode`). Listed plant → controller first, the controller
  gets q(t_n) and — through its direct feedthrough — the plant reads the torque of the sample at t_n before
  either steps again: the loop is the SPEC's.
- **fmu-manipulation-toolbox's container, `sequential` mode**: the FMUs step one after the other in the
  order they were embedded (controller, then plant), each one's inputs set just before its `doStep` from the
  outputs just read from the previous ones. The SPEC's loop too, feedthrough or not.
- **fmu-manipulation-toolbox's container, default schedule** (parallel, mono- or multi-threaded): it sets
  every input from a buffer, steps every FMU, then reads every output into the buffer. The torque the plant
  gets at t_n was read after the controller's step at t_(n-1), before q(t_n) existed: a one-sample delay that
  no FMU can avoid. The test measures it and checks that it is exactly that delay.

fmpy 0.3.32's container builder writes the FMI 2 type name `Real` for a connection between FMI 2 FMUs, which
its own runtime refuses (`unknown variant Real, expected Float64`), and numbers the container's variables
from 0 while the runtime reserves value reference 0 for time: `fmpy_container` passes the connectors as
`Float64` and declares `time` first. `method` is an Integer of the controller (fmpy's runtime has no
Enumeration type at all), exposed as an Integer of each container.

Tolerances: q within 1e-12 rad (the brief's bound; the FMUs run the same code on the same numbers in the
same order as the native loop, so in practice the difference is 0); torque within 1e-9 N·m at the sample it
belongs to.
"""

from __future__ import annotations

from pathlib import Path

import fmpy
import numpy as np
import pytest

from conftest import DT, FMU_DIR, METHODS, SAMPLES_PER_TRIAL, TRIALS, fmpy_container, items_of, lagged_loop, toolbox_container

STATE = ("q1", "q2", "dq1", "dq2")
TORQUE = ("tau1", "tau2")
STOP = TRIALS * SAMPLES_PER_TRIAL * DT
TOL_Q = 1e-12
TOL_TAU = 1e-9


# --------------------------------------------------------------------------------------------------
# The native loop and the containers
# --------------------------------------------------------------------------------------------------

@pytest.fixture(scope="session")
def containers(fmu_paths, tmp_path_factory) -> dict[str, Path]:
    root = tmp_path_factory.mktemp("containers")
    return {
        "fmpy": fmpy_container(root / "fmpy_loop.fmu", fmu_paths["controller"], fmu_paths["plant"], STOP, [("method", 1)]),
        "toolbox-sequential": toolbox_container(root / "toolbox_sequential.fmu", sequential=True),
        "toolbox-default": toolbox_container(root / "toolbox_default.fmu", sequential=False),
        "toolbox-mt": toolbox_container(root / "toolbox_mt.fmu", sequential=False, mt=True),
    }


def method_number(descriptions, method: str) -> int:
    """The controller's number for `method`, read from its modelDescription (never typed in)."""
    return items_of(next(v for v in descriptions["controller"].modelVariables if v.name == "method"))[method]


def run(container: Path, method: int):
    """50 s (10 trials) of the container under fmpy's co-simulation master, one row per sample time. A logger
    of our own is passed so that fmpy registers it with its (process-wide) native logger proxy: without one,
    the proxy may still point at the logger of an instance an earlier test freed."""
    messages = []

    def log(_env, _name, status, _category, message):
        messages.append((status, message.decode(errors="replace")))

    r = fmpy.simulate_fmu(str(container), stop_time=STOP, output_interval=DT, start_values={"method": method},
                          output=["q1", "q2", *TORQUE], logger=log)
    assert len(r) == TRIALS * SAMPLES_PER_TRIAL + 1
    # Status 3 (fmi2Error) or worse from an FMU inside would have stopped the run; the container's own
    # start-up chatter is logged at lower levels.
    assert not [m for s, m in messages if s >= 3 and "fosmc" in m], messages
    return r


def max_abs_dq(r, nat) -> float:
    n = len(nat)
    return max(float(np.max(np.abs(r[j][:n] - nat[j]))) for j in ("q1", "q2"))


def assert_native_loop(container: str, method: str, containers, descriptions, native, torque_lag: int):
    """The container's run equals `fosmc simulate`: q within TOL_Q at every sample; the container's torque
    output `torque_lag` samples after the native sample it belongs to, within TOL_TAU."""
    nat = native(method)
    r = run(containers[container], method_number(descriptions, method))
    dq = max_abs_dq(r, nat)
    assert dq <= TOL_Q, f"{method}: {container} container max|dq| = {dq:.3e} rad vs fosmc simulate"
    n = len(nat)
    for j, u in zip(TORQUE, ("u1", "u2")):
        dtau = float(np.max(np.abs(r[j][torque_lag:n + torque_lag] - nat[u])))
        assert dtau <= TOL_TAU, f"{method}: {container} {j} differs by {dtau:.3e} N.m from the native sample"
    return r


# --------------------------------------------------------------------------------------------------
# The tests
# --------------------------------------------------------------------------------------------------

@pytest.mark.parametrize("method", METHODS)
def test_fmpy_container_runs_the_native_loop(method, containers, descriptions, native):
    # After the exchange at t_n the controller's outputs are the sample at t_n (direct feedthrough).
    assert_native_loop("fmpy", method, containers, descriptions, native, torque_lag=0)


@pytest.mark.parametrize("method", METHODS)
def test_toolbox_sequential_container_runs_the_native_loop(method, containers, descriptions, native):
    # The toolbox copies an FMU's outputs right after its doStep, so the container's tau at t_n is the torque
    # held over [t_(n-1), t_n); at t_0 it is the sample at t_0, read in initialization mode (feedthrough).
    r = assert_native_loop("toolbox-sequential", method, containers, descriptions, native, torque_lag=1)
    assert all(r[j][0] == native(method)[u][0] for j, u in zip(TORQUE, ("u1", "u2")))


def delayed_loop(open_fmu, method: str, steps: int) -> np.ndarray:
    """The Jacobi loop the toolbox's default schedule runs, written out (`lagged_loop` with the torque one
    sample late: the toolbox reads every output once after initialization, and the feedthrough gives the
    sample at t_0). Returns q1, q2 per sample."""
    ctrl = open_fmu("controller", f"delayed-ctrl-{method}", {"method": method})
    plant = open_fmu("plant", f"delayed-plant-{method}")
    return lagged_loop(ctrl, plant, steps, lag=1)[:, :2]


@pytest.mark.parametrize("schedule", ["toolbox-default", "toolbox-mt"])
def test_toolbox_default_schedule_delays_the_torque_by_one_sample(schedule, containers, descriptions, native,
                                                                 open_fmu):
    """What a buffer-then-exchange master does to the loop: the numbers are exactly those of the loop with the
    torque one sample late, and they differ from the SPEC's loop by the amount the README states."""
    method = "ismc"
    nat = native(method)
    r = run(containers[schedule], method_number(descriptions, method))
    n = len(nat)
    delayed = delayed_loop(open_fmu, method, n)
    d_delayed = float(np.max(np.abs(np.column_stack([r["q1"][:n], r["q2"][:n]]) - delayed)))
    assert d_delayed <= TOL_Q, f"{schedule}: differs from the one-sample-delay loop by {d_delayed:.3e} rad"
    dq = max_abs_dq(r, nat)
    print(f"{schedule}: max|dq| against fosmc simulate (ismc, 10 trials) = {dq:.3e} rad")
    # The delay is visible (README: 7.5e-4 rad for ismc), not a rounding effect.
    assert 1e-4 < dq < 1e-2, dq
