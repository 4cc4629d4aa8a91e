"""Every FMU on any master's clock: communication steps on the grid (1 ms), finer ones that divide it
(0.5, 0.25, 0.1 ms), one that does not (0.3 ms) and a coarser one (2 ms); stop times that are no multiple
of a trial (2 s, 7.3 s) or are (10 s); masters that accumulate their time (`t += h`, OMSimulator's way:
a last step of ~1e-13 s to reach the stop time) or ask for targets `(n+1)·h`; fmpy's `simulate_fmu`,
fmpy's container FMU and fmu-manipulation-toolbox's container.

What each FMU promises (the glue's clock, `fmu/glue/src/clock.rs`):
- a plant integrates exactly the step it is given, in RK4 steps (MuJoCo: `mj_step`s) cut at its grid
  points, so a master at Δ/m runs the plant as `fosmc simulate` does with `[plant] substeps = m`;
- a controller samples at its grid points only (at the first communication point at or after each) and
  holds its outputs in between.

Tolerances: on the 1 ms grid the loops are today's, bit for bit (0). At Δ/m the loops equal the native run
with `substeps = m` within 1e-12 rad: the same RK4 steps in the same order, whose step lengths and start
times the FMU derives from the master's times (a few ulps apart from the native j·Δ/m), which moves the
last bits of q by ~1e-16 per sample; 1e-12 bounds that over 10⁴ samples with a margin of the chaos of the
switching methods (not used here: ismc and rfismsc are compared, whose loops do not amplify it).
"""

from __future__ import annotations

import math
import subprocess
from pathlib import Path

import fmpy
import numpy as np
import pytest
from fmpy import read_model_description
from fmpy.fmi2 import FMU2Slave

from conftest import DT, FOSMC, _cargo, capturing_callbacks, fmpy_container, items_of, toolbox_container

#: Master steps [s]: on the grid, three divisors, no divisor, coarser.
STEPS = (1e-3, 0.5e-3, 0.25e-3, 0.1e-3, 0.3e-3, 2e-3)
#: The divisors of the sample time and their m (Δ = m · h).
SUBSTEPS = {1e-3: 1, 0.5e-3: 2, 0.25e-3: 4, 0.1e-3: 10}
STATE = ("q1", "q2", "dq1", "dq2")
TORQUE = ("tau1", "tau2")
TRIAL = 5.0
TOL_Q = 1e-12


def errors_of(messages) -> list[str]:
    return [m for s, _, m in messages if s >= 3]


def simulate(path: Path, stop: float, h: float, **kw):
    """`fmpy.simulate_fmu` with a logger of ours (fmpy's process-wide logger proxy otherwise may point at a
    freed instance's); returns the result and the messages (status, category, text)."""
    messages = []

    def log(_env, _name, status, category, message):
        messages.append((status, category.decode(errors="replace"), message.decode(errors="replace")))

    r = fmpy.simulate_fmu(str(path), stop_time=stop, output_interval=h, logger=log, **kw)
    return r, messages


@pytest.fixture(scope="module")
def native(tmp_path_factory):
    """`native(method, m, trials)` → `fosmc simulate` with `[plant] substeps = m` as one array per column,
    row n the sample at t_n = n·Δ (q before the step, u held over [t_n, t_n+1))."""
    _cargo("build", "--release", "--quiet", "-p", "fosmc-report", "--bin", "fosmc")
    out = tmp_path_factory.mktemp("native")
    cache = {}

    def get(method: str, m: int, trials: int):
        key = (method, m, trials)
        if key not in cache:
            cfg = out / f"substeps{m}.toml"
            cfg.write_text(f"[plant]\nsubsteps = {m}\n")
            path = out / f"{method}_{m}_{trials}.csv"
            subprocess.run([str(FOSMC), "simulate", "--method", method, "--trials", str(trials), "--config", str(cfg),
                            "--out", str(path)], check=True, capture_output=True)
            cache[key] = np.genfromtxt(path, delimiter=",", names=True)
        return cache[key]

    return get


