//! The FMI 2.0 Co-Simulation state table (standard, section 4.2.4): for
//! each function that takes an instance, the states in which a master may
//! call it. It is kept here once, as the Modelica Reference-FMUs keep their
//! masks, and checked once at the C ABI entry ([`crate::abi`]) before a call
//! reaches the instance.
//!
//! Of the standard's states, `stepInProgress` and `stepCanceled` are never
//! reached (doStep always completes synchronously, canRunAsynchronuously is
//! false) and neither is `stepFailed` (doStep never returns fmi2Discard: a
//! failed step is fmi2Error), so [`Phase`] does not have them and a function
//! allowed only there ([`Function::CancelStep`]) is allowed nowhere.

use crate::instance::Phase;

/// A set of [`Phase`]s, one bit each.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Mask(u8);

impl Mask {
    const fn of(phases: &[Phase]) -> Mask {
        let mut bits = 0u8;
        let mut i = 0;
        while i < phases.len() {
            bits |= 1 << phases[i] as u8;
            i += 1;
        }
        Mask(bits)
    }

    pub const fn contains(self, phase: Phase) -> bool {
        self.0 & (1 << phase as u8) != 0
    }

    /// The phases in the mask, in declaration order.
    pub fn phases(self) -> impl Iterator<Item = Phase> {
        Phase::ALL.into_iter().filter(move |p| self.contains(*p))
    }
}

macro_rules! state_table {
    ($($function:ident $name:literal: [$($phase:ident),*];)*) => {
        /// An fmi2 function that takes an instance.
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        pub enum Function {
            $($function,)*
        }

        impl Function {
            /// Every function of the table.
            pub const ALL: &'static [Function] = &[$(Function::$function,)*];

            /// The C name, `fmi2DoStep`.
            pub const fn name(self) -> &'static str {
                match self {
                    $(Function::$function => $name,)*
                }
            }

            /// The states in which the standard allows the call.
            pub const fn allowed(self) -> Mask {
                match self {
                    $(Function::$function => Mask::of(&[$(Phase::$phase),*]),)*
                }
            }
        }
    };
}

state_table! {
    SetDebugLogging "fmi2SetDebugLogging": [Instantiated, InitializationMode, StepComplete, Terminated, Error];
    SetupExperiment "fmi2SetupExperiment": [Instantiated];
    EnterInitializationMode "fmi2EnterInitializationMode": [Instantiated];
    ExitInitializationMode "fmi2ExitInitializationMode": [InitializationMode];
    Terminate "fmi2Terminate": [StepComplete];
    Reset "fmi2Reset": [Instantiated, InitializationMode, StepComplete, Terminated, Error];
    GetReal "fmi2GetReal": [InitializationMode, StepComplete, Terminated, Error];
    GetInteger "fmi2GetInteger": [InitializationMode, StepComplete, Terminated, Error];
    GetBoolean "fmi2GetBoolean": [InitializationMode, StepComplete, Terminated, Error];
    GetString "fmi2GetString": [InitializationMode, StepComplete, Terminated, Error];
    SetReal "fmi2SetReal": [Instantiated, InitializationMode, StepComplete];
    SetInteger "fmi2SetInteger": [Instantiated, InitializationMode, StepComplete];
    SetBoolean "fmi2SetBoolean": [Instantiated, InitializationMode, StepComplete];
    SetString "fmi2SetString": [Instantiated, InitializationMode, StepComplete];
    GetFmuState "fmi2GetFMUstate": [Instantiated, InitializationMode, StepComplete, Terminated, Error];
    SetFmuState "fmi2SetFMUstate": [Instantiated, InitializationMode, StepComplete, Terminated, Error];
    FreeFmuState "fmi2FreeFMUstate": [Instantiated, InitializationMode, StepComplete, Terminated, Error];
    SerializedFmuStateSize "fmi2SerializedFMUstateSize": [Instantiated, InitializationMode, StepComplete, Terminated, Error];
    SerializeFmuState "fmi2SerializeFMUstate": [Instantiated, InitializationMode, StepComplete, Terminated, Error];
    DeSerializeFmuState "fmi2DeSerializeFMUstate": [Instantiated, InitializationMode, StepComplete, Terminated, Error];
    GetDirectionalDerivative "fmi2GetDirectionalDerivative": [InitializationMode, StepComplete, Terminated, Error];
    SetRealInputDerivatives "fmi2SetRealInputDerivatives": [Instantiated, InitializationMode, StepComplete];
    GetRealOutputDerivatives "fmi2GetRealOutputDerivatives": [StepComplete, Terminated, Error];
    DoStep "fmi2DoStep": [StepComplete];
    CancelStep "fmi2CancelStep": [];
    GetStatus "fmi2GetStatus": [StepComplete, Terminated];
    GetRealStatus "fmi2GetRealStatus": [StepComplete, Terminated];
    GetIntegerStatus "fmi2GetIntegerStatus": [StepComplete, Terminated];
    GetBooleanStatus "fmi2GetBooleanStatus": [StepComplete, Terminated];
    GetStringStatus "fmi2GetStringStatus": [StepComplete, Terminated];
}

impl std::fmt::Display for Function {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Why `function` may not be called in `phase`, or None when it may.
pub fn refusal(function: Function, phase: Phase) -> Option<String> {
    let allowed = function.allowed();
    if allowed.contains(phase) {
        return None;
    }
    let states: Vec<String> = allowed.phases().map(|p| format!("{p:?}")).collect();
    Some(if states.is_empty() {
        format!(
            "{function} is not allowed in state {phase:?}: the standard allows it only while an asynchronous step is in progress, and doStep always completes synchronously"
        )
    } else {
        format!(
            "{function} is not allowed in state {phase:?} (allowed in: {})",
            states.join(", ")
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn do_step_only_after_initialisation() {
        assert!(refusal(Function::DoStep, Phase::StepComplete).is_none());
        for p in [
            Phase::Instantiated,
            Phase::InitializationMode,
            Phase::Terminated,
            Phase::Error,
            Phase::Fatal,
        ] {
            let why = refusal(Function::DoStep, p).expect("refused");
            assert!(why.contains("allowed in: StepComplete"), "{why}");
        }
    }

    #[test]
    fn no_function_is_allowed_in_fatal() {
        for f in Function::ALL {
            assert!(!f.allowed().contains(Phase::Fatal), "{f}");
        }
    }
}
