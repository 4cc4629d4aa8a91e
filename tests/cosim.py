#!/usr/bin/env python3
"""Co-simulation cross-validation of the two-link arm (SPEC §7).

Two closed loops are stepped together, sample by sample:

- **mujoco**: a controller FMU instance drives the MuJoCo model ``models/two_link_arm.xml``
  (``data.ctrl = tau``, the disturbance as ``data.qfrc_applied = -F(t_n)`` on both joints, both held
  over the step, one RK4 ``mujoco.mj_step`` per sample, qpos/qvel reset to the initial state at every
  trial boundary);
- **fmu**: a second controller FMU instance drives the plant FMU (the Rust reference plant), which
  restarts from its initial state by itself at every trial boundary;
- **mujoco_fmu** (on request): a third controller FMU instance drives the MuJoCo plant FMU
  (``fosmc_mujoco.fmu``, MuJoCo inside an FMU, a drop-in for the plant FMU), with the same parameters.

Everything MuJoCo needs besides the MJCF (disturbance, initial state, step, trial length) is read from
the plant FMU's ``modelDescription.xml`` start values, so both plants get the same inputs.

Run by a user::

    tests/.venv/bin/python tests/cosim.py --method rfismsc --out results/cosim

writes ``<out>/<method>_trajectories.csv`` (both loops, every sample), ``<out>/<method>_trials.csv``
(per-trial max|e| of both loops) and ``<out>/<method>.png`` (q and per-trial max|e| overlaid), and
prints the per-trial max|e| and their largest difference. The tests in ``tests/test_mujoco.py`` import
this module.
"""

from __future__ import annotations

import argparse
import atexit
import ctypes
import math
import re
import shutil
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

import fmpy
import mujoco
import numpy as np
from fmpy.fmi2 import FMU2Slave

REPO = Path(__file__).resolve().parent.parent
MJCF = REPO / "models" / "two_link_arm.xml"
FMU_DIR = REPO / "target" / "fmu"
CONTROLLER_FMU = FMU_DIR / "fosmc_controller.fmu"
PLANT_FMU = FMU_DIR / "fosmc_plant.fmu"
MUJOCO_FMU = FMU_DIR / "fosmc_mujoco.fmu"

METHODS = ("ismc", "rism", "fism", "rfism", "fismsc", "rfismsc")
#: The plant coefficients of SPEC §1 as the plant FMU names them (M, C, G use nu a b g1 g2 g).
COEFFICIENTS = ("nu", "a", "b", "g1", "g2", "g")
STATE = ("q1", "q2", "dq1", "dq2")
TORQUE = ("tau1", "tau2")
#: Controller outputs recorded every sample (tau first: the plant FMU reads its input from there).
CONTROLLER_OUTPUTS = ("tau1", "tau2", "e1", "e2", "s1", "s2", "f_hat1", "f_hat2")
LOOPS = ("mujoco", "fmu")
#: Every loop `cosimulate` knows; the FMU plants (plant FMU, MuJoCo FMU) take the same parameters.
ALL_LOOPS = LOOPS + ("mujoco_fmu",)
FMU_PLANT_LOOPS = ("fmu", "mujoco_fmu")


class FmuError(RuntimeError):
    """An FMI call returned fmi2Error/fmi2Fatal, or the FMUs do not fit together."""


# --------------------------------------------------------------------------------------------------
# FMUs through fmpy's raw ctypes functions (no per-call list conversions: the loops make ~10^6 calls)
# --------------------------------------------------------------------------------------------------

_UNZIPPED: dict[Path, Path] = {}


def _unzip(path: Path) -> Path:
    """Extract an FMU once per process (removed at exit)."""
    path = Path(path).resolve()
    if path not in _UNZIPPED:
        if not path.is_file():
            raise FileNotFoundError(f"{path} does not exist; build the FMUs with `make fmus`")
        d = Path(tempfile.mkdtemp(prefix=f"{path.stem}_"))
        fmpy.extract(str(path), unzipdir=str(d))
        atexit.register(shutil.rmtree, d, ignore_errors=True)
        _UNZIPPED[path] = d
    return _UNZIPPED[path]


def start_values(path: Path, names=None) -> dict[str, float | int | bool | str]:
    """Start values of an FMU's variables (all, or `names`), typed: Real → float, Integer → int,
    Boolean → bool, Enumeration → item name, String → str."""
    md = fmpy.read_model_description(str(path))
    variables = {v.name: v for v in md.modelVariables}
    out = {}
    for name in variables if names is None else names:
        if name not in variables:
            raise FmuError(f"{Path(path).name} has no variable `{name}`")
        v = variables[name]
        if v.start is None:
            raise FmuError(f"{Path(path).name}: `{name}` has no start value")
        out[name] = _parse_start(v)
    return out


def _parse_start(v):
    if v.type == "Real":
        return float(v.start)
    if v.type == "Integer":
        return int(v.start)
    if v.type == "Boolean":
        return v.start in ("true", "1")
    if v.type == "Enumeration":
        value = int(v.start)
        for item in v.declaredType.items:
            if int(item.value) == value:
                return item.name
        raise FmuError(f"`{v.name}`: start {value} is not an item of {v.declaredType.name}")
    return v.start


