//! The FMI 2.0 co-simulation state machine (FMI 2.0.x, section 4.2.4) as one table: which
//! function may be called in which state ([`FmiState`], shared with the models). Every export
//! checks it before anything else; a call outside its states is an illegal call sequence.

pub use crate::fmu::FmiState;

/// The exported functions that take an instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Func {
    SetDebugLogging,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetValues,
    SetReal,
    SetOther,
    GetFmuState,
    SetFmuState,
    FreeFmuState,
    SerializedFmuStateSize,
    SerializeFmuState,
    DeSerializeFmuState,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
}

use FmiState::*;

const fn mask(states: &[FmiState]) -> u8 {
    let mut m = 0;
    let mut i = 0;
    while i < states.len() {
        m |= states[i].bit();
        i += 1;
    }
    m
}

/// Every state but the start and end (where no instance exists).
const ANY: u8 = mask(&FmiState::ALL);
/// After initialisation has begun: values can be read.
const READABLE: u8 = mask(&[
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
]);

impl Func {
    /// The states in which the function may be called.
    const fn allowed(self) -> u8 {
        match self {
            Func::SetDebugLogging | Func::Reset => ANY,
            Func::GetFmuState
            | Func::SetFmuState
            | Func::FreeFmuState
            | Func::SerializedFmuStateSize
            | Func::SerializeFmuState
            | Func::DeSerializeFmuState => ANY,
            Func::SetupExperiment | Func::EnterInitializationMode => mask(&[Instantiated]),
            Func::ExitInitializationMode => mask(&[InitializationMode]),
            Func::Terminate => mask(&[StepComplete, StepFailed]),
            Func::GetValues | Func::GetDirectionalDerivative => READABLE,
            Func::SetReal => mask(&[Instantiated, InitializationMode, StepComplete]),
            Func::SetOther => mask(&[Instantiated, InitializationMode, StepComplete]),
            Func::SetRealInputDerivatives => {
                mask(&[Instantiated, InitializationMode, StepComplete])
            }
            Func::GetRealOutputDerivatives => mask(&[StepComplete, StepFailed, Terminated, Error]),
            Func::DoStep => mask(&[StepComplete]),
            Func::CancelStep => 0,
            Func::GetStatus => mask(&[StepComplete, StepFailed, Terminated]),
        }
    }

    /// Whether the function may be called in `state`.
    pub fn allowed_in(self, state: FmiState) -> bool {
        self.allowed() & state.bit() != 0
    }

    /// Why a function no state allows is never callable, for the error message.
    pub fn never_why(self) -> Option<&'static str> {
        match self {
            Func::CancelStep => Some(
                "it cancels a step in progress (after fmi2DoStep returned fmi2Pending), and \
                 fmi2DoStep is synchronous (canRunAsynchronuously = false): no step is ever in \
                 progress",
            ),
            _ => None,
        }
    }

    /// The states in which it may be called, for the error message.
    pub fn allowed_names(self) -> String {
        let names: Vec<&str> = FmiState::ALL
            .into_iter()
            .filter(|s| self.allowed_in(*s))
            .map(FmiState::name)
            .collect();
        if names.is_empty() {
            match self.never_why() {
                Some(why) => format!("no state: {why}"),
                None => "no state (not supported)".into(),
            }
        } else {
            names.join(", ")
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_follows_the_standard() {
        assert!(Func::DoStep.allowed_in(StepComplete));
        assert!(!Func::DoStep.allowed_in(InitializationMode));
        assert!(!Func::DoStep.allowed_in(Error));
        assert!(Func::GetValues.allowed_in(Error));
        assert!(!Func::GetValues.allowed_in(Instantiated));
        assert!(Func::Reset.allowed_in(Error) && Func::SetFmuState.allowed_in(Error));
        assert!(!Func::Terminate.allowed_in(Instantiated));
        assert!(!Func::ExitInitializationMode.allowed_in(StepComplete));
        assert!(Func::CancelStep
            .allowed_names()
            .starts_with("no state: it cancels a step in progress"));
        // Every function but fmi2CancelStep is allowed somewhere, and only it says why not.
        for s in FmiState::ALL {
            assert!(!Func::CancelStep.allowed_in(s));
        }
        assert!(Func::Terminate.never_why().is_none());
    }
}