@pytest.fixture(scope="module")
def fmus(fmu_paths, mujoco_fmu, tmp_path_factory) -> dict[str, Path]:
    return {"controller": fmu_paths["controller"], "plant": fmu_paths["plant"], "mujoco": mujoco_fmu}


def declares_variable_steps(path: Path) -> bool:
    return read_model_description(str(path)).coSimulation.canHandleVariableCommunicationStepSize


def test_every_fmu_declares_variable_communication_steps(fmus):
    assert all(declares_variable_steps(p) for p in fmus.values())


# --------------------------------------------------------------------------------------------------
# Each FMU alone in fmpy's simulate_fmu
# --------------------------------------------------------------------------------------------------

def sample_points(stop: float, h: float) -> list[float]:
    """The communication points fmpy's master visits before `stop` (start + n·h, and the stop time last)."""
    n = math.ceil(stop / h - 1e-9)
    return [k * h for k in range(n)]


@pytest.mark.parametrize("h", STEPS, ids=lambda h: f"{h * 1e3:g}ms")
def test_the_controller_alone_samples_at_its_grid_points_only(fmus, h):
    """With nothing connected (q = 0) the torque of the sine reference changes at every sample: the
    recorded torque changes exactly after the communication points at which a sample is due."""
    stop = 7.3
    r, messages = simulate(fmus["controller"], stop, h, output=list(TORQUE))
    assert not errors_of(messages), errors_of(messages)
    assert math.isclose(r["time"][-1], stop, abs_tol=1e-9)
    # Row i + 1 holds the outputs after the step from communication point i.
    changed = {i for i in range(len(r) - 1) if r["tau1"][i + 1] != r["tau1"][i] or r["tau2"][i + 1] != r["tau2"][i]}
    points = sample_points(stop, h)
    grid = [k * DT for k in range(int(round(stop / DT)))]
    if h <= DT:
        # The first communication point at or after each grid point (tolerance: the FMU's 1e-6 Δ).
        due = {next(i for i, t in enumerate(points) if t >= t_k - 1e-9) for t_k in grid}
    else:
        # Coarser: every step runs samples.
        due = set(range(len(points)))
    # The first sample's torque may equal the start value only by accident: the start is 0.
    assert changed == due, (sorted(changed - due)[:5], sorted(due - changed)[:5])
    # A coarser step is said once under logStatusWarning (always sent); no other step warns.
    undersampled = [m for _, c, m in messages if c == "logStatusWarning" and "undersampled" in m]
    assert len(undersampled) == (1 if h > DT else 0), undersampled


@pytest.fixture(scope="module")
def arm_controller(mujoco_fmu, tmp_path_factory) -> Path:
    """The controller FMU of the six-joint gallery arm (its sample time: the MJCF's 1 ms timestep)."""
    from conftest import MUJOCO_LIB, MUJOCO_PACKAGER, REPO

    out = tmp_path_factory.mktemp("arm") / "six_controller.fmu"
    subprocess.run([str(MUJOCO_PACKAGER), "--controller", "--mjcf", str(REPO / "models" / "six_joint_arm.xml"), "--out",
                    str(out), "--mujoco-dir", str(MUJOCO_LIB)], check=True, capture_output=True)
    return out


@pytest.mark.parametrize("h", STEPS, ids=lambda h: f"{h * 1e3:g}ms")
def test_the_arm_controller_alone_samples_at_its_grid_points_only(arm_controller, h):
    """The n-joint controller FMU keeps the same clock: its first joint's torque changes after exactly the
    communication points at which a sample is due (every step when the step is coarser)."""
    stop = 2.3
    r, messages = simulate(arm_controller, stop, h, output=["tau_base_yaw"])
    assert not errors_of(messages), errors_of(messages)
    assert math.isclose(r["time"][-1], stop, abs_tol=1e-9)
    changed = {i for i in range(len(r) - 1) if r["tau_base_yaw"][i + 1] != r["tau_base_yaw"][i]}
    points = sample_points(stop, h)
    grid = [k * DT for k in range(int(round(stop / DT)))]
    due = {next(i for i, t in enumerate(points) if t >= t_k - 1e-9) for t_k in grid} if h <= DT else set(range(len(points)))
    assert changed == due, (sorted(changed - due)[:5], sorted(due - changed)[:5])


