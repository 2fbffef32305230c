//! The guarded shape every export uses, the registries of instances and FMU states, and the
//! pointer, slice and string helpers. This file, `calls.rs`, `exports.rs` and the logger call in
//! `instance.rs` hold all of the crate's `unsafe`.
//!
//! Every export goes through [`with_instance`]:
//! 1. a null component is refused;
//! 2. the component must be a live instance of this library (a registry of the addresses
//!    fmi2Instantiate returned and fmi2FreeInstance has not yet freed): freeing twice, calling
//!    after free or passing a foreign pointer returns fmi2Error instead of touching freed memory;
//! 3. the call must be allowed in the instance's state (one table, `state.rs`), otherwise it is
//!    an illegal call sequence;
//! 4. the body runs inside `catch_unwind`: no panic crosses the C boundary;
//! 5. the outcome is mapped to an fmi2Status; on fmi2Error the message goes to the logger and the
//!    instance enters the Error state, where only what the standard allows is accepted.
//!
//! The instance registry holds addresses only, so one library serves one model type: the
//! exports are generated for exactly one [`FmuModel`] per build (`exports.rs`, one cargo
//! feature per model), and every instance is one of that model. The FMU-state registry owns the
//! states themselves (handles, copies in and out under its lock; see [`register_state`]).

use std::any::Any;
use std::collections::BTreeMap;
use std::ffi::CStr;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use super::bindings::{
    fmi2Component, fmi2FMUstate, fmi2Status, fmi2Status_fmi2Discard, fmi2Status_fmi2Error,
    fmi2Status_fmi2OK, fmi2Status_fmi2Warning,
};
use super::instance::{Failure, Instance, Outcome, Success};
use super::snapshot::Snapshot;
use super::state::{FmiState, Func};
use crate::fmu::FmuModel;

/// Addresses of the live instances: a fixed table of atomic slots, scanned up to the highest
/// slot ever used, so that the check every call makes takes no lock (instances on different
/// threads never wait for each other).
const SLOTS: usize = 4096;
static INSTANCES: [AtomicUsize; SLOTS] = [const { AtomicUsize::new(0) }; SLOTS];
static HIGH_WATER: AtomicUsize = AtomicUsize::new(0);

fn instance_insert(p: usize) -> bool {
    for (i, slot) in INSTANCES.iter().enumerate() {
        if slot
            .compare_exchange(0, p, Ordering::AcqRel, Ordering::Relaxed)
            .is_ok()
        {
            HIGH_WATER.fetch_max(i + 1, Ordering::AcqRel);
            return true;
        }
    }
    false
}

fn instance_remove(p: usize) -> bool {
    INSTANCES[..HIGH_WATER.load(Ordering::Acquire)]
        .iter()
        .any(|slot| {
            slot.compare_exchange(p, 0, Ordering::AcqRel, Ordering::Relaxed)
                .is_ok()
        })
}

fn instance_contains(p: usize) -> bool {
    INSTANCES[..HIGH_WATER.load(Ordering::Acquire)]
        .iter()
        .any(|slot| slot.load(Ordering::Acquire) == p)
}

/// The live FMU states: the registry owns them. An fmi2FMUstate is a handle into it (a number
/// made from an allocation's address, never dereferenced: nothing a master passes is read as a
/// state), and each state
/// records the instance that wrote it, which frees it with itself (FMI 2.0.2, 2.1.5:
/// fmi2FreeInstance "frees all the allocated memory and other resources that have been
/// allocated by the functions of the FMU interface"). Reading a state clones it under the lock
/// and writing replaces it under the lock, so two instances restoring one state on two threads
/// each get their own copy: no reference to a state ever leaves the lock.
struct StateEntry {
    /// The instance (its address) that wrote the state.
    owner: usize,
    /// A `Snapshot<M>` of the library's one model.
    snapshot: Box<dyn Any + Send>,
    /// The allocation the state's handle is made from (see [`register_state`]), kept for as
    /// long as the state lives.
    _key: Box<u64>,
}

static STATES: Mutex<BTreeMap<usize, StateEntry>> = Mutex::new(BTreeMap::new());