class RealPort:
    """A fixed list of Real variables with a preallocated value buffer (`values`, a numpy array)."""

    def __init__(self, fmu: "Fmu", names):
        self.names = tuple(names)
        self.n = len(self.names)
        vrs = []
        for name in self.names:
            v = fmu.variable(name)
            if v.type != "Real":
                raise FmuError(f"{fmu.name}: `{name}` is {v.type}, not Real")
            vrs.append(v.valueReference)
        self.vr = (ctypes.c_uint * self.n)(*vrs)
        self.values = np.zeros(self.n)
        self.ptr = self.values.ctypes.data_as(ctypes.POINTER(ctypes.c_double))


class Fmu:
    """One instance of an FMI 2.0 co-simulation FMU, initialised with `parameters` and ready to step."""

    def __init__(self, path: Path, instance_name: str, parameters: dict | None = None):
        path = Path(path)
        self.name = f"{path.name}[{instance_name}]"
        md = fmpy.read_model_description(str(path))
        if md.coSimulation is None:
            raise FmuError(f"{path.name} is not a co-simulation FMU")
        self.md = md
        self.variables = {v.name: v for v in md.modelVariables}
        self.slave = FMU2Slave(
            guid=md.guid,
            unzipDirectory=str(_unzip(path)),
            modelIdentifier=md.coSimulation.modelIdentifier,
            instanceName=instance_name,
        )
        f = self.slave._functions
        self._get_real = f["fmi2GetReal"]
        self._set_real = f["fmi2SetReal"]
        self._get_integer = f["fmi2GetInteger"]
        self._do_step = f["fmi2DoStep"]
        self.slave.instantiate()
        self.c = self.slave.component
        self._live = True
        try:
            self.slave.setupExperiment(startTime=0.0)
            for name, value in (parameters or {}).items():
                self.set(name, value)
            self.slave.enterInitializationMode()
            self.slave.exitInitializationMode()
        except Exception:
            self.close()
            raise

    def variable(self, name: str):
        try:
            return self.variables[name]
        except KeyError:
            raise FmuError(f"{self.name} has no variable `{name}`") from None

    def set(self, name: str, value) -> None:
        """Set one variable by name; an Enumeration takes its item name or its integer value."""
        v = self.variable(name)
        vr = [v.valueReference]
        if v.type == "Real":
            self.slave.setReal(vr, [float(value)])
        elif v.type == "Integer" and isinstance(value, str) and not value.lstrip("-").isdigit():
            # `method`, `reference`, `fractional_method`: Integers whose description lists their items.
            self.slave.setInteger(vr, [self.enum_value(name, value)])
        elif v.type == "Integer":
            self.slave.setInteger(vr, [int(value)])
        elif v.type == "Boolean":
            if isinstance(value, str):
                value = {"true": True, "false": False, "1": True, "0": False}[value.lower()]
            self.slave.setBoolean(vr, [bool(value)])
        elif v.type == "Enumeration":
            self.slave.setInteger(vr, [self.enum_value(name, value)])
        else:
            self.slave.setString(vr, [str(value)])

    def enum_value(self, name: str, value) -> int:
        """The integer of item `value` (a name, or an integer that must be an item) of an Enumeration, or of
        an Integer whose description lists its items (`1 = ismc, 2 = rism, ...`)."""
        v = self.variable(name)
        if v.declaredType is not None and getattr(v.declaredType, "items", None):
            items = {item.name: int(item.value) for item in v.declaredType.items}
        else:
            items = {n: int(k) for k, n in re.findall(r"(\d+) = (\w+)", v.description or "")}
        if isinstance(value, str) and value in items:
            return items[value]
        if not isinstance(value, str) and int(value) in items.values():
            return int(value)
        raise FmuError(f"{self.name}: `{value}` is not one of {name}'s items {items}")

    def port(self, names) -> RealPort:
        return RealPort(self, names)

    def get(self, port: RealPort) -> np.ndarray:
        status = self._get_real(self.c, port.vr, port.n, port.ptr)
        if status > 1:
            raise FmuError(f"{self.name}: fmi2GetReal{port.names} returned status {status}")
        return port.values

    def put(self, port: RealPort) -> None:
        status = self._set_real(self.c, port.vr, port.n, port.ptr)
        if status > 1:
            raise FmuError(f"{self.name}: fmi2SetReal{port.names} returned status {status}")

    def get_integer(self, name: str) -> int:
        vr = (ctypes.c_uint * 1)(self.variable(name).valueReference)
        out = (ctypes.c_int * 1)()
        status = self._get_integer(self.c, vr, 1, out)
        if status > 1:
            raise FmuError(f"{self.name}: fmi2GetInteger({name}) returned status {status}")
        return out[0]

    def get_real(self, name: str) -> float:
        return self.slave.getReal([self.variable(name).valueReference])[0]

    def do_step(self, t: float, h: float) -> None:
        status = self._do_step(self.c, t, h, 1)
        if status > 1:
            raise FmuError(f"{self.name}: fmi2DoStep(t={t}, h={h}) returned status {status}")

    def close(self) -> None:
        if self._live:
            self._live = False
            try:
                self.slave.terminate()
            except Exception:
                pass
            self.slave.freeInstance()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


