//! The bodies of the exported FMI 2.0 functions (common and co-simulation), generic over the
//! model. Each is a few lines: arguments turned into safe values by the `boundary` helpers,
//! then one call on the instance inside [`with_instance`]. `exports.rs` wraps each in a
//! `#[no_mangle] extern "C"` function for the one model a build exports. Unsupported optional
//! functions say why and return fmi2Error.
//!
//! # Safety
//! Every function relies on the master keeping the FMI 2.0 contract for its pointer arguments:
//! arrays hold the stated number of elements, strings are NUL-terminated, and one instance is
//! not called from two threads at once. Null pointers, unknown instances, freed instances and
//! FMU states, out-of-range enums and value references are detected and refused.

#![allow(non_snake_case)]

use std::ffi::c_char;

use super::bindings::*;
use super::boundary::{
    c_str, free_instance, free_state, overwrite_state, refuse_everywhere, register_instance,
    register_state, slice, slice_mut, state_copy, with_instance,
};
use super::instance::{log_refusal, Callbacks, Failure, Instance, Success};
use super::resources::resource_directory;
use super::snapshot::Snapshot;
use super::state::Func;
use crate::fmu::{FmiState, FmuModel, Value};

pub fn get_types_platform() -> *const c_char {
    fmi2TypesPlatform.as_ptr() as *const c_char
}

pub fn get_version() -> *const c_char {
    fmi2Version.as_ptr() as *const c_char
}

/// # Safety
/// See the module docs.
pub unsafe fn instantiate<M: FmuModel>(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    let result = std::panic::catch_unwind(|| {
        // SAFETY: null or the master's callback struct, valid for the instance's life.
        let callbacks = unsafe { functions.as_ref() }.map(|f| Callbacks {
            logger: f.logger,
            environment: f.componentEnvironment,
        });
        let callbacks = callbacks.unwrap_or(Callbacks {
            logger: None,
            environment: std::ptr::null_mut(),
        });
        // SAFETY: null or a NUL-terminated string (module docs).
        let name = unsafe { c_str(instanceName) }.map(|s| s.to_string_lossy().into_owned());
        let shown = name.as_deref().unwrap_or(M::INFO.identifier);
        let refuse = |why: String| {
            log_refusal::<M>(shown, &callbacks, &format!("fmi2Instantiate: {why}"));
            std::ptr::null_mut()
        };
        if functions.is_null() {
            return std::ptr::null_mut();
        }
        let Some(name) = name.clone().filter(|n| !n.is_empty()) else {
            return refuse("instanceName is null or empty".into());
        };
        if fmuType != fmi2Type_fmi2CoSimulation {
            return refuse(format!(
                "fmuType = {fmuType}; this FMU supports only co-simulation (fmi2CoSimulation = 1)"
            ));
        }
        // SAFETY: null or a NUL-terminated string.
        let token = unsafe { c_str(fmuGUID) }.map(|s| s.to_string_lossy().into_owned());
        let Some(token) = token else {
            return refuse("fmuGUID is a null pointer".into());
        };
        // SAFETY: null or a NUL-terminated string.
        let location = unsafe { c_str(fmuResourceLocation) };
        let resources = location.and_then(|s| resource_directory(&s.to_string_lossy()));
        // The model first, then the token: the token is that of the definition the model read
        // from the resources (the same binary serves every configuration).
        let model = match M::instantiate(resources.as_deref()) {
            Ok(model) => model,
            Err(e) => return refuse(e.to_string()),
        };
        let ours = model.token();
        if token != ours {
            return refuse(format!(
                "fmuGUID = {token:?} does not match this FMU's instantiation token {ours} (a modelDescription.xml from another build, or resources of another definition?)"
            ));
        }
        // SAFETY: checked non-null above.
        let f = unsafe { &*functions };
        let instance = Instance::<M>::new(
            &name,
            Callbacks {
                logger: f.logger,
                environment: f.componentEnvironment,
            },
            loggingOn != 0,
            model,
        );
        match register_instance(instance) {
            Some(c) => c,
            None => refuse("4096 instances are alive in this process; free some first".into()),
        }
    });
    result.unwrap_or(std::ptr::null_mut())
}

pub fn free<M: FmuModel>(c: fmi2Component) {
    let _ = std::panic::catch_unwind(|| {
        // A second free, or a pointer this library did not create, is ignored: nothing to free.
        free_instance::<M>(c)
    });
}

