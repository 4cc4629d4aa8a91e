"""The FMI 3.0 FMUs (`target/fmu/fmi3/`: fosmc_controller.fmu, fosmc_plant.fmu, fosmc_mujoco.fmu), built from
the same variable tables and the same glue as the FMI 2.0 ones: fmpy's validation (its FMI 3.0 schema), the
same variables as the FMI 2.0 FMUs, closed loops through fmpy's `FMU3Slave` against the FMI 2.0 loops,
`simulate_fmu`, FMU states, and the guards FMI 3.0 adds.

Tolerances: the closed loops compare every recorded value (plant q, dq in rad, rad/s; the controller's
torques, errors and trial) of the FMI 3.0 loop with the FMI 2.0 loop's to 1e-12 absolute: both standards
call the same instance code on the same numbers in the same order, so the difference is 0 in practice
(any difference would be a real divergence). Two trials per method (10 000 steps) keep the run short; they
include a trial boundary with its learning update. `simulate_fmu` results and FMU state bytes must be
identical (tolerance 0) for the same reason.
"""

from __future__ import annotations

import ctypes
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave, fmi3Boolean, fmi3Float64, fmi3True
from fmpy.validation import validate_fmu

import state_bytes
from conftest import DT, FMU_DIR, REPO, SAMPLES_PER_TRIAL, capturing_callbacks, items_of, package_mujoco_fmu

TOL = 1e-12
TRIALS = 2
METHODS = ("ismc", "rism", "fism", "rfismsc", "fismsc", "rfism")
FMI3_DIR = FMU_DIR / "fmi3"
IDENTIFIERS = {"controller": "fosmc_controller", "plant": "fosmc_plant", "mujoco": "fosmc_mujoco"}
ERROR = 3


@pytest.fixture(scope="session")
def both(fmu_paths, mujoco_fmu) -> dict[str, dict[int, Path]]:
    """`{kind: {2: FMI 2.0 archive, 3: FMI 3.0 archive}}` of the controller, the plant and the MuJoCo plant
    (`--plant-compat`), freshly packaged: `package-fmus` writes both standards; the MuJoCo FMU in FMI 3.0
    is packaged here as `make fmus` does."""
    mujoco3 = FMI3_DIR / "fosmc_mujoco.fmu"
    package_mujoco_fmu(REPO / "models" / "two_link_arm.xml", mujoco3, "--plant-compat", "--fmi", "3")
    paths = {"controller": {2: fmu_paths["controller"], 3: FMI3_DIR / "fosmc_controller.fmu"},
             "plant": {2: fmu_paths["plant"], 3: FMI3_DIR / "fosmc_plant.fmu"},
             "mujoco": {2: mujoco_fmu, 3: mujoco3}}
    for kind in paths.values():
        for p in kind.values():
            assert p.is_file(), f"{p} was not built"
    return paths


@pytest.fixture(scope="session")
def unzipped_both(both, tmp_path_factory) -> dict[tuple[str, int], Path]:
    root = tmp_path_factory.mktemp("fmi3")
    return {(k, v): Path(extract(str(p), unzipdir=str(root / f"{k}{v}"))) for k, by in both.items() for v, p in by.items()}


