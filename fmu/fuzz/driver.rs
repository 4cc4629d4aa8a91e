//! The seeded random driver of FMI 2.0 call sequences through the C ABI (issue 10, item 6), shared by the
//! fuzz tests of the FMU crates (`fmu/fosmc/tests/fuzz.rs`, `fmu/mujoco/tests/fuzz.rs`; each includes this
//! file with `#[path = "../../fuzz/driver.rs"] mod driver;`). It calls the exported `fmi2*` functions of
//! the crate the test binary names `fmu` (`use fosmc_fmu as fmu;`: both crates export the same symbol
//! names, so one test binary links one of them), as a host calls them, on several live instances of the
//! [`Kind`]s it is given at once. Every call is checked against a shadow of the FMI 2.0.4 Co-Simulation
//! state machine (section 4.2.4) and of the values set:
//!
//! - no crash, no hang; every status is one the standard allows for the call in that state;
//! - a call refused for its state or its arguments (NULL pointers, a freed or foreign FMU state, a
//!   refused byte buffer) changes nothing; any other fmi2Error puts the instance into the error state;
//! - fmi2Instantiate with a bad argument (name, GUID, type, a resource location the model needs) returns
//!   NULL;
//! - values read back equal the values set (parameters and inputs);
//! - a restored FMU state gives the outputs of the moment it was taken;
//! - serialised states round-trip; truncated, bit-flipped and foreign bytes never hurt the instance.
//!
//! Extreme values (1e300) are set now and then: afterwards a step or a read may fail (an overflowing
//! torque), so its status is checked to be fmi2OK or fmi2Error and the shadow follows what happened.
//! `FUZZ_SEEDS=1,2,3` and `FUZZ_CALLS=...` override the defaults; every failure message names the seed
//! and the call number, so a failure is reproduced with `FUZZ_SEEDS=<seed>`.
#![allow(dead_code)]

use std::cell::Cell;
use std::ffi::{c_char, c_void, CString};
use std::ptr::{null, null_mut};

use fmu_glue::description::guid;
use fmu_glue::ffi::types::*;
use fmu_glue::{Causality, Model, Variable};

/// splitmix64: small, seedable, good enough to pick calls.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    fn chance(&mut self, p: f64) -> bool {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64 <= p
    }
    fn pick<'a, T>(&mut self, xs: &'a [T]) -> &'a T {
        &xs[self.below(xs.len())]
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Mode {
    Instantiated,
    Init,
    Step,
    Terminated,
    Error,
}

