"""Fixtures of the FMU tests (tests/test_fmu_*.py): the packaged FMUs, the native `fosmc reproduce`
numbers, FMU instances driven through fmpy's low-level API (`FMU2Slave`) with their log messages
captured, and the plain master loop that couples controller and plant.

The FMUs are (re)built and packaged once per session, as `make fmus` does (a no-op when it just ran), so a bare `pytest tests` never meets stale archives.
"""

from __future__ import annotations

import csv
import ctypes
import re
import subprocess
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)

REPO = Path(__file__).resolve().parent.parent
TARGET = REPO / "target"
FMU_DIR = TARGET / "fmu"
FOSMC = TARGET / "release" / "fosmc"
WIN64_FMU_LIB = TARGET / "x86_64-pc-windows-gnu" / "release" / "fosmc_fmu_cdylib.dll"
METHODS = ("ismc", "rism", "fism", "rfism", "fismsc", "rfismsc")
DT = 1e-3
SAMPLES_PER_TRIAL = 5000
TRIALS = 10
# What a closed-loop container connects: the plant's measurement into the controller, the torque back.
CONTAINER_STATE = ("q1", "q2", "dq1", "dq2")
CONTAINER_TORQUE = ("tau1", "tau2")


def _cargo(*args: str) -> None:
    subprocess.run(["cargo", *args], cwd=REPO, check=True)


@pytest.fixture(scope="session")
def fmu_paths() -> dict[str, Path]:
    """`{"controller": .../fosmc_controller.fmu, "plant": .../fosmc_plant.fmu}`, freshly packaged. The
    shared library (fmu/fosmc/cdylib) is built first: `cargo run` of the packager alone rebuilds only the
    models it links, and would package a stale shared library after a source change."""
    _cargo("build", "--release", "--quiet", "-p", "fosmc-fmu-cdylib")
    # With the Windows library `make fmus` cross-compiled (pytest does not), as `make fmus` packages them.
    win64 = ["--win64-lib", str(WIN64_FMU_LIB)] if WIN64_FMU_LIB.is_file() else []
    _cargo("run", "--release", "--quiet", "-p", "fosmc-fmu", "--bin", "package-fmus", "--", "--out", str(FMU_DIR), *win64)
    paths = {"controller": FMU_DIR / "fosmc_controller.fmu", "plant": FMU_DIR / "fosmc_plant.fmu"}
    for p in paths.values():
        assert p.is_file(), f"{p} was not built"
    return paths


@pytest.fixture(scope="session")
def unzipped(fmu_paths, tmp_path_factory) -> dict[str, Path]:
    """Each FMU extracted once (instances of one FMU share its directory, hence its shared library)."""
    root = tmp_path_factory.mktemp("fmus")
    return {k: Path(extract(str(p), unzipdir=str(root / k))) for k, p in fmu_paths.items()}


@pytest.fixture(scope="session")
def descriptions(fmu_paths):
    return {k: read_model_description(str(p)) for k, p in fmu_paths.items()}


@pytest.fixture(scope="session")
def native_metrics(tmp_path_factory) -> dict[tuple[str, int, int], dict[str, float]]:
    """The native library's per-trial metrics from `fosmc reproduce` (SPEC defaults), keyed by
    `(method, trial, joint)` with 1-based trial and joint. metrics.csv uses shortest round-trip float
    formatting, so `float()` recovers the exact f64 the library computed."""
    _cargo("build", "--release", "--quiet", "-p", "fosmc-report", "--bin", "fosmc")
    out = tmp_path_factory.mktemp("reproduce")
    subprocess.run([str(FOSMC), "reproduce", "--out", str(out), "--no-figures", "--no-trajectories"],
                   check=True, capture_output=True)
    rows = {}
    with open(out / "metrics.csv", newline="") as f:
        for r in csv.DictReader(f):
            key = (r["method"], int(r["trial"]), int(r["joint"]))
            rows[key] = {k: float(v) for k, v in r.items() if k not in ("method", "trial", "joint")}
    return rows


