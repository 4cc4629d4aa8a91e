"""The closed loop under libcosim (libcosimpy 0.0.6), and the closed loop as one SSP 1.0 file
(`target/fmu/fosmc_loop.ssp`, `make ssp`) under libcosim and under fmpy's SSP support.

**libcosim's fixed-step algorithm** steps every FMU from the values it holds, waits for all of them, then
walks the connections (each output read after the step, set into its input for the next step). In
initialization mode it iterates that exchange once per FMU, so the controller's feedthrough hands the plant
the torque of q(t_0) before the first step. From then on the plant's torque at t_n was read after the
controller's step at t_(n-1): the torque is exactly one sample late (a Jacobi master; no FMU can avoid it).
The tests show libcosim's trajectory equals `lagged_loop(lag=1)` to 1e-12, and differs from the loops with
no lag (the SPEC's, `fosmc simulate`) and with two samples of lag.

**The SSP.** libcosim's SSP loader reads the SSD's components, connectors, connections, the default
experiment (start time, and the step of its `osp:FixedStepAlgorithm` annotation, used when no step size is
passed) and each component's parameter bindings (`.ssv` files); libcosimc always applies the set named ""
(the first binding of each component): the SSD binds one set, and a variant (`rfismsc.ssd`) binds
another. fmpy 0.3.32 reads (and validates against the SSP 1.0 schema) the SSD and its `.ssv` files, and
its `simulate_ssp` runs co-simulation FMUs: it ignores the SSD's parameter bindings (it applies only the
`parameter_set` passed to it, names prefixed with the component's) and the default experiment, starts every
connector at 0.0 instead of the FMUs' initial outputs, and schedules like libcosim (every FMU steps from its
connectors, then every connection is copied), so it is `lagged_loop(lag=1, zero_start=True)`.

Tolerances: q, q̇ within 1e-12 and τ within 1e-9 N·m of the loop a master is shown to run (the same FMUs
compute the same numbers in the same order, so in practice the difference is 0); an SSP run and libcosim's
own run of the same FMUs with the same method are bit for bit equal (the same master, FMUs and parameter).
A lag that is not the master's must show: more than 1e-6 rad (measured: 7.5e-4 rad and more).
"""

from __future__ import annotations

import ctypes
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pytest
from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import ns as SSP_NS, read_ssd, read_ssv, validate_tree
from libcosimpy._internal import libcosimc
from libcosimpy.CosimEnums import CosimVariableType
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy.CosimSlave import CosimLocalSlave
from lxml import etree

from conftest import (CONTAINER_STATE, CONTAINER_TORQUE, DT, FMU_DIR, METHODS, SAMPLES_PER_TRIAL, TRIALS, _cargo,
                      items_of, lagged_loop)

STEPS = TRIALS * SAMPLES_PER_TRIAL
#: libcosim counts time in nanoseconds.
NS = 1_000_000_000
H = round(DT * NS)
TOL_Q = 1e-12
TOL_TAU = 1e-9
#: A lag that is not the master's changes q by far more than this (measured ≥ 7.5e-4 rad).
VISIBLE = 1e-6
OBSERVED = [("plant", n) for n in CONTAINER_STATE] + [("controller", n) for n in CONTAINER_TORQUE]

# libcosim logs every FMU call at its default level; warnings and errors are what a test wants to see.
log_output_level(CosimLogLevel.WARNING)


# --------------------------------------------------------------------------------------------------
# libcosim runs
# --------------------------------------------------------------------------------------------------

@dataclass
class Run:
    """A libcosim execution with the slaves it was built from (kept alive with it)."""

    execution: CosimExecution
    slaves: list = field(default_factory=list)

    def index(self, name: str) -> int:
        return next(s.index for s in self.execution.slave_infos() if s.name.decode() == name)

    def references(self, name: str) -> dict[str, int]:
        return {v.name.decode(): v.reference for v in self.execution.slave_variables(self.index(name))}


def local_run(controller: Path, plant: Path, step_ns: int, method: int) -> Run:
    """Controller and plant as local slaves of a fixed-step execution at `step_ns`, connected plant q, q̇ →
    controller, controller τ → plant, the controller's `method` set as an initial value."""
    run = Run(CosimExecution.from_step_size(step_ns))
    run.slaves = [CosimLocalSlave(str(controller), "controller"), CosimLocalSlave(str(plant), "plant")]
    for s in run.slaves:
        assert run.execution.add_local_slave(s) >= 0
    c, p = run.index("controller"), run.index("plant")
    cv, pv = run.references("controller"), run.references("plant")
    for n in CONTAINER_STATE:
        assert run.execution.connect_real_variables(p, pv[n], c, cv[n]) == 0, n
    for n in CONTAINER_TORQUE:
        assert run.execution.connect_real_variables(c, cv[n], p, pv[n]) == 0, n
    assert run.execution.integer_initial_value(c, cv["method"], method)
    return run