/// # Safety
/// See the module docs.
pub unsafe fn set_debug_logging<M: FmuModel>(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    with_instance::<M>(c, "fmi2SetDebugLogging", Func::SetDebugLogging, |inst| {
        // SAFETY: nCategories strings (module docs).
        let list = unsafe { slice(categories, nCategories, "categories") }?;
        let mut names = Vec::with_capacity(list.len());
        for p in list {
            // SAFETY: each a NUL-terminated string or null.
            match unsafe { c_str(*p) } {
                Some(s) => names.push(s),
                None => {
                    return Err(Failure(
                        "fmi2SetDebugLogging: a category is a null pointer".into(),
                    ))
                }
            }
        }
        inst.set_debug_logging(loggingOn != 0, &names)
    })
}

pub fn setup_experiment<M: FmuModel>(
    c: fmi2Component,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    with_instance::<M>(c, "fmi2SetupExperiment", Func::SetupExperiment, |inst| {
        inst.setup_experiment(startTime, (stopTimeDefined != 0).then_some(stopTime))
    })
}

pub fn enter_initialization_mode<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    with_instance::<M>(
        c,
        "fmi2EnterInitializationMode",
        Func::EnterInitializationMode,
        |inst| inst.enter_initialization_mode(),
    )
}

pub fn exit_initialization_mode<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    with_instance::<M>(
        c,
        "fmi2ExitInitializationMode",
        Func::ExitInitializationMode,
        |inst| inst.exit_initialization_mode(),
    )
}

pub fn terminate<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    with_instance::<M>(c, "fmi2Terminate", Func::Terminate, |inst| inst.terminate())
}

pub fn reset<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    with_instance::<M>(c, "fmi2Reset", Func::Reset, |inst| inst.reset())
}

/// # Safety
/// See the module docs.
pub unsafe fn get_real<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    with_instance::<M>(c, "fmi2GetReal", Func::GetValues, |inst| {
        // SAFETY: nvr elements each (module docs).
        let (vrs, out) = unsafe { (slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?) };
        inst.get_real(vrs, out)
    })
}

/// # Safety
/// See the module docs.
pub unsafe fn get_integer<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    with_instance::<M>(c, "fmi2GetInteger", Func::GetValues, |inst| {
        // SAFETY: nvr elements each (module docs).
        let (vrs, out) = unsafe { (slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?) };
        inst.get_integer(vrs, out)
    })
}

/// # Safety
/// See the module docs.
pub unsafe fn get_boolean<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    with_instance::<M>(c, "fmi2GetBoolean", Func::GetValues, |inst| {
        // SAFETY: nvr elements each (module docs).
        let (vrs, out) = unsafe { (slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?) };
        let mut values = vec![false; nvr];
        let outcome = inst.get_boolean(vrs, &mut values)?;
        for (o, b) in out.iter_mut().zip(values) {
            *o = b as fmi2Boolean;
        }
        Ok(outcome)
    })
}

/// # Safety
/// See the module docs.
pub unsafe fn get_string<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    with_instance::<M>(c, "fmi2GetString", Func::GetValues, |inst| {
        // SAFETY: nvr elements each (module docs).
        let (vrs, out) = unsafe { (slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?) };
        let outcome = inst.get_string(vrs)?;
        // The pointers stay valid until the next fmi2GetString of this instance (or its
        // fmi2FreeInstance): the strings live in the instance.
        for (o, s) in out.iter_mut().zip(&inst.strings) {
            *o = s.as_ptr();
        }
        Ok(outcome)
    })
}

/// # Safety
/// See the module docs.
pub unsafe fn set_real<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    with_instance::<M>(c, "fmi2SetReal", Func::SetReal, |inst| {
        // SAFETY: nvr elements each (module docs).
        let (vrs, values) = unsafe { (slice(vr, nvr, "vr")?, slice(value, nvr, "value")?) };
        inst.set(vrs, |i| Value::Real(values[i]))
    })
}

/// # Safety
/// See the module docs.
pub unsafe fn set_integer<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    with_instance::<M>(c, "fmi2SetInteger", Func::SetOther, |inst| {
        // SAFETY: nvr elements each (module docs).
        let (vrs, values) = unsafe { (slice(vr, nvr, "vr")?, slice(value, nvr, "value")?) };
        inst.set(vrs, |i| Value::Integer(values[i]))
    })
}

