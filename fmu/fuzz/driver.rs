//! The seeded random driver of FMI 2.0 (and FMI 3.0, [`Std`]) call sequences through the C ABI, shared by the
//! fuzz tests of the FMU crates (`fmu/fosmc/tests/fuzz.rs`, `fmu/mujoco/tests/fuzz.rs`; each includes this
//! file with `#[path = "../../fuzz/driver.rs"] mod driver;`). It calls the exported `fmi2*` functions of
//! the shared library's crate the test binary names `fmu` (`use fosmc_fmu_cdylib as fmu;`: both
//! libraries export the same symbol names, so one test binary links one of them), as a host calls them, on several live instances of the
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
use fmu_glue::fmi3::types::{Fmi3InstanceEnvironment, Fmi3Status, Fmi3String};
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
pub fn kind_of<M: Model>(
    name: &'static str,
    model: M,
    good_reals: &[(&str, &[f64])],
    dt: f64,
    resources: &str,
    needs_resources: bool,
) -> Kind {
    let table = model.variables();
    let vr_of = |n: &str| {
        table.iter().find(|v: &&Variable<M>| v.name == n).unwrap_or_else(|| panic!("{name}: no variable {n}")).vr
    };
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
/// library (a query that changes nothing), which the glue must allow: it holds no reference into the
/// instance while the logger runs.
unsafe extern "C" fn logger(
    env: Fmi2ComponentEnvironment,
    _name: Fmi2String,
    _status: Fmi2Status,
    _cat: Fmi2String,
    _fmt: Fmi2String,
    msg: *const c_char,
) {
    unsafe { on_message(env, msg) }
}

/// FMI 3.0's logger (`fmi3LogMessageCallback`: no instance name, no format).
unsafe extern "C" fn logger3(env: Fmi3InstanceEnvironment, _status: Fmi3Status, _cat: Fmi3String, msg: Fmi3String) {
    unsafe { on_message(env, msg) }
}

unsafe fn on_message(env: *mut c_void, msg: *const c_char) {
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
        let (c, standard) = REENTER.with(|r| r.get());
        let mut t = 0.0;
        // SAFETY: re-entry with a valid out-pointer; the handle is checked by the registry.
        let s = unsafe { standard.time(c, &mut t) };
        assert!(matches!(s, Fmi2Status::Ok | Fmi2Status::Error), "re-entrant call returned {s:?}");
    }
    IN_LOGGER.with(|f| f.set(false));
}

thread_local! {
    static REENTER: Cell<(Fmi2Component, Std)> = const { Cell::new((null_mut(), Std::Fmi2)) };
}

type Variadic = unsafe extern "C" fn(Fmi2ComponentEnvironment, Fmi2String, Fmi2Status, Fmi2String, Fmi2String, ...);

fn callbacks(env: *mut c_void) -> Fmi2CallbackFunctions {
    type Fixed =
        unsafe extern "C" fn(Fmi2ComponentEnvironment, Fmi2String, Fmi2Status, Fmi2String, Fmi2String, *const c_char);
    // SAFETY: see `logger`: same fixed arguments, one pointer argument after them.
    let logger: Variadic = unsafe { std::mem::transmute::<Fixed, Variadic>(logger) };
    Fmi2CallbackFunctions {
        logger: Some(logger),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: env,
    }
}

/// FMI 3.0's status as FMI 2.0's (the same numbers), so that the shadow checks both alike.
fn status(s: Fmi3Status) -> Fmi2Status {
    match s {
        Fmi3Status::Ok => Fmi2Status::Ok,
        Fmi3Status::Warning => Fmi2Status::Warning,
        Fmi3Status::Discard => Fmi2Status::Discard,
        Fmi3Status::Error => Fmi2Status::Error,
        Fmi3Status::Fatal => Fmi2Status::Fatal,
    }
}

