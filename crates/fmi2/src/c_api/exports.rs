//! The exported FMI 2.0 functions of a model: [`fmi2_exports!`](crate::fmi2_exports) expands, in
//! the crate that calls it (one thin cdylib per FMU), a module `exports` with one `extern "C"`
//! function per FMI 2.0 function for a model type, each forwarding its arguments to the generic
//! body in `calls.rs` and checked against its bindgen typedef at compile time, so a wrong
//! signature cannot build. A `#[no_mangle]` symbol exists once per shared library, so each
//! cdylib calls the macro once; no cargo feature chooses the model.
//!
//! # Safety
//! Every function relies on the master keeping the FMI 2.0 contract for its pointer arguments
//! (see `calls.rs`); null pointers, unknown instances, freed instances and FMU states,
//! out-of-range enums and value references are detected and refused.

/// The `fmi2*` exports of `$model` (an [`FmuModel`](crate::fmu::FmuModel)), in a module
/// `exports` of the calling crate (`$model` is resolved there, as in its parent module).
#[macro_export]
macro_rules! fmi2_exports {
    ($model:ty) => {
        /// The FMI 2.0 functions of this FMU (`#[no_mangle]`, the library's only exports).
        pub mod exports {
            #![allow(non_snake_case)]
            #[allow(unused_imports)]
            use super::*;
            use $crate::c_api::bindings::*;

            #[no_mangle]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const ::std::ffi::c_char {
                $crate::c_api::calls::get_types_platform()
            }

            #[no_mangle]
            pub extern "C" fn fmi2GetVersion() -> *const ::std::ffi::c_char {
                $crate::c_api::calls::get_version()
            }

            /// # Safety
            /// See the module docs.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: fmi2Component,
                loggingOn: fmi2Boolean,
                nCategories: usize,
                categories: *const fmi2String,
            ) -> fmi2Status {
                // SAFETY: the master's arguments, forwarded unchanged; the contract is the
                // master's (module docs of `calls`).
                unsafe {
                    $crate::c_api::calls::set_debug_logging::<$model>(
                        c,
                        loggingOn,
                        nCategories,
                        categories,
                    )
                }
            }

            /// # Safety
            /// See the module docs.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Instantiate(
                instanceName: fmi2String,
                fmuType: fmi2Type,
                fmuGUID: fmi2String,
                fmuResourceLocation: fmi2String,
                functions: *const fmi2CallbackFunctions,
                _visible: fmi2Boolean,
                loggingOn: fmi2Boolean,
            ) -> fmi2Component {
                // SAFETY: the master's arguments, forwarded unchanged; the contract is the
                // master's (module docs of `calls`).
                unsafe {
                    $crate::c_api::calls::instantiate::<$model>(
                        instanceName,
                        fmuType,
                        fmuGUID,
                        fmuResourceLocation,
                        functions,
                        loggingOn,
                    )
                }
            }

            /// # Safety
            /// See the module docs.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
                $crate::c_api::calls::free::<$model>(c)
            }

            /// # Safety
            /// See the module docs.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: fmi2Component,
                _toleranceDefined: fmi2Boolean,
                _tolerance: fmi2Real,
                startTime: fmi2Real,
                stopTimeDefined: fmi2Boolean,
                stopTime: fmi2Real,
            ) -> fmi2Status {
                $crate::c_api::calls::setup_experiment::<$model>(
                    c,
                    startTime,
                    stopTimeDefined,
                    stopTime,
                )
            }

            /// # Safety
            /// See the module docs.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
                $crate::c_api::calls::enter_initialization_mode::<$model>(c)
            }

            /// # Safety
            /// See the module docs.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
                $crate::c_api::calls::exit_initialization_mode::<$model>(c)
            }

            /// # Safety
            /// See the module docs.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
                $crate::c_api::calls::terminate::<$model>(c)
            }

            /// # Safety
            /// See the module docs.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
                $crate::c_api::calls::reset::<$model>(c)
            }

            /// # Safety
            /// See the module docs.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the master's arguments, forwarded unchanged; the contract is the
                // master's (module docs of `calls`).
                unsafe { $crate::c_api::calls::get_real::<$model>(c, vr, nvr, value) }
            }

            /// # Safety
            /// See the module docs.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *mut fmi2Integer,
            ) -> fmi2Status {
                // SAFETY: the master's arguments, forwarded unchanged; the contract is the
                // master's (module docs of `calls`).
                unsafe { $crate::c_api::calls::get_integer::<$model>(c, vr, nvr, value) }
            }

            /// # Safety
            /// See the module docs.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *mut fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: the master's arguments, forwarded unchanged; the contract is the
                // master's (module docs of `calls`).
                unsafe { $crate::c_api::calls::get_boolean::<$model>(c, vr, nvr, value) }
            }

            /// # Safety
            /// See the module docs.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *mut fmi2String,
            ) -> fmi2Status {
                // SAFETY: the master's arguments, forwarded unchanged; the contract is the
                // master's (module docs of `calls`).
                unsafe { $crate::c_api::calls::get_string::<$model>(c, vr, nvr, value) }
            }

            /// # Safety
            /// See the module docs.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *const fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the master's arguments, forwarded unchanged; the contract is the
                // master's (module docs of `calls`).
                unsafe { $crate::c_api::calls::set_real::<$model>(c, vr, nvr, value) }
            }

            /// # Safety
            /// See the module docs.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *const fmi2Integer,
            ) -> fmi2Status {
                // SAFETY: the master's arguments, forwarded unchanged; the contract is the
                // master's (module docs of `calls`).
                unsafe { $crate::c_api::calls::set_integer::<$model>(c, vr, nvr, value) }
            }

            /// # Safety
            /// See the module docs.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *const fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: the master's arguments, forwarded unchanged; the contract is the
                // master's (module docs of `calls`).
                unsafe { $crate::c_api::calls::set_boolean::<$model>(c, vr, nvr, value) }
            }

            /// # Safety
            /// See the module docs.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *const fmi2String,
            ) -> fmi2Status {
                // SAFETY: the master's arguments, forwarded unchanged; the contract is the
                // master's (module docs of `calls`).
                unsafe { $crate::c_api::calls::set_string::<$model>(c, vr, nvr, value) }
            }

            /// # Safety
            /// See the module docs.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetFMUstate(
                c: fmi2Component,
                FMUstate: *mut fmi2FMUstate,
            ) -> fmi2Status {
                // SAFETY: the master's arguments, forwarded unchanged; the contract is the
                // master's (module docs of `calls`).
                unsafe { $crate::c_api::calls::get_fmu_state::<$model>(c, FMUstate) }
            }

            /// # Safety
            /// See the module docs.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetFMUstate(
                c: fmi2Component,
                FMUstate: fmi2FMUstate,
            ) -> fmi2Status {
                $crate::c_api::calls::set_fmu_state::<$model>(c, FMUstate)
            }

            /// # Safety
            /// See the module docs.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeFMUstate(
                c: fmi2Component,
                FMUstate: *mut fmi2FMUstate,
            ) -> fmi2Status {
                // SAFETY: the master's arguments, forwarded unchanged; the contract is the
                // master's (module docs of `calls`).
                unsafe { $crate::c_api::calls::free_fmu_state::<$model>(c, FMUstate) }
            }

            /// # Safety
            /// See the module docs.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: fmi2Component,
                FMUstate: fmi2FMUstate,
                size: *mut usize,
            ) -> fmi2Status {
                // SAFETY: the master's arguments, forwarded unchanged; the contract is the
                // master's (module docs of `calls`).
                unsafe {
                    $crate::c_api::calls::serialized_fmu_state_size::<$model>(c, FMUstate, size)
                }
            }

            /// # Safety
            /// See the module docs.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: fmi2Component,
                FMUstate: fmi2FMUstate,
                serializedState: *mut fmi2Byte,
                size: usize,
            ) -> fmi2Status {
                // SAFETY: the master's arguments, forwarded unchanged; the contract is the
                // master's (module docs of `calls`).
                unsafe {
                    $crate::c_api::calls::serialize_fmu_state::<$model>(
                        c,
                        FMUstate,
                        serializedState,
                        size,
                    )
                }
            }

            /// # Safety
            /// See the module docs.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: fmi2Component,
                serializedState: *const fmi2Byte,
                size: usize,
                FMUstate: *mut fmi2FMUstate,
            ) -> fmi2Status {
                // SAFETY: the master's arguments, forwarded unchanged; the contract is the
                // master's (module docs of `calls`).
                unsafe {
                    $crate::c_api::calls::de_serialize_fmu_state::<$model>(
                        c,
                        serializedState,
                        size,
                        FMUstate,
                    )
                }
            }

            /// # Safety
            /// See the module docs.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: fmi2Component,
                vUnknown_ref: *const fmi2ValueReference,
                nUnknown: usize,
                vKnown_ref: *const fmi2ValueReference,
                nKnown: usize,
                dvKnown: *const fmi2Real,
                dvUnknown: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the master's arguments, forwarded unchanged; the contract is the
                // master's (module docs of `calls`).
                unsafe {
                    $crate::c_api::calls::get_directional_derivative::<$model>(
                        c,
                        vUnknown_ref,
                        nUnknown,
                        vKnown_ref,
                        nKnown,
                        dvKnown,
                        dvUnknown,
                    )
                }
            }

            /// # Safety
            /// See the module docs.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                order: *const fmi2Integer,
                value: *const fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the master's arguments, forwarded unchanged; the contract is the
                // master's (module docs of `calls`).
                unsafe {
                    $crate::c_api::calls::set_real_input_derivatives::<$model>(
                        c, vr, nvr, order, value,
                    )
                }
            }

            /// # Safety
            /// See the module docs.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                order: *const fmi2Integer,
                value: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the master's arguments, forwarded unchanged; the contract is the
                // master's (module docs of `calls`).
                unsafe {
                    $crate::c_api::calls::get_real_output_derivatives::<$model>(
                        c, vr, nvr, order, value,
                    )
                }
            }

            /// # Safety
            /// See the module docs.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DoStep(
                c: fmi2Component,
                currentCommunicationPoint: fmi2Real,
                communicationStepSize: fmi2Real,
                _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
            ) -> fmi2Status {
                $crate::c_api::calls::do_step::<$model>(
                    c,
                    currentCommunicationPoint,
                    communicationStepSize,
                )
            }

            /// # Safety
            /// See the module docs.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
                $crate::c_api::calls::cancel_step::<$model>(c)
            }

            /// # Safety
            /// See the module docs.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStatus(
                c: fmi2Component,
                s: fmi2StatusKind,
                value: *mut fmi2Status,
            ) -> fmi2Status {
                // SAFETY: the master's arguments, forwarded unchanged; the contract is the
                // master's (module docs of `calls`).
                unsafe { $crate::c_api::calls::get_status::<$model>(c, s, value) }
            }

            /// # Safety
            /// See the module docs.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealStatus(
                c: fmi2Component,
                s: fmi2StatusKind,
                value: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the master's arguments, forwarded unchanged; the contract is the
                // master's (module docs of `calls`).
                unsafe { $crate::c_api::calls::get_real_status::<$model>(c, s, value) }
            }

            /// # Safety
            /// See the module docs.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: fmi2Component,
                s: fmi2StatusKind,
                _value: *mut fmi2Integer,
            ) -> fmi2Status {
                $crate::c_api::calls::get_integer_status::<$model>(c, s)
            }

            /// # Safety
            /// See the module docs.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: fmi2Component,
                s: fmi2StatusKind,
                value: *mut fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: the master's arguments, forwarded unchanged; the contract is the
                // master's (module docs of `calls`).
                unsafe { $crate::c_api::calls::get_boolean_status::<$model>(c, s, value) }
            }

            /// # Safety
            /// See the module docs.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStringStatus(
                c: fmi2Component,
                s: fmi2StatusKind,
                _value: *mut fmi2String,
            ) -> fmi2Status {
                $crate::c_api::calls::get_string_status::<$model>(c, s)
            }

            // Every export against its bindgen typedef: a wrong signature cannot build.
            const _: $crate::c_api::bindings::fmi2GetTypesPlatformTYPE = Some(fmi2GetTypesPlatform);
            const _: $crate::c_api::bindings::fmi2GetVersionTYPE = Some(fmi2GetVersion);
            const _: $crate::c_api::bindings::fmi2SetDebugLoggingTYPE = Some(fmi2SetDebugLogging);
            const _: $crate::c_api::bindings::fmi2InstantiateTYPE = Some(fmi2Instantiate);
            const _: $crate::c_api::bindings::fmi2FreeInstanceTYPE = Some(fmi2FreeInstance);
            const _: $crate::c_api::bindings::fmi2SetupExperimentTYPE = Some(fmi2SetupExperiment);
            const _: $crate::c_api::bindings::fmi2EnterInitializationModeTYPE =
                Some(fmi2EnterInitializationMode);
            const _: $crate::c_api::bindings::fmi2ExitInitializationModeTYPE =
                Some(fmi2ExitInitializationMode);
            const _: $crate::c_api::bindings::fmi2TerminateTYPE = Some(fmi2Terminate);
            const _: $crate::c_api::bindings::fmi2ResetTYPE = Some(fmi2Reset);
            const _: $crate::c_api::bindings::fmi2GetRealTYPE = Some(fmi2GetReal);
            const _: $crate::c_api::bindings::fmi2GetIntegerTYPE = Some(fmi2GetInteger);
            const _: $crate::c_api::bindings::fmi2GetBooleanTYPE = Some(fmi2GetBoolean);
            const _: $crate::c_api::bindings::fmi2GetStringTYPE = Some(fmi2GetString);
            const _: $crate::c_api::bindings::fmi2SetRealTYPE = Some(fmi2SetReal);
            const _: $crate::c_api::bindings::fmi2SetIntegerTYPE = Some(fmi2SetInteger);
            const _: $crate::c_api::bindings::fmi2SetBooleanTYPE = Some(fmi2SetBoolean);
            const _: $crate::c_api::bindings::fmi2SetStringTYPE = Some(fmi2SetString);
            const _: $crate::c_api::bindings::fmi2GetFMUstateTYPE = Some(fmi2GetFMUstate);
            const _: $crate::c_api::bindings::fmi2SetFMUstateTYPE = Some(fmi2SetFMUstate);
            const _: $crate::c_api::bindings::fmi2FreeFMUstateTYPE = Some(fmi2FreeFMUstate);
            const _: $crate::c_api::bindings::fmi2SerializedFMUstateSizeTYPE =
                Some(fmi2SerializedFMUstateSize);
            const _: $crate::c_api::bindings::fmi2SerializeFMUstateTYPE =
                Some(fmi2SerializeFMUstate);
            const _: $crate::c_api::bindings::fmi2DeSerializeFMUstateTYPE =
                Some(fmi2DeSerializeFMUstate);
            const _: $crate::c_api::bindings::fmi2GetDirectionalDerivativeTYPE =
                Some(fmi2GetDirectionalDerivative);
            const _: $crate::c_api::bindings::fmi2SetRealInputDerivativesTYPE =
                Some(fmi2SetRealInputDerivatives);
            const _: $crate::c_api::bindings::fmi2GetRealOutputDerivativesTYPE =
                Some(fmi2GetRealOutputDerivatives);
            const _: $crate::c_api::bindings::fmi2DoStepTYPE = Some(fmi2DoStep);
            const _: $crate::c_api::bindings::fmi2CancelStepTYPE = Some(fmi2CancelStep);
            const _: $crate::c_api::bindings::fmi2GetStatusTYPE = Some(fmi2GetStatus);
            const _: $crate::c_api::bindings::fmi2GetRealStatusTYPE = Some(fmi2GetRealStatus);
            const _: $crate::c_api::bindings::fmi2GetIntegerStatusTYPE = Some(fmi2GetIntegerStatus);
            const _: $crate::c_api::bindings::fmi2GetBooleanStatusTYPE = Some(fmi2GetBooleanStatus);
            const _: $crate::c_api::bindings::fmi2GetStringStatusTYPE = Some(fmi2GetStringStatus);
        }
    };
}