/// # Safety
/// See the module docs.
pub unsafe fn set_boolean<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    with_instance::<M>(c, "fmi2SetBoolean", Func::SetOther, |inst| {
        // SAFETY: nvr elements each (module docs).
        let (vrs, values) = unsafe { (slice(vr, nvr, "vr")?, slice(value, nvr, "value")?) };
        inst.set(vrs, |i| Value::Boolean(values[i] != 0))
    })
}

/// # Safety
/// See the module docs.
pub unsafe fn set_string<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    with_instance::<M>(c, "fmi2SetString", Func::SetOther, |inst| {
        // SAFETY: nvr elements each (module docs).
        let (vrs, values) = unsafe { (slice(vr, nvr, "vr")?, slice(value, nvr, "value")?) };
        let mut texts = Vec::with_capacity(nvr);
        for (i, p) in values.iter().enumerate() {
            if p.is_null() {
                return Err(Failure(format!(
                    "fmi2SetString: value[{i}] is a null pointer; allowed is a NUL-terminated UTF-8 string"
                )));
            }
            // SAFETY: a non-null pointer to a NUL-terminated string (FMI 2.0 section 2.1.7).
            let text = unsafe { std::ffi::CStr::from_ptr(*p) };
            match text.to_str() {
                Ok(t) => texts.push(t.to_string()),
                Err(_) => {
                    return Err(Failure(format!(
                        "fmi2SetString: value[{i}] is not UTF-8; allowed is a UTF-8 string"
                    )))
                }
            }
        }
        inst.set(vrs, |i| Value::String(texts[i].clone()))
    })
}

/// # Safety
/// See the module docs.
pub unsafe fn get_fmu_state<M: FmuModel>(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    with_instance::<M>(c, "fmi2GetFMUstate", Func::GetFmuState, |inst| {
        if FMUstate.is_null() {
            return Err(Failure(
                "fmi2GetFMUstate: FMUstate is a null pointer".into(),
            ));
        }
        // SAFETY: non-null, points to the master's fmi2FMUstate variable.
        let slot = unsafe { &mut *FMUstate };
        let snapshot = inst.snapshot()?;
        if slot.is_null() {
            *slot = register_state(c, snapshot);
        } else {
            // FMI 2.0: a non-null pointer is a state to overwrite.
            overwrite_state(c, *slot, snapshot)?;
        }
        Ok(Success::Ok)
    })
}

pub fn set_fmu_state<M: FmuModel>(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    with_instance::<M>(c, "fmi2SetFMUstate", Func::SetFmuState, |inst| {
        let snapshot =
            state_copy::<M>(FMUstate).map_err(|f| Failure(format!("fmi2SetFMUstate: {}", f.0)))?;
        inst.restore(&snapshot)
    })
}

/// # Safety
/// See the module docs.
pub unsafe fn free_fmu_state<M: FmuModel>(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    with_instance::<M>(c, "fmi2FreeFMUstate", Func::FreeFmuState, |_| {
        if FMUstate.is_null() {
            return Err(Failure(
                "fmi2FreeFMUstate: FMUstate is a null pointer".into(),
            ));
        }
        // SAFETY: non-null, points to the master's fmi2FMUstate variable.
        let slot = unsafe { &mut *FMUstate };
        if slot.is_null() {
            return Ok(Success::Ok);
        }
        free_state(*slot)?;
        *slot = std::ptr::null_mut();
        Ok(Success::Ok)
    })
}

/// # Safety
/// See the module docs.
pub unsafe fn serialized_fmu_state_size<M: FmuModel>(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    with_instance::<M>(
        c,
        "fmi2SerializedFMUstateSize",
        Func::SerializedFmuStateSize,
        |_| {
            let snapshot = state_copy::<M>(FMUstate)?;
            if size.is_null() {
                return Err(Failure(
                    "fmi2SerializedFMUstateSize: size is a null pointer".into(),
                ));
            }
            // SAFETY: non-null, the master's size variable.
            unsafe { *size = snapshot.serialize().len() };
            Ok(Success::Ok)
        },
    )
}