@pytest.mark.parametrize("kind", ("plant", "mujoco"))
@pytest.mark.parametrize("h", STEPS, ids=lambda h: f"{h * 1e3:g}ms")
def test_a_plant_alone_integrates_any_step_and_restarts_on_its_grid(fmus, kind, h):
    """No error at any step or stop time; the trial restart happens at the grid time of the boundary
    (5 s) whatever the master's steps; a coarser master on the grid (2 ms) is the 1 ms run bit for bit."""
    stop = 7.3
    r, messages = simulate(fmus[kind], stop, h, output=list(STATE))
    assert not errors_of(messages), errors_of(messages)
    assert math.isclose(r["time"][-1], stop, abs_tol=1e-9)
    md = read_model_description(str(fmus[kind]))
    start = {v.name: float(v.start) for v in md.modelVariables if v.name in ("q1_0", "q2_0", "dq1_0", "dq2_0")}
    at_boundary = np.flatnonzero(np.isclose(r["time"], TRIAL, rtol=0, atol=1e-9))
    if h != 0.3e-3:
        assert len(at_boundary) == 1
        i = at_boundary[0]
        assert [r[n][i] for n in STATE] == [start[f"{n}_0"] for n in STATE], "restarted at 5 s"
    else:
        # 5 s is no communication point: the first one after it is 0.2 ms into the new trial.
        i = int(np.searchsorted(r["time"], TRIAL))
        assert abs(r["q1"][i] - start["q1_0"]) < 1e-2 and abs(r["q2"][i] - start["q2_0"]) < 1e-2
    if h == 2e-3:
        fine, _ = simulate(fmus[kind], stop, 1e-3, output=list(STATE))
        for n in STATE:
            assert np.array_equal(r[n], fine[n][::2]), n


@pytest.mark.parametrize("stop", (2.0, 7.3, 10.0))
def test_stop_times_that_are_no_multiple_of_a_trial(fmus, stop):
    for kind, path in fmus.items():
        r, messages = simulate(path, stop, DT, output=["q1"] if kind != "controller" else ["tau1"])
        assert not errors_of(messages), (kind, errors_of(messages))
        assert math.isclose(r["time"][-1], stop, abs_tol=1e-9)


# --------------------------------------------------------------------------------------------------
# Closed loops: Gauss–Seidel masters in Python, and the containers
# --------------------------------------------------------------------------------------------------

class Instance:
    """One FMU instance through fmpy's FMU2Slave, with its messages."""

    def __init__(self, path: Path, root: Path, name: str, parameters: dict | None = None):
        self.md = read_model_description(str(path))
        d = root / f"{path.stem}-{name}"
        if not d.exists():
            fmpy.extract(str(path), unzipdir=str(d))
        self.fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=str(d), modelIdentifier=self.md.coSimulation.modelIdentifier,
                             instanceName=name)
        self.messages = []
        self.callbacks = capturing_callbacks(self.messages)
        self.fmu.instantiate(callbacks=self.callbacks)
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.var = {v.name: v for v in self.md.modelVariables}
        for k, v in (parameters or {}).items():
            if self.var[k].type == "Integer":
                self.fmu.setInteger([self.vr[k]], [v])
            else:
                self.fmu.setReal([self.vr[k]], [v])

    def start(self, stop: float):
        self.fmu.setupExperiment(startTime=0.0, stopTime=stop)
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()

    def vrs(self, names):
        return [self.vr[n] for n in names]

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


def method_number(controller: Path, method: str) -> int:
    md = read_model_description(str(controller))
    return items_of(next(v for v in md.modelVariables if v.name == "method"))[method]