def real_samples(observer: CosimObserver, slave: int, reference: int, count: int) -> np.ndarray:
    """Samples 0 .. count-1 of a time-series observer. libcosimpy's own reader drops one sample per step
    number 0 it returns (it takes 0 for an unfilled slot), so the C function is called directly."""
    f = libcosimc().cosim_observer_slave_get_real_samples
    f.restype = ctypes.c_int64
    values, steps, times = (ctypes.c_double * count)(), (ctypes.c_int64 * count)(), (ctypes.c_int64 * count)()
    got = f(observer.ptr(), ctypes.c_int(slave), ctypes.c_uint32(reference), ctypes.c_int64(0),
            ctypes.c_size_t(count), values, steps, times)
    assert got == count, f"{got} of {count} samples"
    assert list(steps) == list(range(count))
    return np.array(values)


def simulate(run: Run, steps: int, step_ns: int) -> tuple[bool, dict[str, np.ndarray]]:
    """Run `steps` steps; `(finished, {variable: samples})`, sample k after k steps (k = 0: after
    initialization) of plant q1, q2, dq1, dq2 and controller tau1, tau2."""
    observer = CosimObserver.create_time_series(steps + 1)  # the default buffer keeps only 10 000 samples
    assert run.execution.add_observer(observer)
    for slave, n in OBSERVED:
        assert observer.start_time_series(run.index(slave), run.references(slave)[n], CosimVariableType.REAL)
    finished = run.execution.simulate_until(steps * step_ns)
    finished = finished and run.execution.status().current_time == steps * step_ns
    if not finished:
        return False, {}
    return True, {n: real_samples(observer, run.index(s), run.references(s)[n], steps + 1) for s, n in OBSERVED}


def state(r: dict[str, np.ndarray], n: int) -> np.ndarray:
    """q1, q2, dq1, dq2 of samples 0 .. n-1."""
    return np.column_stack([r[k][:n] for k in CONTAINER_STATE])


def max_dq(r: dict[str, np.ndarray], q: np.ndarray) -> float:
    """max |Δq| (both joints) of a libcosim run against q1, q2 columns `q` of the same samples."""
    return float(np.max(np.abs(state(r, len(q))[:, :2] - q[:, :2])))


@pytest.fixture(scope="module")
def method_number(descriptions):
    """The controller's number of a method, from its modelDescription (never typed in)."""
    items = items_of(next(v for v in descriptions["controller"].modelVariables if v.name == "method"))
    return items.__getitem__


@pytest.fixture(scope="module")
def plants(fmu_paths, mujoco_fmu) -> dict[str, Path]:
    return {"plant": fmu_paths["plant"], "mujoco": mujoco_fmu}


@pytest.fixture(scope="module")
def libcosim_local(fmu_paths, plants, method_number):
    """`libcosim_local(plant_kind, method)` → the 10-trial libcosim run at 1 ms (cached)."""
    cache = {}

    def get(kind: str, method: str):
        if (kind, method) not in cache:
            done, r = simulate(local_run(fmu_paths["controller"], plants[kind], H, method_number(method)), STEPS, H)
            assert done, f"libcosim stopped before {STEPS} steps"
            cache[kind, method] = r
        return cache[kind, method]

    return get


# --------------------------------------------------------------------------------------------------
# The delay
# --------------------------------------------------------------------------------------------------

@pytest.mark.parametrize("kind,method", [("plant", "ismc"), ("plant", "rfismsc"), ("mujoco", "ismc")])
def test_libcosim_runs_the_loop_with_the_torque_one_sample_late(kind, method, libcosim_local, open_fmu):
    r = libcosim_local(kind, method)
    late = lagged_loop(open_fmu("controller", f"late-ctrl-{method}", {"method": method}),
                       open_fmu(kind, f"late-{kind}-{method}"), STEPS, lag=1)
    d_state = float(np.max(np.abs(state(r, STEPS) - late[:, :4])))
    assert d_state <= TOL_Q, f"{kind}, {method}: libcosim differs from the one-sample-late loop by {d_state:.3e}"
    # Sample k of the controller's output is the torque the plant holds over step k.
    d_tau = max(float(np.max(np.abs(r[n][:STEPS] - late[:, 4 + j]))) for j, n in enumerate(CONTAINER_TORQUE))
    assert d_tau <= TOL_TAU, f"{kind}, {method}: torque differs by {d_tau:.3e} N.m"
    print(f"libcosim ({kind}, {method}, 1 ms) vs the loop with lag 1: max|dx| = {d_state:.3e}, max|dtau| = {d_tau:.3e}")
    # No other lag fits: neither none (the SPEC's loop) nor two samples.
    for lag in (0, 2):
        other = lagged_loop(open_fmu("controller", f"lag{lag}-ctrl-{method}", {"method": method}),
                            open_fmu(kind, f"lag{lag}-{kind}-{method}"), STEPS, lag=lag)
        d = max_dq(r, other)
        print(f"libcosim ({kind}, {method}, 1 ms) vs the loop with lag {lag}: max|dq| = {d:.3e} rad")
        assert d > VISIBLE, f"{kind}, {method}: libcosim is as close to lag {lag} as to lag 1 ({d:.3e})"