/// # Safety
/// See the module docs.
pub unsafe fn serialize_fmu_state<M: FmuModel>(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    with_instance::<M>(c, "fmi2SerializeFMUstate", Func::SerializeFmuState, |_| {
        let bytes = state_copy::<M>(FMUstate)?.serialize();
        if size != bytes.len() {
            return Err(Failure(format!(
                "fmi2SerializeFMUstate: size = {size}, but the state needs {} bytes (fmi2SerializedFMUstateSize)",
                bytes.len()
            )));
        }
        // SAFETY: the master provides `size` bytes (module docs).
        let out = unsafe { slice_mut(serializedState as *mut u8, size, "serializedState") }?;
        out.copy_from_slice(&bytes);
        Ok(Success::Ok)
    })
}

/// # Safety
/// See the module docs.
pub unsafe fn de_serialize_fmu_state<M: FmuModel>(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    with_instance::<M>(
        c,
        "fmi2DeSerializeFMUstate",
        Func::DeSerializeFmuState,
        |inst| {
            // SAFETY: `size` bytes (module docs).
            let bytes = unsafe { slice(serializedState as *const u8, size, "serializedState") }?;
            let snapshot = Snapshot::<M>::deserialize(bytes, inst.model()).map_err(Failure)?;
            if FMUstate.is_null() {
                return Err(Failure(
                    "fmi2DeSerializeFMUstate: FMUstate is a null pointer".into(),
                ));
            }
            // SAFETY: non-null, the master's fmi2FMUstate variable.
            let slot = unsafe { &mut *FMUstate };
            if slot.is_null() {
                *slot = register_state(c, snapshot);
            } else {
                overwrite_state(c, *slot, snapshot)?;
            }
            Ok(Success::Ok)
        },
    )
}

/// # Safety
/// See the module docs.
pub unsafe fn get_directional_derivative<M: FmuModel>(
    c: fmi2Component,
    vUnknown_ref: *const fmi2ValueReference,
    nUnknown: usize,
    vKnown_ref: *const fmi2ValueReference,
    nKnown: usize,
    dvKnown: *const fmi2Real,
    dvUnknown: *mut fmi2Real,
) -> fmi2Status {
    with_instance::<M>(
        c,
        "fmi2GetDirectionalDerivative",
        Func::GetDirectionalDerivative,
        |inst| {
            if !M::INFO.provides_directional_derivative {
                // Nothing is read: the model says why it has no derivatives.
                return inst.directional_derivative(&[], &[], &[], &mut []);
            }
            // SAFETY: nUnknown and nKnown elements (module docs).
            let (unknowns, knowns, dv_known, dv_unknown) = unsafe {
                (
                    slice(vUnknown_ref, nUnknown, "vUnknown_ref")?,
                    slice(vKnown_ref, nKnown, "vKnown_ref")?,
                    slice(dvKnown, nKnown, "dvKnown")?,
                    slice_mut(dvUnknown, nUnknown, "dvUnknown")?,
                )
            };
            inst.directional_derivative(unknowns, knowns, dv_known, dv_unknown)
        },
    )
}

/// # Safety
/// See the module docs.
pub unsafe fn set_real_input_derivatives<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status {
    with_instance::<M>(
        c,
        "fmi2SetRealInputDerivatives",
        Func::SetRealInputDerivatives,
        |inst| {
            // SAFETY: nvr elements (module docs).
            let vrs = unsafe { slice(vr, nvr, "vr")? };
            if vrs.is_empty() || !M::INFO.can_interpolate_inputs {
                return inst.set_input_derivatives(vrs, &[], &[]);
            }
            // SAFETY: as above.
            let (orders, values) =
                unsafe { (slice(order, nvr, "order")?, slice(value, nvr, "value")?) };
            inst.set_input_derivatives(vrs, orders, values)
        },
    )
}

/// # Safety
/// See the module docs.
pub unsafe fn get_real_output_derivatives<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *mut fmi2Real,
) -> fmi2Status {
    with_instance::<M>(
        c,
        "fmi2GetRealOutputDerivatives",
        Func::GetRealOutputDerivatives,
        |inst| {
            // SAFETY: nvr elements (module docs).
            let vrs = unsafe { slice(vr, nvr, "vr")? };
            if vrs.is_empty() || M::INFO.max_output_derivative_order == 0 {
                return inst.get_output_derivatives(vrs, &[], &mut []);
            }
            // SAFETY: as above.
            let (orders, out) =
                unsafe { (slice(order, nvr, "order")?, slice_mut(value, nvr, "value")?) };
            inst.get_output_derivatives(vrs, orders, out)
        },
    )
}