def gauss_seidel(controller: Path, plant: Path, root: Path, method: str, h: float, stop: float, clock: str):
    """Controller then plant at every communication point: q(t) → controller, doStep, τ → plant, doStep.
    `clock = "accumulate"`: t += h and a last step of whatever remains to the stop time (OMSimulator);
    `"targets"`: each step asks for the target (n+1)·h (t_(n+1) - t_n as the step). Returns the times and
    q at each communication point, the torque after each controller step, and both FMUs' messages."""
    c = Instance(controller, root, f"c-{method}-{clock}-{h}", {"method": method_number(controller, method)})
    p = Instance(plant, root, f"p-{method}-{clock}-{h}")
    c.start(stop)
    p.start(stop)
    x_p, x_c, tau_c, tau_p = p.vrs(STATE), c.vrs(STATE), c.vrs(TORQUE), p.vrs(TORQUE)
    times, qs, taus = [], [], []
    t, n = 0.0, 0
    while True:
        if clock == "accumulate":
            step = h if t + h <= stop + 1e-12 * stop else stop - t
            if step <= 0.0:
                break
        else:
            if math.isclose(n * h, stop, rel_tol=0, abs_tol=1e-12) or n * h > stop:
                break
            step = min((n + 1) * h, stop) - t
        x = p.fmu.getReal(x_p)
        times.append(t)
        qs.append(x)
        c.fmu.setReal(x_c, x)
        c.fmu.doStep(t, step)
        tau = c.fmu.getReal(tau_c)
        taus.append(tau)
        p.fmu.setReal(tau_p, tau)
        p.fmu.doStep(t, step)
        n += 1
        t = t + step if clock == "accumulate" else min(n * h, stop)
        if clock == "accumulate" and stop - t < 1e-12 * stop and stop - t <= 0.0:
            break
    messages = c.messages + p.messages
    c.close()
    p.close()
    return np.array(times), np.array(qs), np.array(taus), messages


def on_grid(times: np.ndarray) -> np.ndarray:
    """Indices of the communication points that are grid points (multiples of Δ within 1e-9 s)."""
    k = np.round(times / DT)
    return np.flatnonzero(np.abs(times - k * DT) <= 1e-9)


def compare_with_native(times, qs, nat, tol: float) -> float:
    """max |Δq| at the grid points against the native run's samples (row n = t_n = n·Δ)."""
    idx = on_grid(times)
    n = np.round(times[idx] / DT).astype(int)
    keep = n < len(nat)
    idx, n = idx[keep], n[keep]
    worst = 0.0
    for j, name in enumerate(STATE):
        worst = max(worst, float(np.max(np.abs(qs[idx, j] - nat[name][n]))))
    assert worst <= tol, f"max |Δq| = {worst:.3e} rad > {tol:g}"
    return worst


@pytest.mark.parametrize("clock", ("accumulate", "targets"))
@pytest.mark.parametrize("h", (1e-3, 0.5e-3, 0.1e-3), ids=lambda h: f"{h * 1e3:g}ms")
@pytest.mark.parametrize("plant", ("plant", "mujoco"))
def test_gauss_seidel_masters_run_the_native_loop(fmus, native, tmp_path_factory, plant, h, clock):
    """10 s (two trials) of rfismsc: on the 1 ms grid the native loop bit for bit, at Δ/m the native loop
    with m plant sub-steps per sample within 1e-12 rad; the torque changes only after a grid point; the
    run ends without an error (the accumulating master's last step is a ~1e-13 s remainder)."""
    root = tmp_path_factory.mktemp("gs")
    stop = 2 * TRIAL
    times, qs, taus, messages = gauss_seidel(fmus["controller"], fmus[plant], root, "rfismsc", h, stop, clock)
    assert not errors_of(messages), errors_of(messages)[:3]
    m = SUBSTEPS[h]
    nat = native("rfismsc", m, 2)
    worst = compare_with_native(times, qs, nat, 0.0 if m == 1 and plant == "plant" else TOL_Q)
    print(f"{plant} {clock} h = {h}: max |Δq| = {worst:.3e} rad vs native substeps = {m}")
    # The torque after a step changes only when that step started at a grid point.
    changes = np.flatnonzero(np.any(taus[1:] != taus[:-1], axis=1)) + 1
    grid = set(on_grid(times).tolist())
    assert set(changes.tolist()) <= grid