def test_libcosim_against_the_native_loop(libcosim_local, native):
    """What the delay costs against `fosmc simulate` (README: 7.5e-4 rad for ismc over 10 trials)."""
    nat = native("ismc")
    d = max_dq(libcosim_local("plant", "ismc"), np.column_stack([nat["q1"], nat["q2"]]))
    print(f"libcosim (1 ms, ismc) vs fosmc simulate: max|dq| = {d:.3e} rad")
    assert 1e-4 < d < 1e-2, d


def test_libcosim_at_half_a_millisecond(fmu_paths, libcosim_local, native, method_number):
    """At h = 0.5 ms the master's delay is one communication step, half a sample: the loop must run all ten
    trials and come closer to the SPEC's loop than at 1 ms (compared at the samples, every other point)."""
    half = H // 2
    done, r = simulate(local_run(fmu_paths["controller"], fmu_paths["plant"], half, method_number("ismc")), 2 * STEPS,
                       half)
    assert done, "libcosim stopped before 10 trials at h = 0.5 ms"
    assert all(np.all(np.isfinite(v)) for v in r.values())
    nat = native("ismc")
    q = np.column_stack([nat["q1"], nat["q2"]])
    at_samples = {k: v[::2] for k, v in r.items()}
    d_half, d_one = max_dq(at_samples, q), max_dq(libcosim_local("plant", "ismc"), q)
    print(f"libcosim vs fosmc simulate (ismc): max|dq| = {d_half:.3e} rad at 0.5 ms, {d_one:.3e} rad at 1 ms")
    assert d_half < d_one


# --------------------------------------------------------------------------------------------------
# The SSP
# --------------------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def ssp(fmu_paths, mujoco_fmu) -> Path:
    """`target/fmu/fosmc_loop.ssp`, freshly packaged from the FMUs just built, as `make ssp` does."""
    _cargo("run", "--release", "--quiet", "-p", "fosmc-ssp", "--bin", "package-ssp")
    path = FMU_DIR / "fosmc_loop.ssp"
    assert path.is_file()
    return path


