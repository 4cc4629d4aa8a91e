//! What guards every exported call: the instance handle (NULL or foreign pointers), the state machine,
//! `catch_unwind` (a panic becomes `fmi2Fatal`), and the conversion of C arrays into slices with NULL
//! checks.

use std::any::Any;
use std::collections::HashSet;
use std::ffi::{c_void, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Mutex, MutexGuard, OnceLock};

use super::types::{Fmi2Component, Fmi2FmuState, Fmi2Status, Fmi2String};
use crate::component::DynInstance;
use crate::instance::{CallResult, FmuError};
use crate::state::SavedState;
use crate::state_machine::Call;

/// What `fmi2Component` points to.
#[repr(C)]
pub struct Handle {
    /// The instance.
    pub instance: Box<dyn DynInstance>,
}

/// Addresses of the live instances and saved states this library handed out. A pointer is used only
/// after it was found here, so a freed, foreign or garbage pointer is recognised without reading the
/// memory behind it.
struct Registry {
    components: HashSet<usize>,
    states: HashSet<usize>,
}

/// Instances found live in the registry, remembered so that the calls that follow skip its lock: a host
/// calls one instance many times in a row (set inputs, step, get outputs), and the lock cost a third of
/// the glue's time per `fmi2DoStep` cycle. Slot `address` ([`Found::slot`]) holds an address only
/// while it is registered: it is written with an address just found in the registry and cleared when
/// that address is released, both under the registry's lock, so an equal slot proves what a lookup would.
/// Freeing an instance while it is being called is the host's error by FMI 2.0 §2.1.4 (as with the lock,
/// which is released before the call runs). Several slots, so that hosts that call several instances
/// (from one thread or several) keep each one's. A global cache instead of the thread-local one it
/// replaces: a thread-local in a shared library is a call of `__tls_get_addr` on every access.
///
/// Measured side by side (`cargo bench -p fosmc-fmu --bench controller_step`, `floor/direct-fmi2GetReal-0`,
/// the guard alone, on the project's shared 2-core machine): 10.5-10.8 ns a call with this cache, against
/// 29-31 ns with a lookup under the lock at every call (23-28 ns even with an address hasher of its own for
/// the registry); with the cache the registry's hasher no longer matters (10.8 ns with that hasher, 10.5 ns
/// with the standard one, which the registry therefore uses). A whole controller sample through the glue
/// (`direct/ismc`: set, step, get) took 170-195 ns with the cache, 160-235 ns without (noisy).
struct Found([AtomicUsize; Found::SLOTS]);

impl Found {
    const SLOTS: usize = 64;

    fn slot(&self, address: usize) -> &AtomicUsize {
        // Allocations are 16-byte aligned: drop the low bits, then spread the rest (Fibonacci hashing).
        &self.0[((address as u64 >> 4).wrapping_mul(0x9e37_79b9_7f4a_7c15) >> 58) as usize]
    }

    /// Whether `address` is remembered as live.
    #[inline]
    fn contains(&self, address: usize) -> bool {
        self.slot(address).load(Ordering::Acquire) == address
    }

    /// Remember `address`, just found in the registry (call it holding the registry's lock).
    fn remember(&self, _registry: &Registry, address: usize) {
        self.slot(address).store(address, Ordering::Release);
    }

    /// Forget `address`, being released (call it holding the registry's lock).
    fn forget(&self, _registry: &Registry, address: usize) {
        let _ = self.slot(address).compare_exchange(address, 0, Ordering::AcqRel, Ordering::Acquire);
    }
}

static FOUND: Found = Found([const { AtomicUsize::new(0) }; Found::SLOTS]);

fn registry() -> MutexGuard<'static, Registry> {
    static REGISTRY: OnceLock<Mutex<Registry>> = OnceLock::new();
    REGISTRY
        .get_or_init(|| Mutex::new(Registry { components: HashSet::default(), states: HashSet::default() }))
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner())
}

impl Handle {
    /// Box a new instance, register it and hand out the pointer.
    pub fn into_component(instance: Box<dyn DynInstance>) -> Fmi2Component {
        let c = Box::into_raw(Box::new(Handle { instance })) as *mut c_void;
        registry().components.insert(c as usize);
        c
    }

    /// Release an instance handed out by [`Handle::into_component`]; false (and nothing done) for a
    /// pointer that is not a live instance.
    pub fn release(c: Fmi2Component) -> bool {
        {
            let mut registry = registry();
            if !registry.components.remove(&(c as usize)) {
                return false;
            }
            FOUND.forget(&registry, c as usize);
        }
        // SAFETY: it was registered by into_component (a Box<Handle>) and is unregistered now, once.
        drop(unsafe { Box::from_raw(c as *mut Handle) });
        true
    }
}

/// Register a saved state and hand out its pointer.
pub fn into_state(saved: SavedState) -> Fmi2FmuState {
    let p = Box::into_raw(Box::new(saved)) as Fmi2FmuState;
    registry().states.insert(p as usize);
    p
}