@dataclass
class Slave:
    """One FMU instance through fmpy's `FMU2Slave`, with its log messages `(status, category, text)`."""

    fmu: FMU2Slave
    description: object
    messages: list = field(default_factory=list)
    callbacks: object = None

    @property
    def vrs(self) -> dict[str, int]:
        return {v.name: v.valueReference for v in self.description.modelVariables}

    def variable(self, name: str):
        return next(v for v in self.description.modelVariables if v.name == name)

    def enum(self, name: str, item: str) -> int:
        """Value of item `item` of variable `name` (from the XML, never typed in): an Enumeration's
        declared items, or the `1 = ismc, 2 = rism, ...` legend in an Integer's description."""
        return items_of(self.variable(name))[item]

    def set(self, name: str, value) -> None:
        v = self.variable(name)
        if isinstance(value, str) and v.type in ("Enumeration", "Integer"):
            value = self.enum(name, value)
        {"Real": self.fmu.setReal, "Integer": self.fmu.setInteger, "Enumeration": self.fmu.setInteger,
         "Boolean": self.fmu.setBoolean, "String": self.fmu.setString}[v.type]([v.valueReference], [value])

    def get(self, name: str):
        v = self.variable(name)
        return {"Real": self.fmu.getReal, "Integer": self.fmu.getInteger, "Enumeration": self.fmu.getInteger,
                "Boolean": self.fmu.getBoolean, "String": self.fmu.getString}[v.type]([v.valueReference])[0]

    def errors(self) -> list[str]:
        return [m for s, _, m in self.messages if s >= 3]

    def last_error(self) -> str:
        errors = self.errors()
        assert errors, "no error was logged"
        return errors[-1]


def items_of(v) -> dict[str, int]:
    """`{item name: value}` of a variable that numbers named items: an Enumeration's declared items, or the
    `1 = ismc, 2 = rism, ...` legend in the description of an Integer (the controller's `method`,
    `reference`, `fractional_method`)."""
    if v.declaredType is not None and getattr(v.declaredType, "items", None):
        return {i.name: int(i.value) for i in v.declaredType.items}
    return {name: int(k) for k, name in re.findall(r"(\d+) = (\w+)", v.description or "")}


def capturing_callbacks(messages: list) -> fmi2CallbackFunctions:
    """fmi2CallbackFunctions whose logger appends `(status, category, message)` to `messages`. fmpy's
    logger proxy formats the variadic message before it reaches Python."""
    from fmpy import calloc, free
    from fmpy.logging import addLoggerProxy

    def log(_env, _name, status, category, message):
        messages.append((status, category.decode(), message.decode()))

    cb = fmi2CallbackFunctions()
    cb.logger = fmi2CallbackLoggerTYPE(log)
    cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    addLoggerProxy(ctypes.byref(cb))
    cb._keep = log  # the Python function must outlive the C pointer
    return cb