/// An FMU of the library under test, by what the fuzzer needs of it.
#[derive(Clone)]
pub struct Kind {
    /// For the counts printed.
    pub name: &'static str,
    pub guid: CString,
    /// (vr, causality, type, settable) of every variable.
    pub vars: Vec<(u32, Causality, &'static str)>,
    /// Real parameters the driver may set, with values that keep the FMU valid.
    pub good_reals: Vec<(u32, Vec<f64>)>,
    /// The communication step.
    pub dt: f64,
    /// The `fmuResourceLocation` a good fmi2Instantiate passes.
    pub resources: CString,
    /// The FMU loads its model from `resources`: a NULL or nonexistent location must be refused (else both
    /// are accepted).
    pub needs_resources: bool,
}

/// The kind of `model` (an instance of it, for the GUID and the variable table).
pub fn kind_of<M: Model>(name: &'static str, model: M, good_reals: &[(&str, &[f64])], dt: f64, resources: &str, needs_resources: bool) -> Kind {
    let table = model.variables();
    let vr_of = |n: &str| table.iter().find(|v: &&Variable<M>| v.name == n).unwrap_or_else(|| panic!("{name}: no variable {n}")).vr;
    Kind {
        name,
        guid: CString::new(guid(&model)).unwrap(),
        vars: table.iter().map(|v| (v.vr, v.causality, v.access.type_name())).collect(),
        good_reals: good_reals.iter().map(|(n, vals)| (vr_of(n), vals.to_vec())).collect(),
        dt,
        resources: CString::new(resources).unwrap(),
        needs_resources,
    }
}

/// A saved state: (pointer, mode, steps, outputs read then (None if not readable), tainted, values set).
type Saved = (Fmi2FmuState, Mode, u64, Option<Vec<f64>>, bool, Vec<(u32, f64)>);

/// One live instance and its shadow.
struct Live {
    kind: usize,
    c: Fmi2Component,
    mode: Mode,
    steps: u64,
    /// Last value set per Real vr (read back must equal it).
    reals: Vec<(u32, f64)>,
    /// Extreme values were set: steps and reads may fail with fmi2Error.
    tainted: bool,
    /// Saved states and the shadow of their moment.
    states: Vec<Saved>,
    _env: Box<Cell<u32>>,
}

thread_local! {
    static IN_LOGGER: Cell<bool> = const { Cell::new(false) };
    static MESSAGES: Cell<u64> = const { Cell::new(0) };
    static LAST: std::cell::RefCell<String> = const { std::cell::RefCell::new(String::new()) };
}

/// The host logger (non-variadic: it reads only the fixed arguments and the one "%s" argument the glue
/// always passes, which the x86-64 System V ABI passes the same way). Now and then it calls back into the
/// library (a status query that changes nothing), which the glue must allow: it holds no reference into
/// the instance while the logger runs.
unsafe extern "C" fn logger(env: Fmi2ComponentEnvironment, _name: Fmi2String, _status: Fmi2Status, _cat: Fmi2String, _fmt: Fmi2String, msg: *const c_char) {
    MESSAGES.with(|m| m.set(m.get() + 1));
    assert!(!msg.is_null());
    // SAFETY: the glue passes a NUL-terminated message.
    LAST.with(|l| *l.borrow_mut() = unsafe { std::ffi::CStr::from_ptr(msg) }.to_string_lossy().into_owned());
    let cell = unsafe { &*(env as *const Cell<u32>) };
    cell.set(cell.get().wrapping_add(1));
    if IN_LOGGER.with(|f| f.replace(true)) {
        return;
    }
    if cell.get() % 7 == 0 {
        let c = REENTER.with(|r| r.get());
        let mut t = 0.0;
        // SAFETY: re-entry with a valid out-pointer; the handle is checked by the registry.
        let s = unsafe { crate::fmu::fmi2GetRealStatus(c, FMI2_LAST_SUCCESSFUL_TIME, &mut t) };
        assert!(matches!(s, Fmi2Status::Ok | Fmi2Status::Error), "re-entrant call returned {s:?}");
    }
    IN_LOGGER.with(|f| f.set(false));
}

thread_local! {
    static REENTER: Cell<Fmi2Component> = const { Cell::new(null_mut()) };
}

type Variadic = unsafe extern "C" fn(Fmi2ComponentEnvironment, Fmi2String, Fmi2Status, Fmi2String, Fmi2String, ...);

fn callbacks(env: *mut c_void) -> Fmi2CallbackFunctions {
    type Fixed = unsafe extern "C" fn(Fmi2ComponentEnvironment, Fmi2String, Fmi2Status, Fmi2String, Fmi2String, *const c_char);
    // SAFETY: see `logger`: same fixed arguments, one pointer argument after them.
    let logger: Variadic = unsafe { std::mem::transmute::<Fixed, Variadic>(logger) };
    Fmi2CallbackFunctions { logger: Some(logger), allocate_memory: None, free_memory: None, step_finished: None, component_environment: env }
}

struct Fuzz {
    seed: u64,
    call: u64,
    rng: Rng,
    kinds: Vec<Kind>,
    live: Vec<Live>,
    calls_per_kind: Vec<u64>,
    /// fmi2DoStep calls that advanced, restores whose outputs were compared.
    steps_ok: u64,
    restores_compared: u64,
}

impl Fuzz {
    fn fail(&self, what: String) -> ! {
        let last = LAST.with(|l| l.borrow().clone());
        panic!("fuzz seed {} call {}: {what} (last message logged: {last})", self.seed, self.call);
    }

    fn expect(&self, got: Fmi2Status, want: Fmi2Status, what: &str) {
        if got != want {
            self.fail(format!("{what}: got {got:?}, expected {want:?}"));
        }
    }

    /// The shadow after an fmi2Error: refused calls keep the mode, others enter the error state.
    fn after_error(&mut self, i: usize, refused: bool) {
        if !refused {
            self.live[i].mode = Mode::Error;
        }
    }