fn states() -> std::sync::MutexGuard<'static, BTreeMap<usize, StateEntry>> {
    STATES.lock().unwrap_or_else(|e| e.into_inner())
}

fn unknown_state() -> Failure {
    Failure(
        "the FMU state is not one this FMU created (or it was freed, or its instance was)".into(),
    )
}

/// Moves a new instance to the heap and registers it: the only `Box::into_raw` of instances.
/// `None` (the instance dropped) when 4096 instances are alive.
pub fn register_instance<M: FmuModel>(instance: Instance<M>) -> Option<fmi2Component> {
    let p = Box::into_raw(Box::new(instance));
    if instance_insert(p as usize) {
        return Some(p as fmi2Component);
    }
    // SAFETY: `p` came from Box::into_raw just above and was never shared.
    drop(unsafe { Box::from_raw(p) });
    None
}

/// Unregisters and drops an instance: the only `Box::from_raw` of instances. `false` if `c` is
/// not a live instance.
pub fn free_instance<M: FmuModel>(c: fmi2Component) -> bool {
    if c.is_null() || !instance_remove(c as usize) {
        return false;
    }
    // SAFETY: `c` was returned by `register_instance` (Box::into_raw) and was still registered,
    // so it is a live, uniquely owned Box<Instance<M>> (one model per library, module docs);
    // it is removed from the registry first, so no later call can reach it.
    let instance = unsafe { Box::from_raw(c as *mut Instance<M>) };
    drop(instance);
    free_states_of(c as usize);
    true
}

/// The live instance behind `c`, if it is one.
///
/// # Safety
/// The master must not call into the same instance from two threads at once (FMI 2.0, 2.1.4);
/// then the returned reference is the only one for the duration of the call.
unsafe fn instance<'a, M: FmuModel>(c: fmi2Component) -> Option<&'a mut Instance<M>> {
    if c.is_null() || !instance_contains(c as usize) {
        return None;
    }
    // SAFETY: registered addresses are live Box<Instance<M>> allocations (see `free_instance`);
    // exclusivity is the caller's contract above.
    Some(unsafe { &mut *(c as *mut Instance<M>) })
}

/// Runs `body` on the instance behind `c` with the guards of the module docs.
pub fn with_instance<M: FmuModel>(
    c: fmi2Component,
    name: &str,
    func: Func,
    body: impl FnOnce(&mut Instance<M>) -> Outcome,
) -> fmi2Status {
    // SAFETY: see `instance`; the reference lives only for this call.
    let Some(inst) = (unsafe { instance::<M>(c) }) else {
        return fmi2Status_fmi2Error;
    };
    if !func.allowed_in(inst.state) {
        let failure = inst.illegal_call(name, func);
        return fail(inst, failure);
    }
    if func != Func::DoStep {
        // logAll: every call (fmi2DoStep logs its time and step itself).
        inst.log_call(name);
    }
    let result = catch_unwind(AssertUnwindSafe(|| body(&mut *inst)));
    match result {
        Ok(Ok(Success::Ok)) => fmi2Status_fmi2OK,
        Ok(Ok(Success::Warning)) => fmi2Status_fmi2Warning,
        Ok(Ok(Success::Discard)) => fmi2Status_fmi2Discard,
        Ok(Err(failure)) => fail(inst, failure),
        Err(panic) => {
            let what = panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_default();
            fail(
                inst,
                Failure(format!("{name}: internal error (please report): {what}")),
            )
        }
    }
}

/// A function no state allows (`Func::never_why`): refused as an illegal call sequence, with
/// the reason, whatever the state; nothing else runs.
pub fn refuse_everywhere<M: FmuModel>(c: fmi2Component, name: &str, func: Func) -> fmi2Status {
    debug_assert!(func.never_why().is_some());
    // SAFETY: see `instance`; the reference lives only for this call.
    let Some(inst) = (unsafe { instance::<M>(c) }) else {
        return fmi2Status_fmi2Error;
    };
    let failure = inst.illegal_call(name, func);
    fail(inst, failure)
}

/// Logs the failure, puts the instance in the Error state, returns fmi2Error.
fn fail<M: FmuModel>(inst: &mut Instance<M>, failure: Failure) -> fmi2Status {
    inst.log_error(&failure.0);
    inst.state = FmiState::Error;
    fmi2Status_fmi2Error
}