@pytest.fixture(scope="module")
def ssp_dir(ssp, tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("ssp")
    with zipfile.ZipFile(ssp) as z:
        z.extractall(out)
    return out


def test_the_ssp_holds_the_loop(ssp, fmu_paths, mujoco_fmu, method_number):
    with zipfile.ZipFile(ssp) as z:
        names = set(z.namelist())
        assert names == {"SystemStructure.ssd", *(f"{m}.ssd" for m in METHODS), *(f"resources/{m}.ssv" for m in METHODS),
                         "resources/fosmc_controller.fmu", "resources/fosmc_mujoco.fmu"}
        # The FMUs are the ones built, byte for byte.
        assert z.read("resources/fosmc_controller.fmu") == fmu_paths["controller"].read_bytes()
        assert z.read("resources/fosmc_mujoco.fmu") == mujoco_fmu.read_bytes()
        ssds = {n: etree.fromstring(z.read(n)) for n in names if n.endswith(".ssd")}
    # fmpy reads SystemStructure.ssd and the .ssv files it binds, validating both against the SSP 1.0 schema.
    ssd = read_ssd(str(ssp))
    components = {c.name: c for c in ssd.system.elements}
    assert {n: c.source for n, c in components.items()} == {"controller": "resources/fosmc_controller.fmu",
                                                             "plant": "resources/fosmc_mujoco.fmu"}
    pairs = {(c.startElement, c.startConnector, c.endElement, c.endConnector) for c in ssd.system.connections}
    assert pairs == {("plant", n, "controller", n) for n in CONTAINER_STATE} | {
        ("controller", n, "plant", n) for n in CONTAINER_TORQUE}
    for m in METHODS:
        s = read_ssv(str(ssp), resource=f"resources/{m}.ssv")
        assert s.name == m
        assert [(p.name, p.type, int(p.value)) for p in s.parameters] == [("method", "Integer", method_number(m))]
    # Each SSD, the variants too, is valid SSP 1.0, binds exactly one set (its own method's; the default's is
    # the controller's start value, ismc) and carries the default experiment: 10 trials, libcosim's step 1 ms.
    for name, root in ssds.items():
        validate_tree(root, "SystemStructureDescription.xsd")
        bindings = root.findall(".//ssd:ParameterBinding", namespaces=SSP_NS)
        method = "ismc" if name == "SystemStructure.ssd" else name.removesuffix(".ssd")
        assert [b.get("source") for b in bindings] == [f"resources/{method}.ssv"], name
        experiment = root.find("ssd:DefaultExperiment", namespaces=SSP_NS)
        assert float(experiment.get("startTime")) == 0.0
        assert float(experiment.get("stopTime")) == STEPS * DT
        algorithm = experiment.find(".//{http://opensimulationplatform.com/SSP/OSPAnnotations}FixedStepAlgorithm")
        assert float(algorithm.get("baseStepSize")) == DT
    assert components["controller"].parameterBindings[0].parameterValues[0].name == "ismc"


@pytest.fixture(scope="module")
def libcosim_ssp(ssp, ssp_dir):
    """`libcosim_ssp(method)` → libcosim's run of the SSP (cached): `None` is SystemStructure.ssd, with the
    step of its annotation; a method is its variant `<method>.ssd` in the extracted archive (libcosimc always
    applies the default set, the first binding, so a variant is how a method is chosen)."""
    cache = {}

    def get(method: str | None):
        if method not in cache:
            path = str(ssp) if method is None else str(ssp_dir / f"{method}.ssd")
            done, r = simulate(Run(CosimExecution.from_ssp_file(path)), STEPS, H)
            assert done, f"libcosim stopped before {STEPS} steps of {path}"
            cache[method] = r
        return cache[method]

    return get


@pytest.mark.parametrize("variant,method", [(None, "ismc"), ("rfismsc", "rfismsc")])
def test_libcosim_runs_the_ssp_as_its_own_loop(variant, method, libcosim_ssp, libcosim_local):
    """The SSP gives libcosim the same system as building it by hand: same FMUs, connections, step and
    method, hence the same numbers bit for bit."""
    r, own = libcosim_ssp(variant), libcosim_local("mujoco", method)
    for n in own:
        assert np.array_equal(r[n], own[n]), f"{variant or 'SystemStructure'}.ssd: {n} differs from the hand-built run"


def test_ssp_variants_set_the_method(libcosim_ssp):
    d = float(np.max(np.abs(state(libcosim_ssp(None), STEPS) - state(libcosim_ssp("rfismsc"), STEPS))))
    assert d > VISIBLE, "SystemStructure.ssd (ismc) and rfismsc.ssd ran the same controller"


@pytest.mark.parametrize("method", ["ismc", "rfismsc"])
def test_fmpy_simulates_the_ssp(method, ssp, libcosim_ssp, open_fmu):
    """fmpy's `simulate_ssp` with the method's parameter set (read from the archive, names prefixed with the
    component, as fmpy wants them): it runs the loop with the torque one sample late, started from zero
    connectors. Its row i is labelled t_i and holds the values after the step from t_i. It accumulates
    `t += h` and steps while t < stop time, which makes one step more than 50 s / 1 ms."""
    parameters = read_ssv(str(ssp), resource=f"resources/{method}.ssv")
    for p in parameters.parameters:
        p.name = f"controller.{p.name}"
    r = simulate_ssp(str(ssp), stop_time=STEPS * DT, step_size=DT, parameter_set=parameters)
    assert len(r) == STEPS + 1
    late = lagged_loop(open_fmu("controller", f"fmpy-ssp-ctrl-{method}", {"method": method}),
                       open_fmu("mujoco", f"fmpy-ssp-plant-{method}"), STEPS + 1, lag=1, zero_start=True)
    fm = np.column_stack([r[f"plant.{n}"][:STEPS] for n in CONTAINER_STATE])
    d = float(np.max(np.abs(fm - late[1:, :4])))
    assert d <= TOL_Q, f"{method}: fmpy's SSP run differs from the zero-start one-sample-late loop by {d:.3e}"
    print(f"fmpy's SSP run vs the zero-start one-sample-late loop ({method}): max|dx| = {d:.3e}")
    d_lc = float(np.max(np.abs(fm[:, :2] - state(libcosim_ssp(None if method == "ismc" else method), STEPS + 1)[1:, :2])))
    print(f"fmpy's SSP run vs libcosim's ({method}, 10 trials): max|dq| = {d_lc:.3e} rad (the zero start)")
    assert d_lc > VISIBLE