/// Free a saved state handed out by [`into_state`]; false for a pointer that is not a live state.
pub fn release_state(state: Fmi2FmuState) -> bool {
    if !registry().states.remove(&(state as usize)) {
        return false;
    }
    // SAFETY: registered by into_state (a Box<SavedState>) and unregistered now, once.
    drop(unsafe { Box::from_raw(state as *mut SavedState) });
    true
}

/// The handle behind `c`, or None for NULL or a pointer that is not a live instance of this library.
///
/// # Safety
/// The host must not free or use the same instance on another thread during the call (FMI 2.0 2.1.4).
#[inline]
pub unsafe fn handle<'a>(c: Fmi2Component) -> Option<&'a mut Handle> {
    let address = c as usize;
    // An instance found live before and not released since (inline: every call asks); else the registry.
    if c.is_null() || !FOUND.contains(address) && !look_up(address) {
        return None;
    }
    // SAFETY: registered, so a live Box<Handle> of ours.
    Some(unsafe { &mut *(c as *mut Handle) })
}

/// Whether `address` is a live instance (the registry, under its lock); remembered in [`FOUND`] if so.
#[cold]
fn look_up(address: usize) -> bool {
    let registry = registry();
    if !registry.components.contains(&address) {
        return false;
    }
    // Under the lock: no release can come between the lookup and this.
    FOUND.remember(&registry, address);
    true
}

/// The text of a panic payload.
pub fn panic_message(payload: &(dyn Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".to_string())
}

/// Run `body` for `call` on the instance behind `c`: the one guarded path of every `fmi2*` and `fmi3*`
/// function that takes an instance. It checks the handle (the live-instance registry) and the state
/// machine, logs the call (`logCalls`), catches panics (fmi2Fatal), turns errors into a logged status (see
/// [`crate::instance`]) and hands the queued messages to the host's logger. `body` converts the C
/// arguments (after the state machine, so that an illegal call is reported as such whatever its
/// arguments) and calls the instance.
///
/// # Safety
/// As [`handle`].
#[inline]
pub unsafe fn with_instance(
    c: Fmi2Component,
    call: Call,
    describe: impl FnOnce() -> String,
    body: impl FnOnce(&mut dyn DynInstance) -> CallResult<Fmi2Status>,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    let Some(handle) = (unsafe { handle(c) }) else { return not_an_instance(call) };
    let instance: &mut dyn DynInstance = handle.instance.as_mut();
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        let mut describe = Some(describe);
        let result = instance
            .begin(call, &mut || format!("{}({})", call.name(), describe.take().map(|d| d()).unwrap_or_default()))
            .and_then(|()| body(&mut *instance));
        instance.end(call, result)
    }));
    match outcome {
        // The usual call: nothing to say, no queue to move.
        Ok((status, false)) => status,
        other => conclude(instance, call, other),
    }
}

#[cold]
fn not_an_instance(call: Call) -> Fmi2Status {
    let handle = call.in_standard("fmi2Component", "fmi3Instance");
    eprintln!("fmu-glue: {}: the {handle} is NULL or not an instance of this FMU", call.name());
    Fmi2Status::Error
}

/// The status of a guarded call that logged something or panicked (out of line), from its outcome: a
/// panic makes it fmi2Fatal; queued messages go out.
#[cold]
fn conclude(
    instance: &mut dyn DynInstance,
    call: Call,
    outcome: std::thread::Result<(Fmi2Status, bool)>,
) -> Fmi2Status {
    let status = match outcome {
        Ok((status, _)) => status,
        Err(payload) => {
            let what = panic_message(payload.as_ref());
            instance.fatal(call, &what)
        }
    };
    // The messages go to the host only now, through a copy of its callback: no reference into the
    // instance is used past this point, so a logger that calls back into the FMU is safe.
    // (The sink, which owns a copy of the instance name, is cloned only when there is something to send.)
    let messages = instance.logger().take_messages();
    if !messages.is_empty() {
        instance.logger().sink().deliver(messages);
    }
    status
}