class Io:
    """One instance, FMI 2.0 (`FMU2Slave`) or FMI 3.0 (`FMU3Slave`), opened and initialised, with what the
    master loop calls of it through fmpy's low-level functions (each checks its status)."""

    def __init__(self, unzipdir: Path, version: int, name: str, parameters: dict | None = None,
                 init: bool = True):
        self.md = read_model_description(str(unzipdir / "modelDescription.xml"))
        self.version = version
        self.messages: list[tuple[int, str, str]] = []
        ident = self.md.coSimulation.modelIdentifier
        if version == 2:
            self.fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=str(unzipdir), modelIdentifier=ident, instanceName=name)
            self._callbacks = capturing_callbacks(self.messages)
            self.fmu.instantiate(callbacks=self._callbacks)
        else:
            self.fmu = FMU3Slave(guid=self.md.guid, unzipDirectory=str(unzipdir), modelIdentifier=ident, instanceName=name)

            def log(_env, status, category, message):
                self.messages.append((status, category.decode(), message.decode()))

            self.fmu.instantiate(logMessage=log)
        self.c = self.fmu.component
        self.vars = {v.name: v for v in self.md.modelVariables}
        for k, v in (parameters or {}).items():
            self.set(k, v)
        if init:
            self.initialise()
        self._flags = [fmi3Boolean() for _ in range(3)]
        self._last = fmi3Float64()

    def initialise(self):
        if self.version == 2:
            self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode(startTime=0.0) if self.version == 3 else self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()

    def vr(self, name: str) -> int:
        return self.vars[name].valueReference

    def set(self, name: str, value):
        v = self.vars[name]
        if isinstance(value, str):
            value = items_of(v)[value]
        setter = {"Real": "setReal", "Float64": "setFloat64", "Integer": "setInteger", "Int32": "setInt32",
                  "Boolean": "setBoolean"}[v.type]
        getattr(self.fmu, setter)([v.valueReference], [value])

    def get_real(self, vrs, n, out):
        if self.version == 2:
            self.fmu.fmi2GetReal(self.c, vrs, n, out)
        else:
            self.fmu.fmi3GetFloat64(self.c, vrs, n, out, n)

    def set_real(self, vrs, n, values):
        if self.version == 2:
            self.fmu.fmi2SetReal(self.c, vrs, n, values)
        else:
            self.fmu.fmi3SetFloat64(self.c, vrs, n, values, n)

    def get_int(self, vrs, n, out):
        if self.version == 2:
            self.fmu.fmi2GetInteger(self.c, vrs, n, out)
        else:
            self.fmu.fmi3GetInt32(self.c, vrs, n, out, n)

    def do_step(self, t, h):
        if self.version == 2:
            self.fmu.fmi2DoStep(self.c, t, h, 1)
        else:
            a, b, c = self._flags
            self.fmu.fmi3DoStep(self.c, t, h, fmi3True, ctypes.byref(a), ctypes.byref(b), ctypes.byref(c),
                                ctypes.byref(self._last))
            assert not (a.value or b.value or c.value), "no event, no termination, never an early return"
            assert self._last.value == pytest.approx(t + h, rel=1e-12, abs=0), "lastSuccessfulTime = t + h"

    def free(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


#: Columns of a closed-loop record: the plant's state, then the controller's outputs.
STATE = ("q1", "q2", "dq1", "dq2")
OUTPUTS = ("tau1", "tau2", "e1", "e2", "de1", "de2")


def closed_loop(ctrl: Io, plant: Io, first_step: int, steps: int) -> np.ndarray:
    """The Gauss–Seidel master of tests/conftest.py's `master_loop`, for either standard: at t = n·dt,
    plant outputs → controller inputs, controller step, torques → plant inputs, plant step. One row per
    step: q1, q2, dq1, dq2, the controller's OUTPUTS, trial."""
    u32, f64, i32 = ctypes.c_uint, ctypes.c_double, ctypes.c_int
    x_vr = (u32 * 4)(*(plant.vr(n) for n in STATE))
    m_vr = (u32 * 4)(*(ctrl.vr(n) for n in STATE))
    out_vr = (u32 * 6)(*(ctrl.vr(n) for n in OUTPUTS))
    trial_vr = (u32 * 1)(ctrl.vr("trial"))
    tau_vr = (u32 * 2)(plant.vr("tau1"), plant.vr("tau2"))
    x, out, trial = (f64 * 4)(), (f64 * 6)(), (i32 * 1)()
    record = np.empty((steps, 11))
    for i in range(steps):
        t = (first_step + i) * DT
        plant.get_real(x_vr, 4, x)
        ctrl.set_real(m_vr, 4, x)
        ctrl.do_step(t, DT)
        ctrl.get_real(out_vr, 6, out)
        ctrl.get_int(trial_vr, 1, trial)
        plant.set_real(tau_vr, 2, out)  # tau1, tau2 are the first two outputs
        plant.do_step(t, DT)
        record[i, :4] = x
        record[i, 4:10] = out
        record[i, 10] = trial[0]
    return record


# --------------------------------------------------------------------------------------------------
# The archives
# --------------------------------------------------------------------------------------------------

def test_validate_fmu_finds_no_problem(both):
    """fmpy's validation reads each modelDescription.xml against the FMI 3.0 schema it ships, then checks
    the rules beyond it (one independent variable, causality/variability/initial, ModelStructure)."""
    for kind, by in both.items():
        assert validate_fmu(str(by[3])) == [], kind
        assert read_model_description(str(by[3]), validate=True).fmiVersion == "3.0"


def test_archive_layout(both):
    """The FMI 2.0 archive's layout, with FMI 3.0's platform folder; the generated documentation is the
    same file in both."""
    for kind, by in both.items():
        ident = IDENTIFIERS[kind]
        names = set(zipfile.ZipFile(by[3]).namelist())
        assert {"modelDescription.xml", f"binaries/x86_64-linux/{ident}.so", "documentation/_main.html",
                "documentation/LICENSE.txt", "documentation/README.md"} <= names, kind
        assert not any(n.startswith("binaries/linux64/") for n in names), kind
        two = zipfile.ZipFile(by[2])
        for doc in ("documentation/README.md", "documentation/_main.html"):
            assert zipfile.ZipFile(by[3]).read(doc) == two.read(doc), (kind, doc)
        if kind == "mujoco":
            assert "binaries/x86_64-linux/libmujoco.so.3.17.0" in names
            resources = {n for n in names if n.startswith("resources/")}
            assert resources == {n for n in two.namelist() if n.startswith("resources/")} and resources


FMI3_TYPE = {"Real": "Float64", "Integer": "Int32", "Boolean": "Boolean", "String": "String"}


def test_the_same_variables_as_fmi2(both):
    """Every variable of the FMI 2.0 FMU, with its value reference, causality, variability, initial, unit,
    start value and description, and FMI 3.0's type name; plus the independent variable `time` (vr 0). The
    same token (the GUID), outputs with the same direct feedthrough and the same initial unknowns."""
    for kind, by in both.items():
        two, three = read_model_description(str(by[2])), read_model_description(str(by[3]))
        assert three.guid == two.guid, kind
        v2, v3 = {v.name: v for v in two.modelVariables}, {v.name: v for v in three.modelVariables}
        assert set(v3) == set(v2) | {"time"}, kind
        time = v3["time"]
        assert (time.valueReference, time.causality, time.type, time.unit) == (0, "independent", "Float64", "s")
        for name, a in v2.items():
            b = v3[name]
            assert b.type == FMI3_TYPE[a.type], (kind, name)
            assert (a.valueReference, a.causality, a.variability, a.initial, a.unit, a.description) == \
                   (b.valueReference, b.causality, b.variability, b.initial, b.unit, b.description), (kind, name)
            assert a.start == b.start, (kind, name, a.start, b.start)
        deps = lambda unknowns: {u.variable.name: sorted(d.name for d in u.dependencies or []) for u in unknowns}
        assert deps(three.outputs) == deps(two.outputs), kind
        assert deps(three.initialUnknowns) == deps(two.initialUnknowns), kind
        cs = three.coSimulation
        assert cs.canGetAndSetFMUstate and cs.canSerializeFMUstate, kind
        assert cs.canHandleVariableCommunicationStepSize == two.coSimulation.canHandleVariableCommunicationStepSize
        assert three.defaultExperiment.stepSize == two.defaultExperiment.stepSize
    ctrl = {u.variable.name: {d.name for d in u.dependencies} for u in read_model_description(str(both["controller"][3])).outputs}
    assert ctrl["tau1"] == set(STATE) | {"qd1", "qd2", "dqd1", "dqd2", "ddqd1", "ddqd2"}, "direct feedthrough declared"


# --------------------------------------------------------------------------------------------------
# The same numbers
# --------------------------------------------------------------------------------------------------

@pytest.mark.parametrize("plant_kind", ["plant", "mujoco"])
@pytest.mark.parametrize("method", METHODS)
def test_closed_loop_equals_the_fmi2_loop(method, plant_kind, unzipped_both):
    """The controller + plant loop (Rust plant, and the MuJoCo plant), two trials, FMI 3.0 against FMI 2.0,
    the same loop code."""
    steps = TRIALS * SAMPLES_PER_TRIAL
    records = {}
    for version in (2, 3):
        ctrl = Io(unzipped_both[("controller", version)], version, f"c{version}-{method}", {"method": method})
        plant = Io(unzipped_both[(plant_kind, version)], version, f"p{version}-{method}")
        records[version] = closed_loop(ctrl, plant, 0, steps)
        assert not ctrl.messages and not plant.messages, (ctrl.messages, plant.messages)
        ctrl.free()
        plant.free()
    two, three = records[2], records[3]
    assert list(np.unique(three[:, -1])) == [1, 2]
    assert np.all(np.isfinite(three))
    diff = float(np.max(np.abs(three - two)))
    print(f"{method} with {plant_kind}: max |FMI 3.0 - FMI 2.0| = {diff:.3g} over {steps} steps")
    assert diff <= TOL, (method, plant_kind, diff)


def test_simulate_fmu_equals_fmi2(both):
    """fmpy's `simulate_fmu` of each FMI 3.0 FMU alone gives the FMI 2.0 FMU's result, value for value."""
    runs = [
        ("controller", dict(stop_time=0.2, output=["tau1", "tau2", "e2", "trial"])),
        ("plant", dict(stop_time=5.5, output_interval=DT * 50, start_values={"trial_length": 5.0, "disturbance_enabled": False})),
        ("mujoco", dict(stop_time=5.5, output_interval=DT * 50, start_values={"trial_length": 5.0, "disturbance_enabled": False})),
        # Off the grid (the glue's clock, the same in both standards): samples held, RK4 steps cut at 1 ms.
        ("controller", dict(stop_time=0.05, output_interval=0.3e-3, output=["tau1", "trial"])),
        ("plant", dict(stop_time=0.3, output_interval=0.25e-3)),
    ]
    for kind, options in runs:
        two = simulate_fmu(str(both[kind][2]), **options)
        three = simulate_fmu(str(both[kind][3]), **options)
        assert three.dtype.names == two.dtype.names, kind
        assert len(three) == len(two) > 100, (kind, len(two))
        for name in two.dtype.names:
            np.testing.assert_array_equal(three[name], two[name], err_msg=f"{kind}: {name}")
    r = simulate_fmu(str(both["controller"][3]), stop_time=0.2, output=["e2"])
    np.testing.assert_allclose(r["e2"][1:], np.cos(3 * r["time"][:-1]), rtol=0, atol=1e-12,
                               err_msg="e2 = cos 3t - 0 at the sample that produced each output (only sin/cos round-off)")


def test_fmu_state_round_trip(unzipped_both):
    """fmi3GetFMUState/fmi3SetFMUState and (de)serialisation: a state taken after the first trial boundary
    replays the steps that follow exactly, also from bytes in fresh instances; serialise ∘ deserialise is the
    identity; and the bytes are the FMI 2.0 FMU's at the same moment (one state format for both standards)."""
    n = SAMPLES_PER_TRIAL + 10
    ctrl = Io(unzipped_both[("controller", 3)], 3, "s-ctrl", {"method": "rfismsc"})
    plant = Io(unzipped_both[("plant", 3)], 3, "s-plant")
    closed_loop(ctrl, plant, 0, n)
    c_state, p_state = ctrl.fmu.getFMUState(), plant.fmu.getFMUState()
    c_bytes, p_bytes = ctrl.fmu.serializeFMUState(c_state), plant.fmu.serializeFMUState(p_state)
    first = closed_loop(ctrl, plant, n, 500)
    ctrl.fmu.setFMUState(c_state)
    plant.fmu.setFMUState(p_state)
    np.testing.assert_array_equal(closed_loop(ctrl, plant, n, 500), first)
    ctrl.fmu.freeFMUState(c_state)
    plant.fmu.freeFMUState(p_state)
    assert state_bytes.decode(c_bytes)[1]["model"]["controller"]["state"]["trial"] == 2

    ctrl2 = Io(unzipped_both[("controller", 3)], 3, "s-ctrl-2", {"method": "ismc"})  # replaced by the state
    plant2 = Io(unzipped_both[("plant", 3)], 3, "s-plant-2", {"q1_0": 0.5})
    ctrl2.fmu.setFMUState(ctrl2.fmu.deserializeFMUState(c_bytes))
    plant2.fmu.setFMUState(plant2.fmu.deserializeFMUState(p_bytes))
    assert ctrl2.fmu.serializeFMUState(ctrl2.fmu.getFMUState()) == c_bytes, "serialise ∘ deserialise = identity"
    np.testing.assert_array_equal(closed_loop(ctrl2, plant2, n, 500), first)

    two_c = Io(unzipped_both[("controller", 2)], 2, "s-ctrl-fmi2", {"method": "rfismsc"})
    two_p = Io(unzipped_both[("plant", 2)], 2, "s-plant-fmi2")
    closed_loop(two_c, two_p, 0, n)
    assert bytes(two_c.fmu.serializeFMUstate(two_c.fmu.getFMUstate())) == bytes(c_bytes)
    assert bytes(two_p.fmu.serializeFMUstate(two_p.fmu.getFMUstate())) == bytes(p_bytes)


def test_mujoco_fmu_state_round_trip(unzipped_both):
    plant = Io(unzipped_both[("mujoco", 3)], 3, "m-state")
    tau = plant.vr("tau1")
    for i in range(100):
        plant.fmu.setFloat64([tau], [50.0])
        plant.fmu.doStep(i * DT, DT)
    state = plant.fmu.getFMUState()
    blob = plant.fmu.serializeFMUState(state)
    q = [plant.vr(n) for n in STATE]
    after = []
    for i in range(100, 150):
        plant.fmu.doStep(i * DT, DT)
        after.append(plant.fmu.getFloat64(q))
    fresh = Io(unzipped_both[("mujoco", 3)], 3, "m-state-2")
    fresh.fmu.setFMUState(fresh.fmu.deserializeFMUState(blob))
    again = []
    for i in range(100, 150):
        fresh.fmu.doStep(i * DT, DT)
        again.append(fresh.fmu.getFloat64(q))
    assert again == after


# --------------------------------------------------------------------------------------------------
# What FMI 3.0 adds to the guards
# --------------------------------------------------------------------------------------------------

def errors(io: Io) -> list[str]:
    return [m for s, _, m in io.messages if s >= ERROR]


def test_state_machine_and_arguments(unzipped_both):
    """Calls in the wrong state, bad arguments and what this FMU does not provide return fmi3Error with the
    reason logged in FMI 3.0's words; a refused call leaves the instance as it was."""
    io = Io(unzipped_both[("controller", 3)], 3, "guards", init=False)
    with pytest.raises(FMICallException):
        io.fmu.doStep(0.0, DT)
    assert errors(io)[-1].startswith("fmi3DoStep: illegal call sequence: not allowed in state instantiated")
    with pytest.raises(FMICallException):
        io.fmu.enterConfigurationMode()
    assert "no structural parameters" in errors(io)[-1]
    io.initialise()
    # time (vr 0) is read with the other Float64s.
    assert io.fmu.getFloat64([0, io.vr("tau1")]) == [0.0, 0.0]
    # NULL out-parameters of fmi3DoStep are refused, the instance is unchanged.
    flag, last = fmi3Boolean(), fmi3Float64()
    with pytest.raises(FMICallException):
        io.fmu.fmi3DoStep(io.c, 0.0, DT, fmi3True, None, ctypes.byref(flag), ctypes.byref(flag), ctypes.byref(last))
    assert errors(io)[-1] == "fmi3DoStep: argument eventHandlingNeeded is NULL"
    io.fmu.doStep(0.0, DT)
    assert io.fmu.getFloat64([0]) == [DT]
    # nValues must be nValueReferences (scalars only).
    out = (ctypes.c_double * 2)()
    vrs = (ctypes.c_uint * 2)(io.vr("tau1"), io.vr("tau2"))
    with pytest.raises(FMICallException):
        io.fmu.fmi3GetFloat64(io.c, vrs, 2, out, 3)
    assert "nValues = 3 for 2 value references" in errors(io)[-1]
    # A type no variable has; a variable read as the wrong type.
    with pytest.raises(FMICallException):
        io.fmu.getFloat32([io.vr("tau1")])
    assert "(`tau1`) is of type Float64, not Float32" in errors(io)[-1]
    io.fmu.reset()
    io.initialise()
    with pytest.raises(FMICallException):
        io.fmu.getInt32([io.vr("tau1")])
    assert "is of type Float64, not Int32" in errors(io)[-1], errors(io)[-1]
    io.fmu.reset()
    io.initialise()
    # A step that skips time: the step rules of fmi2DoStep, in FMI 3.0's words.
    with pytest.raises(FMICallException):
        io.fmu.doStep(5 * DT, DT)
    assert errors(io)[-1].startswith("fmi3DoStep: ") and "fmi2" not in errors(io)[-1], errors(io)[-1]
    io.fmu.reset()
    # No Event Mode, no Model Exchange functions.
    with pytest.raises(FMICallException):
        io.fmu.enterStepMode()
    with pytest.raises(FMICallException):
        io.fmu.fmi3SetTime(io.c, 0.0)
    assert "Model Exchange" in errors(io)[-1]
    io.fmu.freeInstance()


def test_instantiation_is_refused_for_what_the_fmu_does_not_have(unzipped_both):
    md = read_model_description(str(unzipped_both[("plant", 3)] / "modelDescription.xml"))
    messages = []

    def log(_env, status, _category, message):
        messages.append((status, message.decode()))

    fmu = FMU3Slave(guid=md.guid, unzipDirectory=str(unzipped_both[("plant", 3)]), modelIdentifier="fosmc_plant", instanceName="x")
    with pytest.raises(Exception, match="Failed to instantiate"):
        fmu.instantiate(eventModeUsed=True, logMessage=log)
    assert messages[-1] == (ERROR, "fmi3InstantiateCoSimulation: eventModeUsed = true: this FMU has no Event Mode (hasEventMode = false)")
    bad = FMU3Slave(guid="{not-the-token}", unzipDirectory=str(unzipped_both[("plant", 3)]), modelIdentifier="fosmc_plant", instanceName="y")
    with pytest.raises(Exception, match="Failed to instantiate"):
        bad.instantiate(logMessage=log)
    assert messages[-1][1].startswith("fmi3InstantiateCoSimulation: GUID {not-the-token} is not one of this binary's")