/// Which standard's functions the driver calls (the same instance behind both): each call of the driver
/// as FMI 2.0 or FMI 3.0 spells it, with FMI 3.0's status read as FMI 2.0's. Where the standards differ,
/// the driver's expectations ask it ([`Std::time_readable`], [`Std::setup`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Std {
    Fmi2,
    Fmi3,
}

impl Std {
    /// Instantiate: `bad_type` asks for what the FMU refuses at once (FMI 2.0: Model Exchange; FMI 3.0:
    /// Event Mode); `resources` is the kind's `file:` URI, or a bad location of either standard's form.
    unsafe fn instantiate(
        self,
        name: Option<&CString>,
        guid: Option<&CString>,
        bad_type: bool,
        resources: Option<&CString>,
        env: *mut c_void,
        logging_on: bool,
    ) -> Fmi2Component {
        let p = |s: Option<&CString>| s.map_or(null(), |s| s.as_ptr());
        match self {
            Std::Fmi2 => {
                let cb = callbacks(env);
                unsafe {
                    crate::fmu::fmi2Instantiate(
                        p(name),
                        if bad_type { 0 } else { 1 },
                        p(guid),
                        p(resources),
                        &cb,
                        0,
                        i32::from(logging_on),
                    )
                }
            }
            Std::Fmi3 => {
                // FMI 3.0 passes the resources as a path: the URI's, without `file://`.
                let path = resources.map(|r| {
                    let uri = r.to_str().expect("UTF-8");
                    CString::new(uri.strip_prefix("file://").unwrap_or("relative/resources")).unwrap()
                });
                unsafe {
                    crate::fmu::fmi3InstantiateCoSimulation(
                        p(name),
                        p(guid),
                        p(path.as_ref()),
                        0,
                        u8::from(logging_on),
                        u8::from(bad_type),
                        0,
                        null(),
                        0,
                        env,
                        Some(logger3),
                        None,
                    )
                }
            }
        }
    }

    unsafe fn free_instance(self, c: Fmi2Component) {
        match self {
            Std::Fmi2 => unsafe { crate::fmu::fmi2FreeInstance(c) },
            Std::Fmi3 => unsafe { crate::fmu::fmi3FreeInstance(c) },
        }
    }

    /// FMI 2.0: `fmi2SetupExperiment` (allowed when instantiated); FMI 3.0: `fmi3EnterConfigurationMode`,
    /// always refused (no structural parameters). Returns the status and whether it must be fmi2OK.
    unsafe fn setup(self, c: Fmi2Component, mode: Mode) -> (Fmi2Status, bool) {
        match self {
            Std::Fmi2 => {
                (unsafe { crate::fmu::fmi2SetupExperiment(c, 0, 0.0, 0.0, 1, 1e6) }, mode == Mode::Instantiated)
            }
            Std::Fmi3 => (status(unsafe { crate::fmu::fmi3EnterConfigurationMode(c) }), false),
        }
    }

    unsafe fn enter_initialization_mode(self, c: Fmi2Component) -> Fmi2Status {
        match self {
            Std::Fmi2 => unsafe { crate::fmu::fmi2EnterInitializationMode(c) },
            Std::Fmi3 => status(unsafe { crate::fmu::fmi3EnterInitializationMode(c, 0, 0.0, 0.0, 1, 1e6) }),
        }
    }

    unsafe fn exit_initialization_mode(self, c: Fmi2Component) -> Fmi2Status {
        match self {
            Std::Fmi2 => unsafe { crate::fmu::fmi2ExitInitializationMode(c) },
            Std::Fmi3 => status(unsafe { crate::fmu::fmi3ExitInitializationMode(c) }),
        }
    }