/// A C array of `n` elements as a slice (NULL is allowed only for `n = 0`). Bad arguments are refused:
/// the call returns `fmi2Error` and the instance stays as it was (argument errors say nothing about its
/// health).
///
/// # Safety
/// A non-NULL `p` must point to `n` initialised elements valid for the call.
pub unsafe fn slice_in<'a, T>(p: *const T, n: usize, what: &str) -> CallResult<&'a [T]> {
    if n == 0 {
        Ok(&[])
    } else if p.is_null() {
        Err(FmuError::refused(format!("argument {what} is NULL with {n} elements")))
    } else {
        // SAFETY: non-NULL with n elements by the caller's contract.
        Ok(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

/// A writable C array of `n` elements as a slice.
///
/// # Safety
/// A non-NULL `p` must point to `n` writable elements valid for the call.
pub unsafe fn slice_out<'a, T>(p: *mut T, n: usize, what: &str) -> CallResult<&'a mut [T]> {
    if n == 0 {
        Ok(&mut [])
    } else if p.is_null() {
        Err(FmuError::refused(format!("argument {what} is NULL with {n} elements")))
    } else {
        // SAFETY: non-NULL with n writable elements by the caller's contract.
        Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

/// A writable out-parameter (`size_t*`, `fmi2Real*`, ...).
///
/// # Safety
/// A non-NULL `p` must be valid for writes.
pub unsafe fn out_param<'a, T>(p: *mut T, what: &str) -> CallResult<&'a mut T> {
    // SAFETY: checked for NULL; valid for writes by the caller's contract.
    unsafe { p.as_mut() }.ok_or_else(|| FmuError::refused(format!("argument {what} is NULL")))
}

/// A C string argument, if not NULL (invalid UTF-8 is replaced).
///
/// # Safety
/// A non-NULL `s` must be NUL-terminated.
pub unsafe fn string_arg(s: Fmi2String) -> Option<String> {
    // SAFETY: NUL-terminated by the caller's contract.
    (!s.is_null()).then(|| unsafe { CStr::from_ptr(s) }.to_string_lossy().into_owned())
}

/// The saved state behind an `fmi2FMUstate`, checked to be a live one of ours.
///
/// # Safety
/// As [`handle`], for the state.
pub unsafe fn saved_state<'a>(state: Fmi2FmuState, what: &str) -> CallResult<&'a mut SavedState> {
    if state.is_null() {
        return Err(FmuError::refused(format!("argument {what} is NULL")));
    }
    if !registry().states.contains(&(state as usize)) {
        return Err(FmuError::refused(format!("{what} is not an FMU state of this FMU (or was freed)")));
    }
    // SAFETY: registered by into_state, so a live Box<SavedState> of ours.
    Ok(unsafe { &mut *(state as *mut SavedState) })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::instance::Instance;
    use crate::logging::Logger;
    use crate::state_machine::Mode;
    use crate::testing::Counter;

    /// No path of the models is known to panic, so the guard itself is given a body that panics: the
    /// panic must stop at `with_instance`, which returns fmi2Fatal, leaves the instance in the fatal
    /// state and refuses every later call but free.
    #[test]
    fn a_panic_in_a_call_becomes_fatal_and_is_contained() {
        const SET_REAL: Call =
            Call::of(&crate::state_machine::Function::new("fmi2SetReal", crate::state_machine::WRITE));
        let logger = Logger::new(None, std::ptr::null_mut(), "panic", false);
        let instance: Box<dyn DynInstance> = Box::new(Instance::new("guid", logger, None, Counter::default()));
        let c = Handle::into_component(instance);
        // fmi2SetReal is allowed right after instantiation, so the body runs (and panics).
        let status = unsafe { with_instance(c, SET_REAL, String::new, |_| panic!("a bug in a model")) };
        assert_eq!(status, Fmi2Status::Fatal);
        let mode = unsafe { handle(c) }.map(|h| h.instance.mode());
        assert_eq!(mode, Some(Mode::Fatal));
        let again = unsafe { with_instance(c, SET_REAL, String::new, |_| Ok(Fmi2Status::Ok)) };
        assert_eq!(again, Fmi2Status::Error, "after fmi2Fatal only fmi2FreeInstance is allowed");
        assert!(Handle::release(c));
        assert!(!Handle::release(c), "a second release of the same pointer is refused");
    }

    /// An instance found (and so remembered in FOUND) is no longer found once released, while the others
    /// still are; a pointer that was never an instance is not found.
    #[test]
    fn a_released_instance_is_forgotten() {
        let new = |name| {
            let logger = Logger::new(None, std::ptr::null_mut(), name, false);
            Handle::into_component(Box::new(Instance::new("guid", logger, None, Counter::default())))
        };
        let (a, b) = (new("a"), new("b"));
        for _ in 0..2 {
            assert!(unsafe { handle(a) }.is_some() && unsafe { handle(b) }.is_some());
        }
        assert!(Handle::release(a));
        assert!(unsafe { handle(a) }.is_none(), "a freed instance must not be found (it was remembered)");
        assert!(unsafe { handle(b) }.is_some());
        let foreign = Box::into_raw(Box::new(0u64)) as Fmi2Component;
        assert!(unsafe { handle(foreign) }.is_none());
        drop(unsafe { Box::from_raw(foreign as *mut u64) });
        assert!(Handle::release(b));
        assert!(unsafe { handle(b) }.is_none());
    }

    #[test]
    fn panic_payloads_are_named() {
        assert_eq!(panic_message(&"static text"), "static text");
        assert_eq!(panic_message(&String::from("owned text")), "owned text");
        assert_eq!(panic_message(&42_i32), "unknown panic");
    }
}
