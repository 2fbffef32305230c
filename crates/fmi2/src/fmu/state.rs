//! The states of an FMI 2.0 co-simulation slave (FMI 2.0.x, section 4.2.4). Which call is
//! allowed in which state is one table in `fmi2/state.rs`; models see the state so that they
//! can tell initialisation from stepping.

/// The states of a co-simulation slave. (StepInProgress and StepCanceled belong to
/// asynchronous stepping, which these FMUs do not do.)
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FmiState {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
}

impl FmiState {
    /// Every state, in the order of their byte in a serialised FMU state.
    pub const ALL: [FmiState; 6] = [
        FmiState::Instantiated,
        FmiState::InitializationMode,
        FmiState::StepComplete,
        FmiState::StepFailed,
        FmiState::Terminated,
        FmiState::Error,
    ];

    pub const fn bit(self) -> u8 {
        1 << (self as u8)
    }

    pub fn name(self) -> &'static str {
        match self {
            FmiState::Instantiated => "Instantiated",
            FmiState::InitializationMode => "InitializationMode",
            FmiState::StepComplete => "StepComplete",
            FmiState::StepFailed => "StepFailed",
            FmiState::Terminated => "Terminated",
            FmiState::Error => "Error",
        }
    }

    /// From the byte of a serialised FMU state.
    pub fn from_byte(b: u8) -> Option<FmiState> {
        FmiState::ALL.into_iter().find(|s| *s as u8 == b)
    }

    /// After initialisation, before a reset: the model has been initialised and stepped (or
    /// was stopped there).
    pub fn is_running(self) -> bool {
        matches!(
            self,
            FmiState::StepComplete | FmiState::StepFailed | FmiState::Terminated
        )
    }

    /// Before fmi2ExitInitializationMode: where fixed parameters can still be set.
    pub fn before_exit_initialization(self) -> bool {
        matches!(self, FmiState::Instantiated | FmiState::InitializationMode)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_state_round_trips_through_its_byte() {
        for s in FmiState::ALL {
            assert_eq!(FmiState::from_byte(s as u8), Some(s));
        }
        assert_eq!(FmiState::from_byte(17), None);
    }
}