    /// A step; FMI 3.0's out-parameters must say: no event, no termination, no early return, and (when it
    /// succeeded) the time t + h reached.
    unsafe fn do_step(self, c: Fmi2Component, t: f64, h: f64) -> Fmi2Status {
        match self {
            Std::Fmi2 => unsafe { crate::fmu::fmi2DoStep(c, t, h, 1) },
            Std::Fmi3 => {
                let (mut event, mut terminate, mut early, mut last) = (7u8, 7u8, 7u8, f64::NAN);
                let s = status(unsafe {
                    crate::fmu::fmi3DoStep(c, t, h, 1, &mut event, &mut terminate, &mut early, &mut last)
                });
                if s == Fmi2Status::Ok {
                    assert_eq!((event, terminate, early), (0, 0, 0), "fmi3DoStep's flags");
                    assert!(
                        (last - (t + h)).abs() <= 1e-9 * (t + h).abs().max(1.0),
                        "lastSuccessfulTime {last}, expected {}",
                        t + h
                    );
                }
                s
            }
        }
    }

    unsafe fn get_real(self, c: Fmi2Component, vr: *const u32, n: usize, out: *mut f64) -> Fmi2Status {
        match self {
            Std::Fmi2 => unsafe { crate::fmu::fmi2GetReal(c, vr, n, out) },
            Std::Fmi3 => status(unsafe { crate::fmu::fmi3GetFloat64(c, vr, n, out, n) }),
        }
    }

    unsafe fn set_real(self, c: Fmi2Component, vr: *const u32, n: usize, values: *const f64) -> Fmi2Status {
        match self {
            Std::Fmi2 => unsafe { crate::fmu::fmi2SetReal(c, vr, n, values) },
            Std::Fmi3 => status(unsafe { crate::fmu::fmi3SetFloat64(c, vr, n, values, n) }),
        }
    }

    unsafe fn get_integer(self, c: Fmi2Component, vr: *const u32, n: usize, out: *mut i32) -> Fmi2Status {
        match self {
            Std::Fmi2 => unsafe { crate::fmu::fmi2GetInteger(c, vr, n, out) },
            Std::Fmi3 => status(unsafe { crate::fmu::fmi3GetInt32(c, vr, n, out, n) }),
        }
    }

    unsafe fn reset(self, c: Fmi2Component) -> Fmi2Status {
        match self {
            Std::Fmi2 => unsafe { crate::fmu::fmi2Reset(c) },
            Std::Fmi3 => status(unsafe { crate::fmu::fmi3Reset(c) }),
        }
    }

    unsafe fn terminate(self, c: Fmi2Component) -> Fmi2Status {
        match self {
            Std::Fmi2 => unsafe { crate::fmu::fmi2Terminate(c) },
            Std::Fmi3 => status(unsafe { crate::fmu::fmi3Terminate(c) }),
        }
    }

    unsafe fn get_state(self, c: Fmi2Component, st: *mut Fmi2FmuState) -> Fmi2Status {
        match self {
            Std::Fmi2 => unsafe { crate::fmu::fmi2GetFMUstate(c, st) },
            Std::Fmi3 => status(unsafe { crate::fmu::fmi3GetFMUState(c, st) }),
        }
    }

    unsafe fn set_state(self, c: Fmi2Component, st: Fmi2FmuState) -> Fmi2Status {
        match self {
            Std::Fmi2 => unsafe { crate::fmu::fmi2SetFMUstate(c, st) },
            Std::Fmi3 => status(unsafe { crate::fmu::fmi3SetFMUState(c, st) }),
        }
    }

    unsafe fn free_state(self, c: Fmi2Component, st: *mut Fmi2FmuState) -> Fmi2Status {
        match self {
            Std::Fmi2 => unsafe { crate::fmu::fmi2FreeFMUstate(c, st) },
            Std::Fmi3 => status(unsafe { crate::fmu::fmi3FreeFMUState(c, st) }),
        }
    }

    unsafe fn state_size(self, c: Fmi2Component, st: Fmi2FmuState, size: *mut usize) -> Fmi2Status {
        match self {
            Std::Fmi2 => unsafe { crate::fmu::fmi2SerializedFMUstateSize(c, st, size) },
            Std::Fmi3 => status(unsafe { crate::fmu::fmi3SerializedFMUStateSize(c, st, size) }),
        }
    }