/// A slice of `n` elements at `p`; an empty slice for n = 0 (whatever p is), `Err` for a null
/// pointer with n > 0.
///
/// # Safety
/// For n > 0, `p` must point to n valid, initialised elements for the duration of the call (the
/// master's contract for every array argument of FMI 2.0).
pub unsafe fn slice<'a, T>(p: *const T, n: usize, what: &str) -> Result<&'a [T], Failure> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return Err(Failure(format!(
            "{what} is a null pointer with {n} elements"
        )));
    }
    // SAFETY: non-null and the caller's contract above.
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

/// A mutable slice of `n` elements at `p` (as [`slice`]).
///
/// # Safety
/// As [`slice`], and the memory must not be aliased during the call.
pub unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> Result<&'a mut [T], Failure> {
    if n == 0 {
        return Ok(&mut []);
    }
    if p.is_null() {
        return Err(Failure(format!(
            "{what} is a null pointer with {n} elements"
        )));
    }
    // SAFETY: non-null and the caller's contract above.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// A C string argument.
///
/// # Safety
/// `p` is null or points to a NUL-terminated string valid for the call.
pub unsafe fn c_str<'a>(p: *const std::ffi::c_char) -> Option<&'a CStr> {
    if p.is_null() {
        None
    } else {
        // SAFETY: non-null and NUL-terminated by the caller's contract.
        Some(unsafe { CStr::from_ptr(p) })
    }
}

/// Registers a snapshot written by `owner` as a new FMU state; its handle. The handle is the
/// address (8-aligned) plus one of a word allocated for it and freed with it: unique in the whole process
/// while the state lives, also between two loaded copies of one binary (two FMUs exported from
/// one configuration's library, each unzipped apart, number nothing from a common constant),
/// and odd, so that no aligned address a master might pass by mistake is one. It is never
/// dereferenced.
pub fn register_state<M: FmuModel>(owner: fmi2Component, snapshot: Snapshot<M>) -> fmi2FMUstate {
    let key = Box::new(0u64);
    let handle = (&*key as *const u64 as usize) | 1;
    let entry = StateEntry {
        owner: owner as usize,
        snapshot: Box::new(snapshot),
        _key: key,
    };
    states().insert(handle, entry);
    handle as fmi2FMUstate
}

/// Replaces the content of a live FMU state (fmi2GetFMUstate with a state given); `owner` is
/// now the instance that frees it.
pub fn overwrite_state<M: FmuModel>(
    owner: fmi2Component,
    s: fmi2FMUstate,
    snapshot: Snapshot<M>,
) -> Result<(), Failure> {
    let mut registry = states();
    let entry = registry.get_mut(&(s as usize)).ok_or_else(unknown_state)?;
    entry.owner = owner as usize;
    entry.snapshot = Box::new(snapshot);
    Ok(())
}

/// A copy of the live FMU state behind `s`.
pub fn state_copy<M: FmuModel>(s: fmi2FMUstate) -> Result<Snapshot<M>, Failure> {
    let registry = states();
    registry
        .get(&(s as usize))
        .and_then(|e| e.snapshot.downcast_ref::<Snapshot<M>>())
        .cloned()
        .ok_or_else(unknown_state)
}

/// Unregisters and drops an FMU state.
pub fn free_state(s: fmi2FMUstate) -> Result<(), Failure> {
    let entry = states().remove(&(s as usize));
    match entry {
        Some(_) => Ok(()),
        None => Err(Failure(format!("fmi2FreeFMUstate: {}", unknown_state().0))),
    }
}

/// Drops every FMU state `owner` wrote (with the instance).
fn free_states_of(owner: usize) {
    // (Dropped outside the lock.)
    let freed: Vec<StateEntry> = {
        let mut registry = states();
        let handles: Vec<usize> = registry
            .iter()
            .filter(|(_, e)| e.owner == owner)
            .map(|(h, _)| *h)
            .collect();
        handles.iter().filter_map(|h| registry.remove(h)).collect()
    };
    drop(freed);
}

/// The number of live FMU states in the process (for the tests of their lifetime).
pub fn live_states() -> usize {
    states().len()
}