    fn instantiate(&mut self) {
        let k = self.rng.below(self.kinds.len());
        let good = self.kinds[k].guid.clone();
        let variant = self.rng.below(8);
        let needs = self.kinds[k].needs_resources;
        // Bad variants pass what a good one does but for one argument.
        let res = needs.then(|| self.kinds[k].resources.clone());
        let (name, guid, fmu_type, resources): (Option<CString>, Option<CString>, i32, Option<CString>) = match variant {
            0 => (None, Some(good), 1, res),
            1 => (Some(CString::new("").unwrap()), Some(good), 1, res),
            2 => (Some(CString::new("x").unwrap()), Some(CString::new("{not-a-guid}").unwrap()), 1, res),
            3 => (Some(CString::new("x").unwrap()), Some(good), 0, res),
            // No file: URI: refused by a model loaded from its resources, a warning for one that needs none.
            4 => (Some(CString::new("x").unwrap()), Some(good), 1, Some(CString::new("http://example.org/r").unwrap())),
            5 => (Some(CString::new("x").unwrap()), None, 1, res),
            // A model loaded from its resources: none, or a folder that does not exist, is refused.
            7 if needs && self.rng.chance(0.5) => (Some(CString::new("x").unwrap()), Some(good), 1, None),
            7 if needs => (Some(CString::new("x").unwrap()), Some(good), 1, Some(CString::new("file:///nonexistent/resources").unwrap())),
            _ => (Some(CString::new(format!("fuzz-{}", self.call)).unwrap()), Some(good), 1, Some(self.kinds[k].resources.clone())),
        };
        let good = variant == 6 || (matches!(variant, 4 | 7) && !needs);
        let env = Box::new(Cell::new(0u32));
        let cb = callbacks(&*env as *const Cell<u32> as *mut c_void);
        let p = |s: &Option<CString>| s.as_ref().map_or(null(), |s| s.as_ptr());
        // SAFETY: valid (or NULL) strings and callbacks that outlive the instance.
        let c = unsafe { crate::fmu::fmi2Instantiate(p(&name), fmu_type, p(&guid), p(&resources), &cb, 0, self.rng.below(2) as i32) };
        if good {
            if c.is_null() {
                self.fail("a good fmi2Instantiate returned NULL".into());
            }
            self.live.push(Live { kind: k, c, mode: Mode::Instantiated, steps: 0, reals: Vec::new(), tainted: false, states: Vec::new(), _env: env });
        } else if !c.is_null() {
            self.fail(format!("fmi2Instantiate with bad arguments (variant {variant}) returned an instance"));
        }
    }

    fn free(&mut self, i: usize) {
        let l = self.live.remove(i);
        for (st, ..) in &l.states {
            let mut s = *st;
            // SAFETY: a state of this instance, freed once.
            let status = unsafe { crate::fmu::fmi2FreeFMUstate(l.c, &mut s) };
            assert!(matches!(status, Fmi2Status::Ok | Fmi2Status::Error));
        }
        // SAFETY: a live instance, freed once.
        unsafe { crate::fmu::fmi2FreeInstance(l.c) };
        // A freed pointer is recognised, not read.
        let s = unsafe { crate::fmu::fmi2DoStep(l.c, 0.0, 1e-3, 1) };
        self.expect(s, Fmi2Status::Error, "a call on a freed instance");
    }