# --------------------------------------------------------------------------------------------------
# Plant settings (from the plant FMU) and the MuJoCo arm
# --------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Disturbance:
    """F(t) = amplitude · exp(-(t - centre)² / (2 width²)) on both joints (trial-local t)."""

    enabled: bool
    amplitude: float
    centre: float
    width: float

    def at(self, t: float) -> float:
        # Same expression, operation for operation, as the Rust plant (math.exp is the C library's).
        if not self.enabled:
            return 0.0
        d = t - self.centre
        return self.amplitude * math.exp(-d * d / (2.0 * self.width * self.width))


@dataclass(frozen=True)
class PlantSettings:
    """What both plants share, read from the plant FMU's start values (and optional overrides)."""

    coefficients: dict
    disturbance: Disturbance
    initial_state: tuple  # (q1, q2, dq1, dq2)
    step_size: float
    trial_length: float
    overrides: dict = field(default_factory=dict)

    @property
    def samples_per_trial(self) -> int:
        return int(round(self.trial_length / self.step_size))

    @staticmethod
    def from_fmu(path: Path = PLANT_FMU, overrides: dict | None = None) -> "PlantSettings":
        overrides = dict(overrides or {})
        bad = sorted(set(overrides) & set(COEFFICIENTS))
        if bad:
            raise FmuError(
                f"plant coefficients {bad} cannot be overridden: the MuJoCo arm's come from the MJCF "
                "(models/two_link_arm.xml), which tests/mjcf_parameters.rs ties to TwoLinkParameters::default()"
            )
        names = COEFFICIENTS + (
            "disturbance_enabled", "disturbance_amplitude", "disturbance_centre", "disturbance_width",
            "q1_0", "q2_0", "dq1_0", "dq2_0", "step_size", "trial_length",
        )
        v = start_values(path, names)
        for k, x in overrides.items():
            if k not in v:
                raise FmuError(f"unknown plant parameter `{k}` (known: {', '.join(names[6:])})")
            v[k] = type(v[k])(x) if not isinstance(v[k], bool) else str(x).lower() in ("1", "true")
        return PlantSettings(
            coefficients={k: float(v[k]) for k in COEFFICIENTS},
            disturbance=Disturbance(
                bool(v["disturbance_enabled"]), float(v["disturbance_amplitude"]),
                float(v["disturbance_centre"]), float(v["disturbance_width"]),
            ),
            initial_state=(v["q1_0"], v["q2_0"], v["dq1_0"], v["dq2_0"]),
            step_size=float(v["step_size"]),
            trial_length=float(v["trial_length"]),
            overrides=overrides,
        )

    def disturbance_samples(self) -> np.ndarray:
        """F(t_n) for n = 0..N-1 of one trial (the same in every trial)."""
        h = self.step_size
        return np.array([self.disturbance.at(n * h) for n in range(self.samples_per_trial)])


def plant_coefficients(path: Path = PLANT_FMU) -> dict:
    """ν, a, b, g1, g2, g from the plant FMU's modelDescription.xml start values."""
    return {k: float(x) for k, x in start_values(path, COEFFICIENTS).items()}


def mass_matrix(c: dict, q2: np.ndarray) -> np.ndarray:
    """M(q) of SPEC §1 for an array of q2, shape (..., 2, 2)."""
    cos2 = np.cos(q2)
    m12 = c["a"] + c["b"] * cos2
    m = np.empty(np.shape(q2) + (2, 2))
    m[..., 0, 0] = c["nu"] + c["a"] + 2.0 * c["b"] * cos2
    m[..., 0, 1] = m12
    m[..., 1, 0] = m12
    m[..., 1, 1] = c["a"]
    return m