    unsafe fn serialize(self, c: Fmi2Component, st: Fmi2FmuState, buffer: *mut u8, size: usize) -> Fmi2Status {
        match self {
            Std::Fmi2 => unsafe { crate::fmu::fmi2SerializeFMUstate(c, st, buffer as *mut c_char, size) },
            Std::Fmi3 => status(unsafe { crate::fmu::fmi3SerializeFMUState(c, st, buffer, size) }),
        }
    }

    unsafe fn deserialize(self, c: Fmi2Component, buffer: *const u8, size: usize, st: *mut Fmi2FmuState) -> Fmi2Status {
        match self {
            Std::Fmi2 => unsafe { crate::fmu::fmi2DeSerializeFMUstate(c, buffer as *const c_char, size, st) },
            Std::Fmi3 => status(unsafe { crate::fmu::fmi3DeserializeFMUState(c, buffer, size, st) }),
        }
    }

    /// The FMU's time: FMI 2.0's `fmi2GetRealStatus(fmi2LastSuccessfulTime)`, FMI 3.0's independent
    /// variable (value reference 0).
    unsafe fn time(self, c: Fmi2Component, t: *mut f64) -> Fmi2Status {
        match self {
            Std::Fmi2 => unsafe { crate::fmu::fmi2GetRealStatus(c, FMI2_LAST_SUCCESSFUL_TIME, t) },
            Std::Fmi3 => status(unsafe { crate::fmu::fmi3GetFloat64(c, &0, 1, t, 1) }),
        }
    }

    /// Whether [`Std::time`] answers in `mode` (FMI 2.0: after initialization; FMI 3.0: wherever variables
    /// are read), and whether its value is the shadow's time there.
    fn time_readable(self, mode: Mode) -> (bool, bool) {
        match (self, mode) {
            (_, Mode::Step | Mode::Terminated) => (true, true),
            (Std::Fmi3, Mode::Init) => (true, true),
            // After a failed step the FMU's time is not the shadow's.
            (Std::Fmi3, Mode::Error) => (true, false),
            _ => (false, false),
        }
    }

    unsafe fn set_debug_logging(self, c: Fmi2Component, on: bool) -> Fmi2Status {
        match self {
            Std::Fmi2 => unsafe { crate::fmu::fmi2SetDebugLogging(c, i32::from(on), 0, null()) },
            Std::Fmi3 => status(unsafe { crate::fmu::fmi3SetDebugLogging(c, u8::from(on), 0, null()) }),
        }
    }
}