pub fn do_step<M: FmuModel>(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
) -> fmi2Status {
    with_instance::<M>(c, "fmi2DoStep", Func::DoStep, |inst| {
        inst.do_step(currentCommunicationPoint, communicationStepSize)
    })
}

/// fmi2CancelStep is for a step in progress (stepInProgress, after fmi2DoStep returned
/// fmi2Pending); fmi2DoStep is synchronous, so no state allows it (`Func::CancelStep`) and the
/// state machine refuses every call with the reason.
pub fn cancel_step<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    refuse_everywhere::<M>(c, "fmi2CancelStep", Func::CancelStep)
}

/// The names of the valid fmi2StatusKind values (FMI 2.0, 4.2.3), or an error for others.
fn status_kind(name: &str, s: fmi2StatusKind) -> Result<&'static str, Failure> {
    match s {
        0 => Ok("fmi2DoStepStatus"),
        1 => Ok("fmi2PendingStatus"),
        2 => Ok("fmi2LastSuccessfulTime"),
        3 => Ok("fmi2Terminated"),
        _ => Err(Failure(format!(
            "{name}: status kind {s} is not an fmi2StatusKind (0 to 3)"
        ))),
    }
}

/// # Safety
/// See the module docs.
pub unsafe fn get_status<M: FmuModel>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    with_instance::<M>(c, "fmi2GetStatus", Func::GetStatus, |inst| {
        let kind = status_kind("fmi2GetStatus", s)?;
        if value.is_null() {
            return Err(Failure("fmi2GetStatus: value is a null pointer".into()));
        }
        if s != fmi2StatusKind_fmi2DoStepStatus {
            return inst.discard(&format!(
                "fmi2GetStatus: {kind} is not an fmi2Status of this slave"
            ));
        }
        // SAFETY: non-null, the master's variable. A synchronous step is always complete.
        unsafe { *value = fmi2Status_fmi2OK };
        Ok(Success::Ok)
    })
}

/// # Safety
/// See the module docs.
pub unsafe fn get_real_status<M: FmuModel>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    with_instance::<M>(c, "fmi2GetRealStatus", Func::GetStatus, |inst| {
        let kind = status_kind("fmi2GetRealStatus", s)?;
        if value.is_null() {
            return Err(Failure("fmi2GetRealStatus: value is a null pointer".into()));
        }
        if s != fmi2StatusKind_fmi2LastSuccessfulTime {
            return inst.discard(&format!("fmi2GetRealStatus: {kind} is not a Real status"));
        }
        // SAFETY: non-null, the master's variable.
        unsafe { *value = inst.time() };
        Ok(Success::Ok)
    })
}

pub fn get_integer_status<M: FmuModel>(c: fmi2Component, s: fmi2StatusKind) -> fmi2Status {
    with_instance::<M>(c, "fmi2GetIntegerStatus", Func::GetStatus, |inst| {
        let kind = status_kind("fmi2GetIntegerStatus", s)?;
        inst.discard(&format!(
            "fmi2GetIntegerStatus: {kind}: no Integer status is defined for co-simulation"
        ))
    })
}

/// # Safety
/// See the module docs.
pub unsafe fn get_boolean_status<M: FmuModel>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    with_instance::<M>(c, "fmi2GetBooleanStatus", Func::GetStatus, |inst| {
        let kind = status_kind("fmi2GetBooleanStatus", s)?;
        if value.is_null() {
            return Err(Failure(
                "fmi2GetBooleanStatus: value is a null pointer".into(),
            ));
        }
        if s != fmi2StatusKind_fmi2Terminated {
            return inst.discard(&format!(
                "fmi2GetBooleanStatus: {kind} is not a Boolean status"
            ));
        }
        // SAFETY: non-null, the master's variable. After a step that could not be completed
        // (StepFailed: the response leaves the floating-point range) the slave cannot go on
        // past fmi2LastSuccessfulTime and asks to terminate; otherwise it never does.
        unsafe { *value = fmi2Boolean::from(inst.state == FmiState::StepFailed) };
        Ok(Success::Ok)
    })
}

pub fn get_string_status<M: FmuModel>(c: fmi2Component, s: fmi2StatusKind) -> fmi2Status {
    with_instance::<M>(c, "fmi2GetStringStatus", Func::GetStatus, |inst| {
        let kind = status_kind("fmi2GetStringStatus", s)?;
        inst.discard(&format!(
            "fmi2GetStringStatus: {kind}: there is no pending asynchronous step to describe"
        ))
    })
}