    /// Read the Real outputs (None when reading is not allowed or fails).
    fn outputs(&self, i: usize) -> Option<Vec<f64>> {
        let l = &self.live[i];
        let vrs: Vec<u32> = self.kinds[l.kind].vars.iter().filter(|v| v.1 == Causality::Output && v.2 == "Real").map(|v| v.0).collect();
        let mut out = vec![0.0; vrs.len()];
        // SAFETY: arrays of vrs.len() elements.
        let s = unsafe { crate::fmu::fmi2GetReal(l.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        (s == Fmi2Status::Ok).then_some(out)
    }

    fn step(&mut self) {
        if self.live.is_empty() || self.rng.chance(0.02) {
            if self.live.len() < 4 {
                self.instantiate();
            }
            return;
        }
        let i = self.rng.below(self.live.len());
        REENTER.with(|r| r.set(self.live[i].c));
        let (c, mode, kind) = (self.live[i].c, self.live[i].mode, self.live[i].kind);
        self.calls_per_kind[kind] += 1;
        let k = self.kinds[kind].clone();
        let dt = k.dt;
        let now = self.live[i].steps as f64 * dt;
        let readable = matches!(mode, Mode::Init | Mode::Step | Mode::Terminated | Mode::Error);
        let settable = matches!(mode, Mode::Instantiated | Mode::Init | Mode::Step);
        // Most calls are the ones a working master makes; an instance in the error state is mostly reset,
        // one being set up mostly moves on.
        let op = match mode {
            Mode::Error if self.rng.chance(0.3) => 14,
            Mode::Instantiated if self.rng.chance(0.3) => 2,
            Mode::Init if self.rng.chance(0.3) => 3,
            Mode::Step if self.rng.chance(0.5) => 5,
            _ => self.rng.below(20),
        };
        match op {
            0 if self.rng.chance(0.05) => self.free(i),
            1 => {
                let s = unsafe { crate::fmu::fmi2SetupExperiment(c, 0, 0.0, 0.0, 1, 1e6) };
                if mode == Mode::Instantiated {
                    self.expect(s, Fmi2Status::Ok, "fmi2SetupExperiment");
                } else {
                    self.expect(s, Fmi2Status::Error, "fmi2SetupExperiment out of order");
                }
            }
            2 => {
                let s = unsafe { crate::fmu::fmi2EnterInitializationMode(c) };
                if mode == Mode::Instantiated {
                    self.expect(s, Fmi2Status::Ok, "fmi2EnterInitializationMode");
                    self.live[i].mode = Mode::Init;
                } else {
                    self.expect(s, Fmi2Status::Error, "fmi2EnterInitializationMode out of order");
                }
            }
            3 | 4 => {
                let s = unsafe { crate::fmu::fmi2ExitInitializationMode(c) };
                if mode == Mode::Init {
                    self.expect(s, Fmi2Status::Ok, "fmi2ExitInitializationMode with valid parameters");
                    self.live[i].mode = Mode::Step;
                    self.live[i].steps = 0;
                } else {
                    self.expect(s, Fmi2Status::Error, "fmi2ExitInitializationMode out of order");
                }
            }
            5..=8 => {
                // doStep: good, or a wrong time / step.
                let (t, h, good) = match self.rng.below(40) {
                    0 => (now + dt, dt, false),
                    1 => (f64::NAN, dt, false),
                    2 => (now, 0.0, false),
                    3 => (now, -dt, false),
                    4 => (now, 1e9, false),
                    _ => (now, dt, true),
                };
                let s = unsafe { crate::fmu::fmi2DoStep(c, t, h, 1) };
                if mode != Mode::Step {
                    self.expect(s, Fmi2Status::Error, "fmi2DoStep out of order");
                } else if good && !self.live[i].tainted {
                    self.expect(s, Fmi2Status::Ok, "a good fmi2DoStep");
                    self.live[i].steps += 1;
                    self.steps_ok += 1;
                } else if good {
                    match s {
                        Fmi2Status::Ok => self.live[i].steps += 1,
                        Fmi2Status::Error => self.after_error(i, false),
                        other => self.fail(format!("fmi2DoStep after extreme values returned {other:?}")),
                    }
                } else {
                    self.expect(s, Fmi2Status::Error, &format!("fmi2DoStep(t = {t}, h = {h}) at time {now}"));
                    self.after_error(i, false);
                }
            }
            9 | 10 => {
                // setReal: a parameter or an input, a good, extreme or non-finite value.
                let real_vars: Vec<(u32, Causality)> = k.vars.iter().filter(|v| v.2 == "Real" && matches!(v.1, Causality::Parameter | Causality::Input)).map(|v| (v.0, v.1)).collect();
                let (vr, causality) = *self.rng.pick(&real_vars);
                let good_param = k.good_reals.iter().find(|g| g.0 == vr).cloned();
                let value = match (causality, self.rng.below(25)) {
                    (_, 0) => f64::NAN,
                    (Causality::Input, 1) => 1e300,
                    (_, 1) if good_param.is_some() => 1e300,
                    (Causality::Input, _) => (self.rng.below(2001) as f64 - 1000.0) / 100.0,
                    (_, _) => match &good_param {
                        Some((_, vals)) => *self.rng.pick(vals),
                        None => return,
                    },
                };
                let s = unsafe { crate::fmu::fmi2SetReal(c, &vr, 1, &value) };
                let allowed = match causality {
                    Causality::Input => settable,
                    _ => matches!(mode, Mode::Instantiated | Mode::Init),
                };
                if !settable {
                    self.expect(s, Fmi2Status::Error, "fmi2SetReal out of order");
                } else if !allowed || !value.is_finite() {
                    self.expect(s, Fmi2Status::Error, "fmi2SetReal of a fixed parameter now, or of a non-finite value");
                    self.after_error(i, false);
                } else if value == 1e300 && causality == Causality::Parameter {
                    // Accepted at set; fmi2ExitInitializationMode may refuse it, which this driver does not
                    // model: undo it with a good value.
                    self.expect(s, Fmi2Status::Ok, "fmi2SetReal of a finite value");
                    let undo = good_param.expect("extreme values only on known parameters").1[0];
                    let s = unsafe { crate::fmu::fmi2SetReal(c, &vr, 1, &undo) };
                    self.expect(s, Fmi2Status::Ok, "fmi2SetReal undo");
                    self.remember(i, vr, undo);
                } else {
                    self.expect(s, Fmi2Status::Ok, "fmi2SetReal of a finite value");
                    if value == 1e300 {
                        self.live[i].tainted = true;
                    }
                    self.remember(i, vr, value);
                }
            }
            11 | 12 => {
                // Read back what was set.
                let Some(&(vr, v)) = (!self.live[i].reals.is_empty()).then(|| self.rng.pick(&self.live[i].reals)) else { return };
                let mut got = 0.0;
                let s = unsafe { crate::fmu::fmi2GetReal(c, &vr, 1, &mut got) };
                if !readable {
                    self.expect(s, Fmi2Status::Error, "fmi2GetReal out of order");
                } else if s == Fmi2Status::Ok {
                    if got.to_bits() != v.to_bits() {
                        self.fail(format!("vr {vr}: read {got}, set {v}"));
                    }
                } else if !(self.live[i].tainted && s == Fmi2Status::Error) {
                    self.fail(format!("fmi2GetReal of a set value returned {s:?}"));
                } else {
                    self.after_error(i, false);
                }
            }
            13 if self.rng.chance(0.3) => {
                // Bad value reference, wrong type, NULL value pointer.
                let mut x = [0.0f64; 1];
                let mut n = [0i32; 1];
                match self.rng.below(3) {
                    0 => {
                        let s = unsafe { crate::fmu::fmi2GetReal(c, &99_999, 1, x.as_mut_ptr()) };
                        self.expect(s, Fmi2Status::Error, "fmi2GetReal of an unknown vr");
                        if readable {
                            self.after_error(i, false);
                        }
                    }
                    1 => {
                        let real = k.vars.iter().find(|v| v.2 == "Real").unwrap().0;
                        let s = unsafe { crate::fmu::fmi2GetInteger(c, &real, 1, n.as_mut_ptr()) };
                        self.expect(s, Fmi2Status::Error, "fmi2GetInteger of a Real");
                        if readable {
                            self.after_error(i, false);
                        }
                    }
                    _ => {
                        let real = k.vars.iter().find(|v| v.2 == "Real").unwrap().0;
                        let s = unsafe { crate::fmu::fmi2GetReal(c, &real, 1, null_mut()) };
                        self.expect(s, Fmi2Status::Error, "fmi2GetReal into NULL");
                        // Refused: the mode does not change (issue 10).
                    }
                }
            }
            14 => {
                let s = unsafe { crate::fmu::fmi2Reset(c) };
                self.expect(s, Fmi2Status::Ok, "fmi2Reset");
                let l = &mut self.live[i];
                (l.mode, l.steps, l.tainted) = (Mode::Instantiated, 0, false);
                l.reals.clear();
            }
            15 => {
                let s = unsafe { crate::fmu::fmi2Terminate(c) };
                if mode == Mode::Step {
                    self.expect(s, Fmi2Status::Ok, "fmi2Terminate");
                    self.live[i].mode = Mode::Terminated;
                } else {
                    self.expect(s, Fmi2Status::Error, "fmi2Terminate out of order");
                }
            }
            16 => {
                // Take a state; read the outputs of that moment.
                let mut st: Fmi2FmuState = null_mut();
                let s = unsafe { crate::fmu::fmi2GetFMUstate(c, &mut st) };
                self.expect(s, Fmi2Status::Ok, "fmi2GetFMUstate");
                // A read of the outputs that fails (extreme values make the sample due here non-finite) is
                // refused: the mode stays, and reads of everything but the outputs keep working.
                let outputs = if readable { self.outputs(i) } else { None };
                let l = &mut self.live[i];
                let reals = l.reals.clone();
                l.states.push((st, mode, l.steps, outputs, l.tainted, reals));
            }
            17 => {
                // Restore one of its states: the mode, and the outputs of that moment.
                if self.live[i].states.is_empty() {
                    return;
                }
                let j = self.rng.below(self.live[i].states.len());
                let (st, smode, steps, outputs, tainted, reals) = self.live[i].states[j].clone();
                let s = unsafe { crate::fmu::fmi2SetFMUstate(c, st) };
                self.expect(s, Fmi2Status::Ok, "fmi2SetFMUstate of its own state");
                {
                    let l = &mut self.live[i];
                    (l.mode, l.steps, l.tainted, l.reals) = (smode, steps, tainted, reals);
                }
                if let Some(before) = outputs {
                    match self.outputs(i) {
                        Some(now) if now.iter().zip(&before).all(|(a, b)| a.to_bits() == b.to_bits()) => self.restores_compared += 1,
                        other => self.fail(format!("restored outputs {other:?} differ from those taken {before:?}")),
                    }
                }
            }
            18 => {
                // Serialise a state; deserialise it good, truncated, bit-flipped or foreign.
                if self.live[i].states.is_empty() {
                    return;
                }
                let st = self.live[i].states[self.rng.below(self.live[i].states.len())].0;
                let mut size = 0usize;
                self.expect(unsafe { crate::fmu::fmi2SerializedFMUstateSize(c, st, &mut size) }, Fmi2Status::Ok, "size");
                self.expect(unsafe { crate::fmu::fmi2SerializedFMUstateSize(c, st, null_mut()) }, Fmi2Status::Error, "size into NULL");
                let mut buf = vec![0 as c_char; size];
                if size > 0 {
                    let s = unsafe { crate::fmu::fmi2SerializeFMUstate(c, st, buf.as_mut_ptr(), size - 1) };
                    self.expect(s, Fmi2Status::Error, "a buffer one byte short");
                }
                self.expect(unsafe { crate::fmu::fmi2SerializeFMUstate(c, st, buf.as_mut_ptr(), size) }, Fmi2Status::Ok, "serialise");
                let variant = self.rng.below(4);
                let mut bytes = buf.clone();
                match variant {
                    1 => bytes.truncate(self.rng.below(size.max(1))),
                    2 => {
                        let at = self.rng.below(size.max(1));
                        bytes[at] ^= 1 << self.rng.below(7);
                    }
                    3 => bytes = b"{\"guid\":\"{other}\",\"mode\":\"Error\",\"start_time\":0,\"model\":{}}".iter().map(|b| *b as c_char).collect(),
                    _ => {}
                }
                let mut out: Fmi2FmuState = null_mut();
                let s = unsafe { crate::fmu::fmi2DeSerializeFMUstate(c, bytes.as_ptr(), bytes.len(), &mut out) };
                match (variant, s) {
                    (0, Fmi2Status::Ok) => {
                        // serialise(deserialise(b)) = b
                        let mut again = vec![0 as c_char; size];
                        self.expect(unsafe { crate::fmu::fmi2SerializeFMUstate(c, out, again.as_mut_ptr(), size) }, Fmi2Status::Ok, "re-serialise");
                        if again != buf {
                            self.fail("serialise(deserialise(b)) != b".into());
                        }
                    }
                    (0, other) => self.fail(format!("deserialising its own bytes returned {other:?}")),
                    (_, Fmi2Status::Ok | Fmi2Status::Error) => {}
                    (_, other) => self.fail(format!("deserialising edited bytes returned {other:?}")),
                }
                if !out.is_null() {
                    self.expect(unsafe { crate::fmu::fmi2FreeFMUstate(c, &mut out) }, Fmi2Status::Ok, "free a deserialised state");
                    // Freed: now refused, and the instance is unharmed.
                    self.expect(unsafe { crate::fmu::fmi2SetFMUstate(c, out) }, Fmi2Status::Error, "NULL state");
                }
            }
            _ => {
                // Status queries, a foreign state pointer, debug logging.
                let mut t = 0.0;
                match self.rng.below(4) {
                    0 => {
                        let s = unsafe { crate::fmu::fmi2GetRealStatus(c, FMI2_LAST_SUCCESSFUL_TIME, &mut t) };
                        if matches!(mode, Mode::Step | Mode::Terminated) {
                            self.expect(s, Fmi2Status::Ok, "fmi2GetRealStatus");
                            if (t - now).abs() > 1e-9 * now.max(1.0) {
                                self.fail(format!("last successful time {t}, expected {now}"));
                            }
                        } else {
                            self.expect(s, Fmi2Status::Error, "fmi2GetRealStatus out of order");
                        }
                    }
                    1 => {
                        let s = unsafe { crate::fmu::fmi2GetRealStatus(c, FMI2_LAST_SUCCESSFUL_TIME, null_mut()) };
                        self.expect(s, Fmi2Status::Error, "fmi2GetRealStatus into NULL");
                    }
                    2 => {
                        let mut local = 0u64;
                        let foreign = &mut local as *mut u64 as Fmi2FmuState;
                        let s = unsafe { crate::fmu::fmi2SetFMUstate(c, foreign) };
                        self.expect(s, Fmi2Status::Error, "a foreign FMU state pointer");
                    }
                    _ => {
                        let s = unsafe { crate::fmu::fmi2SetDebugLogging(c, self.rng.below(2) as i32, 0, null()) };
                        self.expect(s, Fmi2Status::Ok, "fmi2SetDebugLogging");
                    }
                }
            }
        }
    }

    fn remember(&mut self, i: usize, vr: u32, v: f64) {
        let reals = &mut self.live[i].reals;
        reals.retain(|(r, _)| *r != vr);
        reals.push((vr, v));
    }
}

/// Calls per seed and kind by default (3 seeds: ≥ 10⁵ calls on every kind).
const CALLS_PER_KIND: u64 = 60_000;

/// Run the fuzzer on `kinds` (built afresh per seed) for every seed, `CALLS_PER_KIND` calls per seed and
/// kind unless `FUZZ_CALLS` says how many per seed; assert at least 10⁵ calls on each kind.
pub fn run(kinds: &dyn Fn() -> Vec<Kind>) {
    let names: Vec<&str> = kinds().iter().map(|k| k.name).collect();
    let default_calls = CALLS_PER_KIND * names.len() as u64;
    let seeds: Vec<u64> = std::env::var("FUZZ_SEEDS")
        .map(|s| s.split(',').map(|x| x.trim().parse().expect("FUZZ_SEEDS: comma-separated integers")).collect())
        .unwrap_or_else(|_| vec![1, 2, 3]);
    let calls: u64 = std::env::var("FUZZ_CALLS").map(|s| s.parse().expect("FUZZ_CALLS: an integer")).unwrap_or(default_calls);
    let started = std::time::Instant::now();
    let mut total = vec![0u64; names.len()];
    for &seed in &seeds {
        let kinds = kinds();
        let mut f = Fuzz { seed, call: 0, rng: Rng(seed), calls_per_kind: vec![0; kinds.len()], kinds, live: Vec::new(), steps_ok: 0, restores_compared: 0 };
        while f.call < calls {
            f.call += 1;
            f.step();
        }
        while !f.live.is_empty() {
            f.free(0);
        }
        let per_kind: Vec<String> = f.calls_per_kind.iter().zip(&names).map(|(n, k)| format!("{n} calls on {k} instances")).collect();
        eprintln!(
            "fuzz seed {seed}: {} ({} steps taken, {} restores compared), {} log messages",
            per_kind.join(", "),
            f.steps_ok,
            f.restores_compared,
            MESSAGES.with(|m| m.get())
        );
        assert!(f.steps_ok > 1000 && f.restores_compared > 100, "seed {seed}: the driver rarely got anywhere");
        for (t, n) in total.iter_mut().zip(&f.calls_per_kind) {
            *t += n;
        }
    }
    eprintln!("fuzz: seeds {seeds:?}, {total:?} calls ({}) in {:.1} s", names.join(", "), started.elapsed().as_secs_f64());
    assert!(total.iter().all(|&n| n >= 100_000 || calls < default_calls || seeds.len() < 3), "fewer than 10^5 calls per FMU kind: {total:?}");
}