struct Fuzz {
    std: Std,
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
        panic!("fuzz {:?} seed {} call {}: {what} (last message logged: {last})", self.std, self.seed, self.call);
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
        let (name, guid, fmu_type, resources): (Option<CString>, Option<CString>, i32, Option<CString>) = match variant
        {
            0 => (None, Some(good), 1, res),
            1 => (Some(CString::new("").unwrap()), Some(good), 1, res),
            2 => (Some(CString::new("x").unwrap()), Some(CString::new("{not-a-guid}").unwrap()), 1, res),
            3 => (Some(CString::new("x").unwrap()), Some(good), 0, res),
            // No file: URI (FMI 3.0: no absolute path): refused by a model loaded from its resources, a warning
            // for one that needs none.
            4 => (Some(CString::new("x").unwrap()), Some(good), 1, Some(CString::new("http://example.org/r").unwrap())),
            5 => (Some(CString::new("x").unwrap()), None, 1, res),
            // A model loaded from its resources: none, or a folder that does not exist, is refused.
            7 if needs && self.rng.chance(0.5) => (Some(CString::new("x").unwrap()), Some(good), 1, None),
            7 if needs => (
                Some(CString::new("x").unwrap()),
                Some(good),
                1,
                Some(CString::new("file:///nonexistent/resources").unwrap()),
            ),
            _ => (
                Some(CString::new(format!("fuzz-{}", self.call)).unwrap()),
                Some(good),
                1,
                Some(self.kinds[k].resources.clone()),
            ),
        };
        let good = variant == 6 || (matches!(variant, 4 | 7) && !needs);
        let env = Box::new(Cell::new(0u32));
        let env_ptr = &*env as *const Cell<u32> as *mut c_void;
        // SAFETY: valid (or NULL) strings and callbacks that outlive the instance.
        let c = unsafe {
            self.std.instantiate(
                name.as_ref(),
                guid.as_ref(),
                fmu_type != 1,
                resources.as_ref(),
                env_ptr,
                self.rng.below(2) == 1,
            )
        };
        if good {
            if c.is_null() {
                self.fail("a good instantiation returned NULL".into());
            }
            self.live.push(Live {
                kind: k,
                c,
                mode: Mode::Instantiated,
                steps: 0,
                reals: Vec::new(),
                tainted: false,
                states: Vec::new(),
                _env: env,
            });
        } else if !c.is_null() {
            self.fail(format!("an instantiation with bad arguments (variant {variant}) returned an instance"));
        }
    }

    fn free(&mut self, i: usize) {
        let l = self.live.remove(i);
        for (st, ..) in &l.states {
            let mut s = *st;
            // SAFETY: a state of this instance, freed once.
            let status = unsafe { self.std.free_state(l.c, &mut s) };
            assert!(matches!(status, Fmi2Status::Ok | Fmi2Status::Error));
        }
        // SAFETY: a live instance, freed once.
        unsafe { self.std.free_instance(l.c) };
        // A freed pointer is recognised, not read.
        let s = unsafe { self.std.do_step(l.c, 0.0, 1e-3) };
        self.expect(s, Fmi2Status::Error, "a call on a freed instance");
    }

    /// Read the Real outputs (None when reading is not allowed or fails).
    fn outputs(&self, i: usize) -> Option<Vec<f64>> {
        let l = &self.live[i];
        let vrs: Vec<u32> =
            self.kinds[l.kind].vars.iter().filter(|v| v.1 == Causality::Output && v.2 == "Real").map(|v| v.0).collect();
        let mut out = vec![0.0; vrs.len()];
        // SAFETY: arrays of vrs.len() elements.
        let s = unsafe { self.std.get_real(l.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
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
        REENTER.with(|r| r.set((self.live[i].c, self.std)));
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
                // FMI 3.0 has no fmi2SetupExperiment: fmi3EnterConfigurationMode instead, always refused.
                let (s, allowed) = unsafe { self.std.setup(c, mode) };
                if allowed {
                    self.expect(s, Fmi2Status::Ok, "fmi2SetupExperiment");
                } else {
                    self.expect(
                        s,
                        Fmi2Status::Error,
                        "fmi2SetupExperiment out of order, or fmi3EnterConfigurationMode",
                    );
                }
            }
            2 => {
                let s = unsafe { self.std.enter_initialization_mode(c) };
                if mode == Mode::Instantiated {
                    self.expect(s, Fmi2Status::Ok, "fmi2EnterInitializationMode");
                    self.live[i].mode = Mode::Init;
                } else {
                    self.expect(s, Fmi2Status::Error, "fmi2EnterInitializationMode out of order");
                }
            }
            3 | 4 => {
                let s = unsafe { self.std.exit_initialization_mode(c) };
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
                let s = unsafe { self.std.do_step(c, t, h) };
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
                let real_vars: Vec<(u32, Causality)> = k
                    .vars
                    .iter()
                    .filter(|v| v.2 == "Real" && matches!(v.1, Causality::Parameter | Causality::Input))
                    .map(|v| (v.0, v.1))
                    .collect();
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
                let s = unsafe { self.std.set_real(c, &vr, 1, &value) };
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
                    let s = unsafe { self.std.set_real(c, &vr, 1, &undo) };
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
                let Some(&(vr, v)) = (!self.live[i].reals.is_empty()).then(|| self.rng.pick(&self.live[i].reals))
                else {
                    return;
                };
                let mut got = 0.0;
                let s = unsafe { self.std.get_real(c, &vr, 1, &mut got) };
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
                        let s = unsafe { self.std.get_real(c, &99_999, 1, x.as_mut_ptr()) };
                        self.expect(s, Fmi2Status::Error, "fmi2GetReal of an unknown vr");
                        if readable {
                            self.after_error(i, false);
                        }
                    }
                    1 => {
                        let real = k.vars.iter().find(|v| v.2 == "Real").unwrap().0;
                        let s = unsafe { self.std.get_integer(c, &real, 1, n.as_mut_ptr()) };
                        self.expect(s, Fmi2Status::Error, "fmi2GetInteger of a Real");
                        if readable {
                            self.after_error(i, false);
                        }
                    }
                    _ => {
                        let real = k.vars.iter().find(|v| v.2 == "Real").unwrap().0;
                        let s = unsafe { self.std.get_real(c, &real, 1, null_mut()) };
                        self.expect(s, Fmi2Status::Error, "fmi2GetReal into NULL");
                        // Refused: the mode does not change.
                    }
                }
            }
            14 => {
                let s = unsafe { self.std.reset(c) };
                self.expect(s, Fmi2Status::Ok, "fmi2Reset");
                let l = &mut self.live[i];
                (l.mode, l.steps, l.tainted) = (Mode::Instantiated, 0, false);
                l.reals.clear();
            }
            15 => {
                let s = unsafe { self.std.terminate(c) };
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
                let s = unsafe { self.std.get_state(c, &mut st) };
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
                let s = unsafe { self.std.set_state(c, st) };
                self.expect(s, Fmi2Status::Ok, "fmi2SetFMUstate of its own state");
                {
                    let l = &mut self.live[i];
                    (l.mode, l.steps, l.tainted, l.reals) = (smode, steps, tainted, reals);
                }
                if let Some(before) = outputs {
                    match self.outputs(i) {
                        Some(now) if now.iter().zip(&before).all(|(a, b)| a.to_bits() == b.to_bits()) => {
                            self.restores_compared += 1
                        }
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
                self.expect(unsafe { self.std.state_size(c, st, &mut size) }, Fmi2Status::Ok, "size");
                self.expect(unsafe { self.std.state_size(c, st, null_mut()) }, Fmi2Status::Error, "size into NULL");
                let mut buf = vec![0u8; size];
                if size > 0 {
                    let s = unsafe { self.std.serialize(c, st, buf.as_mut_ptr(), size - 1) };
                    self.expect(s, Fmi2Status::Error, "a buffer one byte short");
                }
                self.expect(unsafe { self.std.serialize(c, st, buf.as_mut_ptr(), size) }, Fmi2Status::Ok, "serialise");
                let variant = self.rng.below(4);
                let mut bytes = buf.clone();
                match variant {
                    1 => bytes.truncate(self.rng.below(size.max(1))),
                    2 => {
                        let at = self.rng.below(size.max(1));
                        bytes[at] ^= 1 << self.rng.below(7);
                    }
                    3 => bytes = b"{\"guid\":\"{other}\",\"mode\":\"Error\",\"start_time\":0,\"model\":{}}".to_vec(),
                    _ => {}
                }
                let mut out: Fmi2FmuState = null_mut();
                let s = unsafe { self.std.deserialize(c, bytes.as_ptr(), bytes.len(), &mut out) };
                match (variant, s) {
                    (0, Fmi2Status::Ok) => {
                        // serialise(deserialise(b)) = b
                        let mut again = vec![0u8; size];
                        self.expect(
                            unsafe { self.std.serialize(c, out, again.as_mut_ptr(), size) },
                            Fmi2Status::Ok,
                            "re-serialise",
                        );
                        if again != buf {
                            self.fail("serialise(deserialise(b)) != b".into());
                        }
                    }
                    (0, other) => self.fail(format!("deserialising its own bytes returned {other:?}")),
                    (_, Fmi2Status::Ok | Fmi2Status::Error) => {}
                    (_, other) => self.fail(format!("deserialising edited bytes returned {other:?}")),
                }
                if !out.is_null() {
                    self.expect(
                        unsafe { self.std.free_state(c, &mut out) },
                        Fmi2Status::Ok,
                        "free a deserialised state",
                    );
                    // Freed: now refused, and the instance is unharmed.
                    self.expect(unsafe { self.std.set_state(c, out) }, Fmi2Status::Error, "NULL state");
                }
            }
            _ => {
                // Status queries, a foreign state pointer, debug logging.
                let mut t = 0.0;
                match self.rng.below(4) {
                    0 => {
                        let s = unsafe { self.std.time(c, &mut t) };
                        match self.std.time_readable(mode) {
                            (true, exact) => {
                                self.expect(s, Fmi2Status::Ok, "the FMU's time");
                                if exact && (t - now).abs() > 1e-9 * now.max(1.0) {
                                    self.fail(format!("time {t}, expected {now}"));
                                }
                            }
                            (false, _) => self.expect(s, Fmi2Status::Error, "the FMU's time out of order"),
                        }
                    }
                    1 => {
                        let s = unsafe { self.std.time(c, null_mut()) };
                        self.expect(s, Fmi2Status::Error, "fmi2GetRealStatus into NULL");
                    }
                    2 => {
                        let mut local = 0u64;
                        let foreign = &mut local as *mut u64 as Fmi2FmuState;
                        let s = unsafe { self.std.set_state(c, foreign) };
                        self.expect(s, Fmi2Status::Error, "a foreign FMU state pointer");
                    }
                    _ => {
                        let s = unsafe { self.std.set_debug_logging(c, self.rng.below(2) == 1) };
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
/// kind unless `FUZZ_CALLS` says how many per seed; assert at least 10⁵ calls on each kind. FMI 2.0's
/// functions; [`run_as`] for FMI 3.0's.
pub fn run(kinds: &dyn Fn() -> Vec<Kind>) {
    run_as(Std::Fmi2, kinds)
}

/// [`run`] through the functions of `std`.
pub fn run_as(std: Std, kinds: &dyn Fn() -> Vec<Kind>) {
    let names: Vec<&str> = kinds().iter().map(|k| k.name).collect();
    let default_calls = CALLS_PER_KIND * names.len() as u64;
    let seeds: Vec<u64> = std::env::var("FUZZ_SEEDS")
        .map(|s| s.split(',').map(|x| x.trim().parse().expect("FUZZ_SEEDS: comma-separated integers")).collect())
        .unwrap_or_else(|_| vec![1, 2, 3]);
    let calls: u64 =
        std::env::var("FUZZ_CALLS").map(|s| s.parse().expect("FUZZ_CALLS: an integer")).unwrap_or(default_calls);
    let started = std::time::Instant::now();
    let mut total = vec![0u64; names.len()];
    for &seed in &seeds {
        let kinds = kinds();
        let mut f = Fuzz {
            std,
            seed,
            call: 0,
            rng: Rng(seed),
            calls_per_kind: vec![0; kinds.len()],
            kinds,
            live: Vec::new(),
            steps_ok: 0,
            restores_compared: 0,
        };
        while f.call < calls {
            f.call += 1;
            f.step();
        }
        while !f.live.is_empty() {
            f.free(0);
        }
        let per_kind: Vec<String> =
            f.calls_per_kind.iter().zip(&names).map(|(n, k)| format!("{n} calls on {k} instances")).collect();
        eprintln!(
            "fuzz {std:?} seed {seed}: {} ({} steps taken, {} restores compared), {} log messages",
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
    eprintln!(
        "fuzz {std:?}: seeds {seeds:?}, {total:?} calls ({}) in {:.1} s",
        names.join(", "),
        started.elapsed().as_secs_f64()
    );
    assert!(
        total.iter().all(|&n| n >= 100_000 || calls < default_calls || seeds.len() < 3),
        "fewer than 10^5 calls per FMU kind: {total:?}"
    );
}