@pytest.mark.parametrize("stop", (2.0, 7.3))
def test_an_accumulating_master_reaches_any_stop_time(fmus, tmp_path_factory, stop):
    root = tmp_path_factory.mktemp("stop")
    times, qs, taus, messages = gauss_seidel(fmus["controller"], fmus["mujoco"], root, "ismc", DT, stop, "accumulate")
    assert not errors_of(messages), errors_of(messages)[:3]
    assert len(times) >= round(stop / DT)


@pytest.mark.parametrize("h", STEPS, ids=lambda h: f"{h * 1e3:g}ms")
def test_fmpy_container_on_any_step(fmus, native, tmp_path_factory, h):
    """fmpy's container FMU (default settings, plant → controller connections first) stepped at h, under
    simulate_fmu, 10 s of ismc: at Δ/m the native loop with m sub-steps (bit for bit at 1 ms); at 0.3 and
    2 ms no error and a loop that still tracks."""
    root = tmp_path_factory.mktemp("container")
    # The container itself takes fixed steps only: a stop time on its grid (10 s is none of 0.3 ms's).
    stop = 2 * TRIAL if h != 0.3e-3 else 9.9
    container = fmpy_container(root / "loop.fmu", fmus["controller"], fmus["plant"], stop,
                               [("method", method_number(fmus["controller"], "ismc"))], step=h)
    r, messages = simulate(container, stop, h, output=["q1", "q2", *TORQUE])
    assert not [m for s, _, m in messages if s >= 3 and "fosmc" in m], messages[:3]
    assert math.isclose(r["time"][-1], stop, abs_tol=1e-9)
    times = r["time"]
    if h in SUBSTEPS:
        nat = native("ismc", SUBSTEPS[h], 2)
        idx = on_grid(times)
        n = np.round(times[idx] / DT).astype(int)
        keep = n < len(nat)
        worst = max(float(np.max(np.abs(r[j][idx[keep]] - nat[j][n[keep]]))) for j in ("q1", "q2"))
        print(f"fmpy container h = {h}: max |Δq| = {worst:.3e} rad vs native substeps = {SUBSTEPS[h]}")
        assert worst <= (0.0 if h == DT else TOL_Q), worst
    else:
        nat = native("ismc", 1, 2)
        idx = on_grid(times)
        n = np.round(times[idx] / DT).astype(int)
        keep = n < len(nat)
        worst = max(float(np.max(np.abs(r[j][idx[keep]] - nat[j][n[keep]]))) for j in ("q1", "q2"))
        # Sampled late (0.3 ms) or undersampled (2 ms): the loop moves, but still tracks the sine.
        print(f"fmpy container h = {h}: max |Δq| = {worst:.3e} rad vs the native 1 ms loop")
        assert worst < 0.05, worst


def test_toolbox_container_at_half_the_sample_time(fmus, native, tmp_path_factory):
    """fmu-manipulation-toolbox's container, sequential schedule (controller, then plant), at 0.5 ms: the
    native loop with 2 sub-steps within 1e-12 rad."""
    root = tmp_path_factory.mktemp("toolbox")
    h = 0.5e-3
    out = toolbox_container(root / "toolbox_half.fmu", sequential=True, step=h)
    stop = 2 * TRIAL
    r, messages = simulate(out, stop, h, output=["q1", "q2"],
                           start_values={"method": method_number(fmus["controller"], "rfismsc")})
    assert not [m for s, _, m in messages if s >= 3 and "fosmc" in m], messages[:3]
    nat = native("rfismsc", 2, 2)
    idx = on_grid(r["time"])
    n = np.round(r["time"][idx] / DT).astype(int)
    keep = n < len(nat)
    worst = max(float(np.max(np.abs(r[j][idx[keep]] - nat[j][n[keep]]))) for j in ("q1", "q2"))
    print(f"toolbox container at 0.5 ms vs native substeps = 2: max |Δq| = {worst:.3e} rad")
    assert worst <= TOL_Q, worst