def bias_force(c: dict, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
    """C(q, q̇) q̇ + G(q) of SPEC §1 for arrays of shape (..., 2)."""
    bs = c["b"] * np.sin(q[..., 1])
    cq1 = -bs * dq[..., 1] * dq[..., 0] - bs * (dq[..., 0] + dq[..., 1]) * dq[..., 1]
    cq2 = bs * dq[..., 0] * dq[..., 0]
    c12 = np.cos(q[..., 0] + q[..., 1])
    g1 = c["g1"] * c["g"] * np.cos(q[..., 0]) + c["g2"] * c["g"] * c12
    g2 = c["g2"] * c["g"] * c12
    return np.stack([cq1 + g1, cq2 + g2], axis=-1)


class MujocoArm:
    """The MJCF arm as a plant: `step(tau, f)` holds ctrl = tau and qfrc_applied = -f·[1, 1] over one
    RK4 `mj_step`; `reset()` restores the initial state."""

    def __init__(self, initial_state, mjcf: Path = MJCF):
        self.model = mujoco.MjModel.from_xml_path(str(mjcf))
        self.data = mujoco.MjData(self.model)
        m = self.model
        if (m.nq, m.nv, m.nu) != (2, 2, 2):
            raise ValueError(f"{mjcf}: expected nq = nv = nu = 2, got {m.nq}, {m.nv}, {m.nu}")
        if m.opt.integrator != mujoco.mjtIntegrator.mjINT_RK4:
            raise ValueError(f"{mjcf}: the integrator must be RK4")
        self.q0 = np.array(initial_state[:2], dtype=float)
        self.dq0 = np.array(initial_state[2:], dtype=float)
        self.reset()

    @property
    def timestep(self) -> float:
        return float(self.model.opt.timestep)

    def reset(self) -> None:
        d = self.data
        d.time = 0.0
        d.qpos[:] = self.q0
        d.qvel[:] = self.dq0
        d.ctrl[:] = 0.0
        d.qfrc_applied[:] = 0.0

    def step(self, tau, f: float) -> None:
        self.data.ctrl[:] = tau
        self.data.qfrc_applied[:] = -f
        mujoco.mj_step(self.model, self.data)


# --------------------------------------------------------------------------------------------------
# Runs
# --------------------------------------------------------------------------------------------------


@dataclass
class Trajectory:
    """One closed (or open) loop: per global sample n, the measured state at t_n, the controller's
    outputs computed from it, and the controller's trial counter."""

    name: str
    t: np.ndarray  # global time n·h, (n,)
    x: np.ndarray  # q1 q2 dq1 dq2 at t_n, (n, 4)
    out: np.ndarray  # CONTROLLER_OUTPUTS (or just tau for open loop), (n, k)
    trial: np.ndarray  # 1-based trial of each sample, (n,)
    samples_per_trial: int

    @property
    def trials(self) -> int:
        return len(self.t) // self.samples_per_trial

    def column(self, name: str) -> np.ndarray:
        if name in STATE:
            return self.x[:, STATE.index(name)]
        return self.out[:, CONTROLLER_OUTPUTS.index(name)]

    def per_trial_max_abs(self, name: str) -> np.ndarray:
        """max over each trial's samples of |name|, shape (trials,)."""
        return np.abs(self.column(name)).reshape(self.trials, self.samples_per_trial).max(axis=1)

    def max_abs_e(self) -> np.ndarray:
        """Per-trial max|e|, shape (trials, 2) (joint 1, joint 2)."""
        return np.stack([self.per_trial_max_abs("e1"), self.per_trial_max_abs("e2")], axis=1)


@dataclass
class CosimResult:
    method: str
    plant: PlantSettings
    loops: dict  # name -> Trajectory
    wall_time: float
    controller_parameters: dict

    def max_abs_e(self, loop: str) -> np.ndarray:
        return self.loops[loop].max_abs_e()


def _check_timing(controller: Fmu, plant: PlantSettings, arm: MujocoArm | None) -> float:
    h = controller.get_real("sample_time")
    T = controller.get_real("trial_length")
    if h != plant.step_size:
        raise FmuError(f"controller sample_time {h} != plant step_size {plant.step_size}")
    if T != plant.trial_length:
        raise FmuError(f"controller trial_length {T} != plant trial_length {plant.trial_length}")
    if arm is not None and arm.timestep != h:
        raise FmuError(f"MJCF timestep {arm.timestep} != controller sample_time {h}")
    return h


def cosimulate(
    method: str,
    trials: int = 10,
    loops=LOOPS,
    controller_fmu: Path = CONTROLLER_FMU,
    plant_fmu: Path = PLANT_FMU,
    controller_parameters: dict | None = None,
    plant_parameters: dict | None = None,
    mjcf: Path = MJCF,
    mujoco_fmu: Path = MUJOCO_FMU,
) -> CosimResult:
    """Run `trials` trials of `method` through the requested closed loops ("mujoco", "fmu",
    "mujoco_fmu"), all stepped together in one loop over the samples."""
    loops = tuple(loops)
    if not loops or set(loops) - set(ALL_LOOPS):
        raise ValueError(f"loops must be a non-empty subset of {ALL_LOOPS}")
    if method not in METHODS:
        raise ValueError(f"unknown method `{method}` (one of {', '.join(METHODS)})")
    plant = PlantSettings.from_fmu(plant_fmu, plant_parameters)
    cparams = {"method": method, **(controller_parameters or {})}
    N = plant.samples_per_trial
    total = trials * N
    F = plant.disturbance_samples()
    opened = []
    try:
        ctl = {}
        for name in loops:
            ctl[name] = Fmu(controller_fmu, f"controller_{name}", cparams)
            opened.append(ctl[name])
        arm = MujocoArm(plant.initial_state, mjcf) if "mujoco" in loops else None
        h = _check_timing(next(iter(ctl.values())), plant, arm)
        plants = {}
        for name, path in (("fmu", plant_fmu), ("mujoco_fmu", mujoco_fmu)):
            if name in loops:
                plants[name] = Fmu(path, f"plant_{name}", plant.overrides)
                opened.append(plants[name])
                if plants[name].get_real("step_size") != h:
                    raise FmuError(f"{path.name} step_size differs from the controller's sample_time")

        rec = {name: (np.empty((total, 4)), np.empty((total, len(CONTROLLER_OUTPUTS))), np.empty(total, dtype=np.int64))
               for name in loops}
        t0 = time.perf_counter()

        if "mujoco" in loops:
            c_mj = ctl["mujoco"]
            in_mj = c_mj.port(STATE)
            out_mj = c_mj.port(CONTROLLER_OUTPUTS)
            x_mj, o_mj, k_mj = rec["mujoco"]
            qpos, qvel = arm.data.qpos, arm.data.qvel
            xin = in_mj.values
            yout = out_mj.values
        wired = []
        for name, plant_inst in plants.items():
            c_fm = ctl[name]
            in_fm = c_fm.port(STATE)
            out_fm = c_fm.port(CONTROLLER_OUTPUTS)
            p_out = plant_inst.port(STATE)
            p_in = plant_inst.port(TORQUE)
            # The plant's measured state *is* the controller's input buffer, and its torque input reads
            # the first two controller outputs: no copies between the FMUs.
            in_fm.values, in_fm.ptr = p_out.values, p_out.ptr
            p_in.values, p_in.ptr = out_fm.values[:2], out_fm.ptr
            wired.append((c_fm, in_fm, out_fm, plant_inst, p_out, p_in) + rec[name])

        for n in range(total):
            t = n * h
            k = n % N
            if arm is not None:
                xin[:2] = qpos
                xin[2:] = qvel
                c_mj.put(in_mj)
                c_mj.do_step(t, h)
                c_mj.get(out_mj)
                x_mj[n] = xin
                o_mj[n] = yout
                k_mj[n] = c_mj.get_integer("trial")
                arm.step(yout[:2], F[k])
                if k == N - 1:
                    arm.reset()
            for c_fm, in_fm, out_fm, plant_inst, p_out, p_in, x_fm, o_fm, k_fm in wired:
                plant_inst.get(p_out)
                c_fm.put(in_fm)
                c_fm.do_step(t, h)
                c_fm.get(out_fm)
                x_fm[n] = p_out.values
                o_fm[n] = out_fm.values
                k_fm[n] = c_fm.get_integer("trial")
                plant_inst.put(p_in)
                plant_inst.do_step(t, h)
        wall = time.perf_counter() - t0
    finally:
        for f in reversed(opened):
            f.close()

    t_axis = np.arange(total) * h
    trajectories = {
        name: Trajectory(name, t_axis, rec[name][0], rec[name][1], rec[name][2], N) for name in loops
    }
    return CosimResult(method, plant, trajectories, wall, cparams)


def open_loop(torque: np.ndarray, plant_fmu: Path = PLANT_FMU, mjcf: Path = MJCF,
              plant_parameters: dict | None = None) -> dict:
    """Feed the same torque sequence (shape (n, 2), held over each step) into MuJoCo and the plant FMU
    (disturbance and trial resets as configured in the plant FMU). Returns {"mujoco": x, "fmu": x},
    each the state at t_0 .. t_n, shape (n + 1, 4)."""
    torque = np.ascontiguousarray(torque, dtype=float)
    plant = PlantSettings.from_fmu(plant_fmu, plant_parameters)
    N = plant.samples_per_trial
    F = plant.disturbance_samples()
    h = plant.step_size
    arm = MujocoArm(plant.initial_state, mjcf)
    if arm.timestep != h:
        raise FmuError(f"MJCF timestep {arm.timestep} != plant step_size {h}")
    n_steps = len(torque)
    x_mj = np.empty((n_steps + 1, 4))
    x_fm = np.empty((n_steps + 1, 4))
    with Fmu(plant_fmu, "plant_open_loop", plant.overrides) as p:
        p_out = p.port(STATE)
        p_in = p.port(TORQUE)
        d = arm.data
        for n in range(n_steps):
            x_mj[n, :2] = d.qpos
            x_mj[n, 2:] = d.qvel
            x_fm[n] = p.get(p_out)
            p_in.values[:] = torque[n]
            p.put(p_in)
            p.do_step(n * h, h)
            arm.step(torque[n], F[n % N])
            if n % N == N - 1:
                arm.reset()
        x_mj[n_steps, :2] = d.qpos
        x_mj[n_steps, 2:] = d.qvel
        x_fm[n_steps] = p.get(p_out)
    return {"mujoco": x_mj, "fmu": x_fm}


def inverse_dynamics_torque(c: dict, T: float, h: float) -> np.ndarray:
    """u_n = M(qd) q̈d + C(qd, q̇d) q̇d + G(qd) at t_n = n·h, n = 0..round(T/h)-1, for the sine reference
    of SPEC §2 (qd = [sin 3t, cos 3t]): an open-loop torque sequence that keeps the arm near the
    reference until the disturbance pulse knocks it off."""
    t = np.arange(int(round(T / h))) * h
    qd = np.stack([np.sin(3 * t), np.cos(3 * t)], axis=1)
    dqd = np.stack([3 * np.cos(3 * t), -3 * np.sin(3 * t)], axis=1)
    ddqd = -9.0 * qd
    M = mass_matrix(c, qd[:, 1])
    return np.einsum("nij,nj->ni", M, ddqd) + bias_force(c, qd, dqd)


# --------------------------------------------------------------------------------------------------
# Output: CSV and a PNG (drawn with Pillow; no plotting library needed)
# --------------------------------------------------------------------------------------------------


def write_trajectories_csv(path: Path, result: CosimResult) -> None:
    cols = ["t", "trial"]
    blocks = [result.loops[next(iter(result.loops))].t[:, None]]
    first = True
    for name, tr in result.loops.items():
        if first:
            blocks.append(tr.trial[:, None].astype(float))
            first = False
        cols += [f"{v}_{name}" for v in STATE + CONTROLLER_OUTPUTS]
        blocks += [tr.x, tr.out]
    data = np.hstack(blocks)
    fmt = ["%.17g", "%d"] + ["%.17g"] * (data.shape[1] - 2)
    np.savetxt(path, data, delimiter=",", header=",".join(cols), comments="", fmt=fmt)


def write_trials_csv(path: Path, result: CosimResult) -> None:
    names = list(result.loops)
    e = {name: result.max_abs_e(name) for name in names}
    with open(path, "w") as f:
        f.write("method,trial,joint," + ",".join(f"max_abs_e_{n}" for n in names) + "\n")
        for k in range(e[names[0]].shape[0]):
            for j in range(2):
                f.write(f"{result.method},{k + 1},{j + 1}," + ",".join(repr(float(e[n][k, j])) for n in names) + "\n")


COLOURS = {"mujoco": (120, 170, 230), "fmu": (200, 30, 30), "mujoco_fmu": (40, 150, 40)}
#: MuJoCo wide and light underneath, the plant FMU thin and dark on top: where they agree, a dark line
#: runs inside a light band.
WIDTHS = {"mujoco": 5, "fmu": 1, "mujoco_fmu": 3}
LABELS = {"mujoco": "controller FMU + MuJoCo", "fmu": "controller FMU + plant FMU",
          "mujoco_fmu": "controller FMU + MuJoCo FMU"}


def _nice_ticks(lo: float, hi: float, n: int = 6):
    if hi <= lo:
        hi = lo + 1.0
    raw = (hi - lo) / n
    mag = 10 ** math.floor(math.log10(raw))
    step = min((s * mag for s in (1, 2, 2.5, 5, 10) if s * mag >= raw), default=10 * mag)
    start = math.ceil(lo / step - 1e-9) * step
    ticks = []
    v = start
    while v <= hi + 1e-9 * step:
        ticks.append(0.0 if abs(v) < 1e-12 * step else v)
        v += step
    return ticks


class _Panel:
    """A rectangular plot area in a Pillow image with linear or log-10 y."""

    def __init__(self, draw, font, box, xlim, ylim, title, xlabel, ylabel, logy=False):
        self.draw, self.font, self.box = draw, font, box
        self.logy = logy
        self.xlim = xlim
        self.ylim = (math.log10(ylim[0]), math.log10(ylim[1])) if logy else ylim
        x0, y0, x1, y1 = box
        draw.rectangle(box, outline=(0, 0, 0))
        draw.text(((x0 + x1) / 2, y0 - 6), title, fill=(0, 0, 0), font=font, anchor="md")
        draw.text(((x0 + x1) / 2, y1 + 22), xlabel, fill=(0, 0, 0), font=font, anchor="ma")
        draw.text((x0 - 52, (y0 + y1) / 2), ylabel, fill=(0, 0, 0), font=font, anchor="rm")
        for xt in _nice_ticks(*xlim):
            px = self._px(xt)
            draw.line([(px, y1), (px, y1 + 4)], fill=(0, 0, 0))
            draw.line([(px, y0 + 1), (px, y1 - 1)], fill=(235, 235, 235))
            draw.text((px, y1 + 6), f"{xt:g}", fill=(0, 0, 0), font=font, anchor="ma")
        if logy:
            yt = [10.0 ** e for e in range(math.ceil(self.ylim[0]), math.floor(self.ylim[1]) + 1)]
            step = max(1, len(yt) // 6)
            yt = yt[::step]
        else:
            yt = _nice_ticks(*ylim)
        for v in yt:
            py = self._py(v)
            draw.line([(x0 - 4, py), (x0, py)], fill=(0, 0, 0))
            draw.line([(x0 + 1, py), (x1 - 1, py)], fill=(235, 235, 235))
            label = f"1e{round(math.log10(v))}" if logy else f"{v:g}"
            draw.text((x0 - 6, py), label, fill=(0, 0, 0), font=font, anchor="rm")
        draw.rectangle(box, outline=(0, 0, 0))

    def _px(self, x):
        x0, _, x1, _ = self.box
        return x0 + (x - self.xlim[0]) / (self.xlim[1] - self.xlim[0]) * (x1 - x0)

    def _py(self, y):
        _, y0, _, y1 = self.box
        if self.logy:
            y = math.log10(y)
        lo, hi = self.ylim
        return y1 - (y - lo) / (hi - lo) * (y1 - y0)

    def line(self, x, y, colour, width=1, marker=None, size=3):
        """A polyline; `marker` None, "o" (circle) or "s" (square) at each point."""
        x0, y0, x1, y1 = self.box
        xs = x0 + (np.asarray(x, float) - self.xlim[0]) / (self.xlim[1] - self.xlim[0]) * (x1 - x0)
        yv = np.log10(np.asarray(y, float)) if self.logy else np.asarray(y, float)
        lo, hi = self.ylim
        ys = np.clip(y1 - (yv - lo) / (hi - lo) * (y1 - y0), y0, y1)
        pts = list(zip(xs.tolist(), ys.tolist()))
        self.draw.line(pts, fill=colour, width=width)
        for px, py in pts if marker else ():
            box = [px - size, py - size, px + size, py + size]
            if marker == "s":
                self.draw.rectangle(box, outline=colour, width=2)
            else:
                self.draw.ellipse(box, outline=colour, width=2)

    def legend(self, entries):
        """entries: (label, colour, width, marker); drawn on a white box in the top right corner."""
        _, y0, x1, _ = self.box
        w = 56 + max(self.draw.textlength(e[0], font=self.font) for e in entries)
        bx0 = x1 - w - 8
        self.draw.rectangle([bx0, y0 + 4, x1 - 4, y0 + 10 + 17 * len(entries)], fill=(255, 255, 255), outline=(160, 160, 160))
        for i, (label, colour, width, marker) in enumerate(entries):
            y = y0 + 15 + 17 * i
            self.draw.line([(bx0 + 8, y), (bx0 + 40, y)], fill=colour, width=width)
            if marker:
                box = [bx0 + 21, y - 3, bx0 + 27, y + 3]
                (self.draw.rectangle if marker == "s" else self.draw.ellipse)(box, outline=colour, width=2)
            self.draw.text((bx0 + 48, y), label, fill=(0, 0, 0), font=self.font, anchor="lm")


def _envelope(t, y, columns):
    """Min/max per pixel column so that 50 000 samples draw as ~2 × width points."""
    n = len(t)
    if n <= 2 * columns:
        return t, y
    edges = np.linspace(0, n, columns + 1).astype(int)
    tt, yy = [], []
    for a, b in zip(edges[:-1], edges[1:]):
        seg = y[a:b]
        i, j = int(np.argmin(seg)), int(np.argmax(seg))
        for k in sorted((i, j)):
            tt.append(t[a + k])
            yy.append(seg[k])
    return np.array(tt), np.array(yy)


def write_png(path: Path, result: CosimResult) -> None:
    """Four panels: q1 and q2 of both loops in the last trial (with the reference), |Δq| between the
    loops over the whole run, and the per-trial max|e| of both loops (log scale)."""
    from PIL import Image, ImageDraw, ImageFont

    W, H = 1400, 1000
    img = Image.new("RGB", (W, H), "white")
    draw = ImageDraw.Draw(img)
    font = ImageFont.load_default(size=13)
    big = ImageFont.load_default(size=17)
    names = list(result.loops)
    first = result.loops[names[0]]
    t = first.t
    tmax = float(t[-1] + (t[1] - t[0] if len(t) > 1 else 1.0))
    draw.text((W / 2, 14), f"{result.method}: controller FMU + MuJoCo vs controller FMU + plant FMU, "
              f"{first.trials} trials", fill=(0, 0, 0), font=big, anchor="ma")
    boxes = [(110, 70, 670, 430), (800, 70, 1360, 430), (110, 540, 670, 900), (800, 540, 1360, 900)]
    cols = boxes[0][2] - boxes[0][0]
    # q of the last trial (trial-local time), with the reference qd = q + e from the controller outputs.
    N = first.samples_per_trial
    last = slice(len(t) - N, len(t))
    tl = t[:N]
    for j, (b, q) in enumerate(zip(boxes[:2], ("q1", "q2"))):
        ref = first.column(q)[last] + first.column(f"e{j + 1}")[last]
        ys = np.concatenate([ref] + [result.loops[n].column(q)[last] for n in names])
        lo, hi = float(ys.min()), float(ys.max())
        pad = 0.05 * (hi - lo or 1.0)
        p = _Panel(draw, font, b, (0.0, float(N * (t[1] - t[0]))), (lo - pad, hi + pad),
                   f"{q} in trial {first.trials}", "trial-local t (s)", "rad")
        p.line(tl, ref, (150, 150, 150), width=1)
        for n in names:
            p.line(tl, result.loops[n].column(q)[last], COLOURS[n], width=WIDTHS[n])
        p.legend([(f"{q}d (reference)", (150, 150, 150), 1, None)]
                 + [(LABELS[n], COLOURS[n], WIDTHS[n], None) for n in names])
    if len(names) == 2:
        dq = np.abs(result.loops[names[0]].x[:, :2] - result.loops[names[1]].x[:, :2]).max(axis=1)
        dq = np.maximum(dq, 1e-17)
        hi = max(1e-14, float(dq.max()))
        p = _Panel(draw, font, boxes[2], (0.0, tmax), (1e-17, 10 ** math.ceil(math.log10(hi) + 0.3)),
                   "max over joints of |q_MuJoCo - q_plantFMU|, whole run", "t (s)", "rad", logy=True)
        tt, yy = _envelope(t, dq, cols)
        p.line(tt, yy, (44, 160, 44))
    trials = np.arange(1, first.trials + 1)
    es = np.concatenate([result.max_abs_e(n).ravel() for n in names])
    es = es[es > 0]
    lo = 10 ** math.floor(math.log10(es.min())) if es.size else 1e-6
    hi = 10 ** math.ceil(math.log10(es.max())) if es.size else 1.0
    if hi <= lo:
        hi = lo * 10
    p = _Panel(draw, font, boxes[3], (0.5, first.trials + 0.5), (lo, hi), "per-trial max|e|", "trial", "rad",
               logy=True)
    entries = []
    for n in names:
        e = np.maximum(result.max_abs_e(n), lo)
        for j, marker in ((0, "o"), (1, "s")):
            big = n == "mujoco"
            p.line(trials, e[:, j], COLOURS[n], width=WIDTHS[n] - 1 if big else 1, marker=marker, size=6 if big else 3)
            entries.append((f"{LABELS[n]}, joint {j + 1}", COLOURS[n], WIDTHS[n] - 1 if big else 1, marker))
    p.legend(entries)
    img.save(path)


# --------------------------------------------------------------------------------------------------
# Command line
# --------------------------------------------------------------------------------------------------


def _assignments(items):
    out = {}
    for item in items or []:
        if "=" not in item:
            raise SystemExit(f"--set/--plant-set take NAME=VALUE, got `{item}`")
        k, v = item.split("=", 1)
        try:
            out[k] = float(v) if any(c in v for c in ".eE") or v.lstrip("-").isdigit() else v
        except ValueError:
            out[k] = v
    return out


def summary(result: CosimResult) -> str:
    names = list(result.loops)
    lines = [f"{result.method}: {result.loops[names[0]].trials} trials in {result.wall_time:.1f} s"]
    header = "trial " + "".join(f"  max|e1| {n:<8} max|e2| {n:<8}" for n in names)
    lines.append(header)
    e = {n: result.max_abs_e(n) for n in names}
    for k in range(e[names[0]].shape[0]):
        lines.append(f"{k + 1:5d} " + "".join(f"  {e[n][k, 0]:<16.9e} {e[n][k, 1]:<16.9e}" for n in names))
    if len(names) == 2:
        a, b = e[names[0]], e[names[1]]
        dq = np.abs(result.loops[names[0]].x[:, :2] - result.loops[names[1]].x[:, :2]).max()
        lines.append(f"max |Δ max|e|| = {np.abs(a - b).max():.3e} rad, max ratio = {np.max(np.maximum(a, b) / np.minimum(a, b)):.6f}, "
                     f"max |Δq| over the run = {dq:.3e} rad")
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--method", default="rfismsc",
                    help=f"comma-separated methods or `all` ({', '.join(METHODS)}); default rfismsc")
    ap.add_argument("--trials", type=int, default=10, help="number of trials (default 10)")
    ap.add_argument("--out", type=Path, default=REPO / "results" / "cosim", help="output directory")
    ap.add_argument("--loops", default="mujoco,fmu",
                    help="closed loops to run, comma-separated: mujoco, fmu (default: both), mujoco_fmu")
    ap.add_argument("--controller-fmu", type=Path, default=CONTROLLER_FMU)
    ap.add_argument("--plant-fmu", type=Path, default=PLANT_FMU)
    ap.add_argument("--mjcf", type=Path, default=MJCF)
    ap.add_argument("--mujoco-fmu", type=Path, default=MUJOCO_FMU, help="the MuJoCo FMU of the mujoco_fmu loop")
    ap.add_argument("--set", action="append", metavar="NAME=VALUE",
                    help="controller FMU parameter (repeatable), e.g. --set model_scale=1")
    ap.add_argument("--plant-set", action="append", metavar="NAME=VALUE",
                    help="plant parameter for both plants (repeatable), e.g. --plant-set disturbance_enabled=false")
    ap.add_argument("--no-png", action="store_true", help="skip the PNG")
    ap.add_argument("--no-trajectories", action="store_true", help="skip the per-sample CSV")
    args = ap.parse_args(argv)

    methods = METHODS if args.method == "all" else tuple(m.strip() for m in args.method.split(","))
    for m in methods:
        if m not in METHODS:
            ap.error(f"unknown method `{m}` (one of {', '.join(METHODS)})")
    loops = tuple(x.strip() for x in args.loops.split(","))
    args.out.mkdir(parents=True, exist_ok=True)
    for m in methods:
        r = cosimulate(m, args.trials, loops, args.controller_fmu, args.plant_fmu,
                       _assignments(args.set), _assignments(args.plant_set), args.mjcf, args.mujoco_fmu)
        print(summary(r))
        written = [args.out / f"{m}_trials.csv"]
        write_trials_csv(written[0], r)
        if not args.no_trajectories:
            written.append(args.out / f"{m}_trajectories.csv")
            write_trajectories_csv(written[-1], r)
        if not args.no_png:
            written.append(args.out / f"{m}.png")
            write_png(written[-1], r)
        print("wrote " + ", ".join(str(p) for p in written))
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except (FmuError, FileNotFoundError, ValueError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        sys.exit(2)