@pytest.fixture
def open_fmu(unzipped, descriptions, request):
    """Factory: `open_fmu("controller" | "plant" | "mujoco", name, parameters=None, guid=None, init=True)` →
    an instantiated `Slave` ("mujoco": the MuJoCo plant FMU of the project's arm, packaged on first use);
    parameters are set in `instantiated`, then (with `init`) setup at t = 0 and initialisation. Instances
    are freed at the end of the test."""
    opened = []

    def make(kind: str, name: str, parameters: dict | None = None, guid: str | None = None, init: bool = True,
             logging_on: bool = False) -> Slave:
        if kind == "mujoco":
            directory, md = request.getfixturevalue("mujoco_unzipped")
        else:
            directory, md = unzipped[kind], descriptions[kind]
        fmu = FMU2Slave(guid=guid or md.guid, unzipDirectory=str(directory),
                        modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        slave = Slave(fmu=fmu, description=md)
        slave.callbacks = capturing_callbacks(slave.messages)
        fmu.instantiate(callbacks=slave.callbacks, loggingOn=logging_on)
        opened.append(slave)
        for k, v in (parameters or {}).items():
            slave.set(k, v)
        if init:
            fmu.setupExperiment(startTime=0.0)
            fmu.enterInitializationMode()
            fmu.exitInitializationMode()
        return slave

    yield make
    for s in opened:
        try:
            s.fmu.freeInstance()
        except Exception:  # an instance in the fatal state may refuse; the library is unloaded anyway
            pass


#: Columns of the master loop's record.
LOOP_COLUMNS = ("tau1", "tau2", "e1", "e2", "de1", "de2", "trial")


def master_loop(ctrl: Slave, plant: Slave, first_step: int, steps: int, dt: float = DT) -> np.ndarray:
    """The plain co-simulation master: at t = n·dt, plant outputs → controller inputs, controller
    doStep(t, dt), torques → plant inputs, plant doStep(t, dt). Through fmpy's low-level functions
    with preallocated arrays (every call still checks its status). Returns one row per step with the
    controller's `LOOP_COLUMNS`."""
    u32, f64, i32 = ctypes.c_uint, ctypes.c_double, ctypes.c_int
    x_vr = (u32 * 4)(*(plant.vrs[n] for n in ("q1", "q2", "dq1", "dq2")))
    m_vr = (u32 * 4)(*(ctrl.vrs[n] for n in ("q1", "q2", "dq1", "dq2")))
    out_vr = (u32 * 6)(*(ctrl.vrs[n] for n in LOOP_COLUMNS[:6]))
    trial_vr = (u32 * 1)(ctrl.vrs["trial"])
    tau_vr = (u32 * 2)(plant.vrs["tau1"], plant.vrs["tau2"])
    x, out, trial = (f64 * 4)(), (f64 * 6)(), (i32 * 1)()
    c, p = ctrl.fmu, plant.fmu
    cc, pc = c.component, p.component
    record = np.empty((steps, len(LOOP_COLUMNS)))
    for i in range(steps):
        t = (first_step + i) * dt
        p.fmi2GetReal(pc, x_vr, 4, x)
        c.fmi2SetReal(cc, m_vr, 4, x)
        c.fmi2DoStep(cc, t, dt, 1)
        c.fmi2GetReal(cc, out_vr, 6, out)
        c.fmi2GetInteger(cc, trial_vr, 1, trial)
        p.fmi2SetReal(pc, tau_vr, 2, out)  # tau1, tau2 are the first two outputs
        p.fmi2DoStep(pc, t, dt, 1)
        record[i, :6] = out
        record[i, 6] = trial[0]
    return record


#: Columns of the lagged loop's record: the plant's state at t_n and the torque it holds over [t_n, t_n+dt).
LAGGED_COLUMNS = ("q1", "q2", "dq1", "dq2", "tau1", "tau2")


def lagged_loop(ctrl: Slave, plant: Slave, steps: int, lag: int, dt: float = DT, zero_start: bool = False) -> np.ndarray:
    """The closed loop with the torque `lag` samples late: at t_n the controller gets q(t_n) and computes the
    sample at t_n (read through its direct feedthrough), the plant gets the torque of the sample at
    t_max(n - lag, 0), then both step. `lag = 0` is the SPEC's loop (`master_loop`'s numbers); `lag = 1` is
    what a master that exchanges values only after stepping every FMU runs (Jacobi: the torque the plant gets
    at t_n was read after the controller's step at t_(n-1)); at t_0 it holds the sample at t_0, which such a
    master reads in initialization mode. With `zero_start` the loop starts as a master does that starts every
    connection at 0 instead: the controller's first sample is computed from a zero measurement and the plant
    holds zero torque until the lagged samples arrive. Returns one row per step with `LAGGED_COLUMNS`."""
    u32, f64 = ctypes.c_uint, ctypes.c_double
    x_vr = (u32 * 4)(*(plant.vrs[n] for n in CONTAINER_STATE))
    m_vr = (u32 * 4)(*(ctrl.vrs[n] for n in CONTAINER_STATE))
    tau_out = (u32 * 2)(*(ctrl.vrs[n] for n in CONTAINER_TORQUE))
    tau_in = (u32 * 2)(*(plant.vrs[n] for n in CONTAINER_TORQUE))
    x, tau = (f64 * 4)(), (f64 * 2)()
    c, p = ctrl.fmu, plant.fmu
    cc, pc = c.component, p.component
    samples = np.empty((steps, 2))
    record = np.empty((steps, len(LAGGED_COLUMNS)))
    zeros = (f64 * 4)()
    for i in range(steps):
        assert p.fmi2GetReal(pc, x_vr, 4, x) == 0
        assert c.fmi2SetReal(cc, m_vr, 4, zeros if zero_start and i == 0 else x) == 0
        assert c.fmi2GetReal(cc, tau_out, 2, tau) == 0
        samples[i] = tau
        held = samples[i - lag] if i >= lag else np.zeros(2) if zero_start else samples[0]
        tau[0], tau[1] = held
        assert p.fmi2SetReal(pc, tau_in, 2, tau) == 0
        assert c.fmi2DoStep(cc, i * dt, dt, 1) == 0
        assert p.fmi2DoStep(pc, i * dt, dt, 1) == 0
        record[i, :4] = x
        record[i, 4:] = held
    return record


@pytest.fixture(scope="session")
def native(tmp_path_factory):
    """`native(method)` → the structured array of `fosmc simulate --method <method>` (10 trials; row n is
    the sample at t_n = n·dt: q before the step, u held over [t_n, t_n+dt))."""
    _cargo("build", "--release", "--quiet", "-p", "fosmc-report", "--bin", "fosmc")
    out = tmp_path_factory.mktemp("simulate")
    cache = {}

    def get(method: str):
        if method not in cache:
            path = out / f"{method}.csv"
            subprocess.run([str(FOSMC), "simulate", "--method", method, "--out", str(path)], check=True,
                           capture_output=True)
            cache[method] = np.genfromtxt(path, delimiter=",", names=True)
            assert len(cache[method]) == TRIALS * SAMPLES_PER_TRIAL
        return cache[method]

    return get


def per_trial_max_abs(record: np.ndarray, column: str) -> dict[int, float]:
    """`{trial: max |column|}` of a master-loop record."""
    j = LOOP_COLUMNS.index(column)
    trials = record[:, -1].astype(int)
    return {int(k): float(np.max(np.abs(record[trials == k, j]))) for k in np.unique(trials)}


@pytest.fixture(scope="session")
def loop():
    """The master loop `master_loop(ctrl, plant, first_step, steps, dt=DT) -> record`."""
    return master_loop


@pytest.fixture(scope="session")
def trial_max():
    """`trial_max(record, column) -> {trial: max |column|}`."""
    return per_trial_max_abs


# --------------------------------------------------------------------------------------------------
# The MuJoCo plant FMU (fmu/mujoco): tests/test_mujoco_fmu.py, tests/test_mujoco.py
# --------------------------------------------------------------------------------------------------

MUJOCO_PACKAGER = TARGET / "release" / "package-mujoco-fmu"
MUJOCO_LIB = TARGET / "mujoco-lib"
ARM_EXPERIMENT = TARGET / "release" / "arm-experiment"


def package_mujoco_fmu(mjcf: Path, out: Path, *options: str, check: bool = True) -> subprocess.CompletedProcess:
    """Package `mjcf` into the MuJoCo FMU `out` (the packager is built by the `mujoco_fmu` fixture)."""
    return subprocess.run([str(MUJOCO_PACKAGER), "--mjcf", str(mjcf), "--out", str(out), "--mujoco-dir",
                           str(MUJOCO_LIB), *options], capture_output=True, text=True, check=check)


@pytest.fixture(scope="session")
def mujoco_fmu(fmu_paths) -> Path:
    """`target/fmu/fosmc_mujoco.fmu` of the project's arm, freshly packaged as `make mujoco-fmu` does
    (libmujoco's link folder, the cdylib and the packager first, so a bare pytest never packages a stale
    library); the controller and plant FMUs too (`fmu_paths`)."""
    subprocess.run(["make", "-s", "mujoco-lib"], cwd=REPO, check=True)
    _cargo("build", "--release", "--quiet", "-p", "fosmc-mujoco-fmu", "-p", "fosmc-mujoco-fmu-cdylib")
    out = FMU_DIR / "fosmc_mujoco.fmu"
    # With the Windows library and mujoco.dll `make fmus` prepared (pytest does not cross-compile).
    win64_lib, win64_mujoco = TARGET / "x86_64-pc-windows-gnu" / "release" / "fosmc_mujoco_fmu_cdylib.dll", TARGET / "mujoco-win64"
    win64 = ["--win64-lib", str(win64_lib), "--win64-mujoco-dir", str(win64_mujoco)] if (win64_mujoco / "mujoco.dll").is_file() and win64_lib.is_file() else []
    package_mujoco_fmu(REPO / "models" / "two_link_arm.xml", out, "--plant-compat", *win64)
    return out


@pytest.fixture(scope="session")
def mujoco_unzipped(mujoco_fmu, tmp_path_factory):
    """`(directory, modelDescription)` of the MuJoCo plant FMU, extracted once (for `open_fmu("mujoco", ...)`)."""
    root = tmp_path_factory.mktemp("mujoco_fmu")
    return Path(extract(str(mujoco_fmu), unzipdir=str(root))), read_model_description(str(mujoco_fmu))


@pytest.fixture(scope="session")
def arm_experiment() -> Path:
    """`target/release/arm-experiment` (crate fosmc-arm, report/arm), freshly built: the six methods on an MJCF
    arm natively, the same controller and MuJoCo plant in one Rust process."""
    subprocess.run(["make", "-s", "mujoco-lib"], cwd=REPO, check=True)
    _cargo("build", "--release", "--quiet", "-p", "fosmc-arm", "--bin", "arm-experiment")
    return ARM_EXPERIMENT


def fmpy_container(out: Path, controller: Path, plant: Path, stop: float, controller_parameters=(), *,
                   measured=None, torques=None, outputs=None, plant_parameters=(), step: float = DT) -> Path:
    """fmpy's container FMU (default settings) of `plant` and `controller`: connections plant → controller
    (`measured`, pairs (plant output, controller input); default q1, q2, dq1, dq2) first, then controller →
    plant (`torques`, pairs (controller output, plant input); default tau1, tau2); container outputs
    `outputs`, pairs ("plant" or "controller", variable) exposed under the variable's name (default q1, q2
    of the plant and tau1, tau2 of the controller); each `(name, start)` of `controller_parameters` exposed
    as an Integer parameter of the controller, each `(name, start)` of `plant_parameters` as a Real
    parameter of the plant; the container steps its components at `step`. Two workarounds of fmpy 0.3.32's builder: it writes the FMI 2 type `Real`,
    which its own runtime refuses (it wants `Float64`), and its runtime reserves value reference 0 for
    time, so `time` is declared first."""
    import tempfile
    import uuid

    import attrs
    from fmpy.container_fmu.cli import create_container_fmu
    from fmpy.container_fmu.config import Component, Configuration, Connection
    from fmpy.model_description import CoSimulation, DefaultExperiment, ModelDescription, ModelVariable, Unknown

    cmd, pmd = read_model_description(str(controller)), read_model_description(str(plant))
    cv, pv = {v.name: v for v in cmd.modelVariables}, {v.name: v for v in pmd.modelVariables}
    ctrl = Component(name="controller", filename=controller, modelDescription=cmd)
    arm = Component(name="plant", filename=plant, modelDescription=pmd)
    md = ModelDescription(fmiVersion="2.0", modelName=out.stem, instantiationToken=f"{{{uuid.uuid4()}}}")
    md.coSimulation = CoSimulation(modelIdentifier="container_fmu", fixedInternalStepSize=step)
    md.defaultExperiment = DefaultExperiment(startTime=0.0, stopTime=stop, stepSize=step)
    variables = [ModelVariable(name="time", type="Real", causality="independent", variability="continuous")]
    mappings = {}

    def expose(name, type_, causality, variability, component, target, start=None):
        v = ModelVariable(name=name, type=type_, causality=causality, variability=variability)
        v.start = start
        variables.append(v)
        mappings[v] = [(component, target)]

    measured = [(n, n) for n in CONTAINER_STATE] if measured is None else measured
    torques = [(n, n) for n in CONTAINER_TORQUE] if torques is None else torques
    if outputs is None:
        outputs = [("plant", "q1"), ("plant", "q2")] + [("controller", n) for n in CONTAINER_TORQUE]
    for name, start in controller_parameters:
        expose(name, "Integer", "parameter", "fixed", ctrl, cv[name], start=str(start))
    for name, start in plant_parameters:
        expose(name, "Real", "parameter", "fixed", arm, pv[name], start=repr(float(start)))
    for side, n in outputs:
        component, by_name = (arm, pv) if side == "plant" else (ctrl, cv)
        expose(n, "Real", "output", "continuous", component, by_name[n])
    md.modelVariables = variables
    md.outputs = [Unknown(index=i + 1, variable=v) for i, v in enumerate(variables) if v.causality == "output"]

    def f64(v):
        return attrs.evolve(v, type="Float64")

    connections = [Connection(arm, [f64(pv[a])], ctrl, [f64(cv[b])]) for a, b in measured]
    connections += [Connection(ctrl, [f64(cv[a])], arm, [f64(pv[b])]) for a, b in torques]
    config = Configuration(parallelDoStep=False, modelDescription=md, components=[arm, ctrl],
                           connections=connections, variableMappings=mappings)
    create_container_fmu(config, Path(tempfile.mkdtemp(dir=out.parent)), out)
    return out


def toolbox_container(out: Path, sequential: bool, mt: bool = False, step: float = DT) -> Path:
    """fmu-manipulation-toolbox's container of controller and plant (embedded in that order), explicit links
    q → controller, tau → plant; `method` exposed as an input, q1, q2, tau1, tau2 as outputs; the container
    steps its FMUs at `step`."""
    from fmu_manipulation_toolbox.container import FMUContainer

    ctrl, arm = "fosmc_controller.fmu", "fosmc_plant.fmu"
    c = FMUContainer(out.stem, FMU_DIR, fmi_version=2)
    c.get_fmu(ctrl)
    c.get_fmu(arm)
    for n in CONTAINER_STATE:
        c.add_link(arm, n, ctrl, n)
    for n in CONTAINER_TORQUE:
        c.add_link(ctrl, n, arm, n)
    c.add_input("method", ctrl, "method")
    for n in ("q1", "q2"):
        c.add_output(arm, n, n)
    for n in CONTAINER_TORQUE:
        c.add_output(ctrl, n, n)
    c.make_fmu(out, step_size=step, sequential=sequential, mt=mt)
    return out
