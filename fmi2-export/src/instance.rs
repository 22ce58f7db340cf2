//! One FMU instance: the FMI 2.0 Co-Simulation state machine, argument
//! checks and get/set dispatch over the model's declaration. Safe Rust; the
//! C ABI layer (`abi.rs`) only converts pointers and catches panics.

use serde::{Deserialize, Serialize};

use super::logger::{Level, Logger, CATEGORIES};
use super::variables::{BaseType, Causality, Kind, Variability, Variable};
use super::FmuModel;
use crate::fmu_state;
use crate::states::Function;

/// The states of FMI 2.0 Co-Simulation (section 4.2.4) an instance can
/// be in; [`crate::states`] says which calls each allows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Phase {
    Instantiated,
    InitializationMode,
    StepComplete,
    Terminated,
    Error,
    Fatal,
}

impl Phase {
    pub const ALL: [Phase; 6] = [
        Phase::Instantiated,
        Phase::InitializationMode,
        Phase::StepComplete,
        Phase::Terminated,
        Phase::Error,
        Phase::Fatal,
    ];
}

use Phase::*;

/// Status of a rejected or failed call.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Severity {
    Discard,
    Error,
    Fatal,
}

/// Why a call did not succeed; the message names the problem.
#[derive(Debug, Clone, PartialEq)]
pub struct CallError {
    pub severity: Severity,
    pub message: String,
}

impl CallError {
    pub fn error(message: impl Into<String>) -> Self {
        CallError {
            severity: Severity::Error,
            message: message.into(),
        }
    }
    pub fn discard(message: impl Into<String>) -> Self {
        CallError {
            severity: Severity::Discard,
            message: message.into(),
        }
    }
}

pub type CallResult<T = ()> = Result<T, CallError>;

/// Everything an FMU state snapshot restores.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Simulation<M> {
    pub model: M,
    pub time: f64,
    pub phase: Phase,
    pub stop_time: Option<f64>,
    /// The model's initial state matches its current parameters.
    pub initialized: bool,
}

impl<M: FmuModel> Simulation<M> {
    /// A model with every declared start value applied.
    pub fn with_start_values() -> Self {
        let mut model = M::default();
        for v in M::variables() {
            match v.kind {
                Kind::Real {
                    set: Some(set),
                    start: Some(s),
                    ..
                } => set(&mut model, s),
                Kind::Integer {
                    set: Some(set),
                    start: Some(s),
                    ..
                } => set(&mut model, s),
                Kind::Boolean {
                    set: Some(set),
                    start: Some(s),
                    ..
                } => set(&mut model, s),
                _ => {}
            }
        }
        Simulation {
            model,
            time: 0.0,
            phase: Instantiated,
            stop_time: None,
            initialized: false,
        }
    }
}

/// Magic word at offset 0 of every instance; tells our instances from
/// foreign or freed pointers.
pub const fn magic_of(name: &str) -> u64 {
    // FNV-1a of the model name, so one model's .so rejects another's instance.
    let bytes = name.as_bytes();
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    let mut i = 0;
    while i < bytes.len() {
        hash ^= bytes[i] as u64;
        hash = hash.wrapping_mul(0x0100_0000_01b3);
        i += 1;
    }
    hash
}

/// Dense value-reference lookup per base type.
struct VrIndex {
    real: Vec<u16>,
    integer: Vec<u16>,
    boolean: Vec<u16>,
}

const NONE: u16 = u16::MAX;

impl VrIndex {
    fn new<M>(vars: &[Variable<M>]) -> Self {
        let mut index = VrIndex {
            real: Vec::new(),
            integer: Vec::new(),
            boolean: Vec::new(),
        };
        for (i, v) in vars.iter().enumerate() {
            let table = match v.base_type() {
                BaseType::Real => &mut index.real,
                BaseType::Integer => &mut index.integer,
                BaseType::Boolean => &mut index.boolean,
                BaseType::String => continue,
            };
            let vr = v.value_reference as usize;
            if table.len() <= vr {
                table.resize(vr + 1, NONE);
            }
            table[vr] = i as u16;
        }
        index
    }

    fn lookup(&self, base: BaseType, vr: u32) -> Option<usize> {
        let table = match base {
            BaseType::Real => &self.real,
            BaseType::Integer => &self.integer,
            BaseType::Boolean => &self.boolean,
            BaseType::String => return None,
        };
        match table.get(vr as usize) {
            Some(&i) if i != NONE => Some(i as usize),
            _ => None,
        }
    }
}

/// A value a master passes to fmi2SetXXX.
#[derive(Debug, Clone, Copy)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

#[repr(C)]
pub struct Instance<M: FmuModel> {
    magic: u64,
    pub logger: Logger,
    pub sim: Simulation<M>,
    guid: &'static str,
    index: VrIndex,
    /// The Real outputs, checked after every step.
    real_outputs: Vec<RealOutput<M>>,
    /// FMU states handed out by this instance and not yet freed.
    states: Vec<*mut Simulation<M>>,
}

// Raw pointers in `states` are owned boxes of this instance.
unsafe impl<M: FmuModel> Send for Instance<M> {}

impl<M: FmuModel> Instance<M> {
    pub const MAGIC: u64 = magic_of(M::NAME);

    /// fmi2Instantiate after the C layer has converted its arguments.
    pub fn new(logger: Logger, guid: &str) -> Result<Box<Self>, String> {
        let expected = M::GUID;
        if guid != expected {
            return Err(format!(
                "fmi2Instantiate: GUID {guid} does not match this FMU ({} has {expected})",
                M::NAME
            ));
        }
        Ok(Box::new(Instance {
            magic: Self::MAGIC,
            logger,
            sim: Simulation::with_start_values(),
            guid: expected,
            index: VrIndex::new(M::variables()),
            real_outputs: real_outputs(M::variables()),
            states: Vec::new(),
        }))
    }

    /// An instance for in-process use (tests, benchmarks, the runner).
    pub fn in_process(name: &str) -> Box<Self> {
        Self::new(Logger::silent(name), M::GUID).expect("own GUID")
    }

    pub fn magic(&self) -> u64 {
        self.magic
    }

    /// Clears the magic so a dangling pointer to a freed instance is refused.
    pub fn retire(&mut self) {
        self.magic = 0;
    }

    pub fn guid(&self) -> &str {
        self.guid
    }

    pub fn phase(&self) -> Phase {
        self.sim.phase
    }

    pub fn log(&self, level: Level, message: &str) {
        self.logger.log(level, message);
    }

    /// Debug trace of a call, only when loggingOn.
    pub fn trace(&self, message: impl FnOnce() -> String) {
        if self.logger.debug_enabled() {
            self.logger.log(Level::Debug, &message());
        }
    }

    /// Why the state table refuses `function` now, if it does.
    pub fn refusal(&self, function: Function) -> Option<String> {
        crate::states::refusal(function, self.sim.phase)
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> CallResult {
        let mut enabled = Vec::new();
        for c in categories {
            match CATEGORIES.iter().find(|(name, _)| name == c) {
                Some((name, _)) => enabled.push(*name),
                None => {
                    return Err(CallError::error(format!(
                        "fmi2SetDebugLogging: unknown log category {c:?} (known: {})",
                        CATEGORIES
                            .iter()
                            .map(|(n, _)| *n)
                            .collect::<Vec<_>>()
                            .join(", ")
                    )))
                }
            }
        }
        self.logger.set_debug_logging(on, enabled);
        Ok(())
    }

    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> CallResult {
        if !start_time.is_finite() {
            return Err(CallError::error(format!(
                "fmi2SetupExperiment: startTime {start_time} is not finite"
            )));
        }
        if let Some(tol) = tolerance {
            if !(tol.is_finite() && tol > 0.0) {
                return Err(CallError::error(format!(
                    "fmi2SetupExperiment: tolerance {tol} must be positive and finite"
                )));
            }
        }
        if let Some(stop) = stop_time {
            if !(stop.is_finite() && stop >= start_time) {
                return Err(CallError::error(format!(
                    "fmi2SetupExperiment: stopTime {stop} must be finite and not before startTime {start_time}"
                )));
            }
        }
        if let Some(tol) = tolerance {
            self.sim.model.set_tolerance(tol);
        }
        self.sim.model.set_start_time(start_time);
        self.sim.time = start_time;
        self.sim.stop_time = stop_time;
        Ok(())
    }

    pub fn enter_initialization_mode(&mut self) -> CallResult {
        self.sim.phase = InitializationMode;
        Ok(())
    }

    /// Validates every parameter; on failure the instance stays in
    /// initialisation mode so the master can correct the value and retry.
    pub fn exit_initialization_mode(&mut self) -> CallResult {
        self.initialize_model()
            .map_err(|e| CallError::error(format!("fmi2ExitInitializationMode: {e}")))?;
        // As after a step: no NaN or infinity leaves the FMU.
        if let Some((name, x)) = non_finite_output(&self.sim.model, &self.real_outputs) {
            self.sim.initialized = false;
            return Err(CallError::error(format!(
                "fmi2ExitInitializationMode: output {name} is {x} with these parameters and \
                 inputs; the instance stays in Initialization Mode"
            )));
        }
        self.sim.phase = StepComplete;
        Ok(())
    }

    fn initialize_model(&mut self) -> Result<(), super::ModelError> {
        if self.sim.initialized {
            return Ok(());
        }
        self.sim.model.validate()?;
        let mut model = self.sim.model.clone();
        model.initialize()?;
        self.sim.model = model;
        self.sim.initialized = true;
        Ok(())
    }

    pub fn terminate(&mut self) -> CallResult {
        self.sim.phase = Terminated;
        Ok(())
    }

    /// Back to the instantiated state with every start value; FMU states
    /// taken earlier stay valid.
    pub fn reset(&mut self) -> CallResult {
        self.sim = Simulation::with_start_values();
        Ok(())
    }

    fn variable(
        &self,
        base: BaseType,
        vr: u32,
        function: &str,
    ) -> CallResult<&'static Variable<M>> {
        match self.index.lookup(base, vr) {
            Some(i) => Ok(&M::variables()[i]),
            None => {
                let other = [BaseType::Real, BaseType::Integer, BaseType::Boolean]
                    .into_iter()
                    .find(|b| *b != base && self.index.lookup(*b, vr).is_some());
                Err(CallError::error(match other {
                    Some(b) => format!(
                        "{function}: value reference {vr} is not a {} variable of {} (it is a {} variable: {})",
                        base.name(),
                        M::NAME,
                        b.name(),
                        M::variables()[self.index.lookup(b, vr).unwrap_or(0)].name
                    ),
                    None => format!(
                        "{function}: unknown value reference {vr} for {} {} variables",
                        M::NAME,
                        base.name()
                    ),
                }))
            }
        }
    }

    /// fmi2GetXXX for one base type; `out` receives one value per reference.
    pub fn get(
        &mut self,
        base: BaseType,
        vrs: &[u32],
        mut out: impl FnMut(usize, Value),
    ) -> CallResult {
        let function = get_name(base);
        if self.sim.phase == InitializationMode && !self.sim.initialized {
            // Initial outputs follow the current parameters; a parameter
            // error is reported by fmi2ExitInitializationMode, not here.
            let _ = self.initialize_model();
        }
        for (i, &vr) in vrs.iter().enumerate() {
            let var = self.variable(base, vr, function)?;
            let model = &self.sim.model;
            out(
                i,
                match var.kind {
                    Kind::Real { get, .. } => Value::Real(get(model)),
                    Kind::Integer { get, .. } => Value::Integer(get(model)),
                    Kind::Boolean { get, .. } => Value::Boolean(get(model)),
                },
            );
        }
        Ok(())
    }

    /// fmi2SetXXX: every value is checked before any is applied, so a
    /// rejected call changes nothing.
    pub fn set(
        &mut self,
        base: BaseType,
        vrs: &[u32],
        value: impl Fn(usize) -> Value,
    ) -> CallResult {
        let function = set_name(base);
        let mut touches_parameter = false;
        for (i, &vr) in vrs.iter().enumerate() {
            let var = self.variable(base, vr, function)?;
            self.check_settable(var, function)?;
            check_value(var, value(i), function)?;
            touches_parameter |= var.causality == Causality::Parameter;
        }
        let tunable_change = touches_parameter && self.sim.phase == StepComplete;
        if tunable_change {
            // A tunable parameter must leave the model consistent, or nothing changes.
            let mut model = self.sim.model.clone();
            self.apply_all(&mut model, base, vrs, &value);
            model
                .validate()
                .map_err(|e| CallError::error(format!("{function}: {e}")))?;
            self.sim.model = model;
        } else {
            let mut model = std::mem::take(&mut self.sim.model);
            self.apply_all(&mut model, base, vrs, &value);
            self.sim.model = model;
        }
        // Before initialisation ends, outputs follow every value set, inputs
        // included (FMI 2.0 section 4.2.4: in Initialization Mode inputs are
        // set and outputs got interchangeably): the next get or
        // fmi2ExitInitializationMode initialises the model again.
        if self.sim.phase != StepComplete {
            self.sim.initialized = false;
        }
        Ok(())
    }

    fn apply_all(
        &self,
        model: &mut M,
        base: BaseType,
        vrs: &[u32],
        value: &impl Fn(usize) -> Value,
    ) {
        for (i, &vr) in vrs.iter().enumerate() {
            if let Some(k) = self.index.lookup(base, vr) {
                apply(&M::variables()[k], model, value(i));
            }
        }
    }

    fn check_settable(&self, var: &Variable<M>, function: &str) -> CallResult {
        let ok = match (var.causality, self.sim.phase) {
            (Causality::Input, _) => true,
            (Causality::Parameter, Instantiated | InitializationMode) => true,
            (Causality::Parameter, StepComplete) => var.variability == Variability::Tunable,
            _ => false,
        };
        if ok {
            return Ok(());
        }
        let why = match var.causality {
            Causality::Output => "it is an output".to_string(),
            Causality::CalculatedParameter => "it is a calculated parameter".to_string(),
            _ => format!(
                "it is a fixed parameter and the instance is in state {:?} (set it before fmi2ExitInitializationMode)",
                self.sim.phase
            ),
        };
        Err(CallError::error(format!(
            "{function}: cannot set {} (value reference {}): {why}",
            var.name, var.value_reference
        )))
    }

    pub fn do_step(&mut self, current: f64, step: f64) -> CallResult {
        if !(step.is_finite() && step > 0.0) {
            return Err(CallError::error(format!(
                "fmi2DoStep: communicationStepSize {step} must be positive and finite"
            )));
        }
        let now = self.sim.time;
        if !current.is_finite() || (current - now).abs() > 1e-9 * now.abs().max(1.0) {
            return Err(CallError::error(format!(
                "fmi2DoStep: currentCommunicationPoint {current} does not match the FMU time {now}"
            )));
        }
        if let Some(stop) = self.sim.stop_time {
            if current + step > stop + 1e-9 * stop.abs().max(1.0) {
                return Err(CallError::error(format!(
                    "fmi2DoStep: step to {} goes past stopTime {stop}",
                    current + step
                )));
            }
        }
        match self.sim.model.do_step(current, step) {
            Ok(()) => {
                // Last line of defence: no NaN or infinity leaves the FMU.
                // (e.g. a controller stepped with h = f64::MAX overflows.)
                if let Some((name, x)) = non_finite_output(&self.sim.model, &self.real_outputs) {
                    self.sim.phase = Error;
                    return Err(CallError::error(format!(
                        "fmi2DoStep at t = {current} with step {step}: output {name} became {x}; \
                         the instance is in state Error (restore an FMU state or reset)"
                    )));
                }
                self.sim.time = current + step;
                if let Some(warning) = self.sim.model.take_warning() {
                    self.logger.log(
                        Level::Warning,
                        &format!("fmi2DoStep at t = {current}: {warning}"),
                    );
                }
                Ok(())
            }
            Err(e) => {
                // The model is unchanged; the master may roll back or reset.
                self.sim.phase = Error;
                Err(CallError::error(format!(
                    "fmi2DoStep at t = {current}: {e}"
                )))
            }
        }
    }

    /// fmi2GetFMUstate: a copy of everything the master can roll back to.
    pub fn get_state(&mut self, state: &mut *mut Simulation<M>) -> CallResult {
        if state.is_null() {
            let ptr = Box::into_raw(Box::new(self.sim.clone()));
            self.states.push(ptr);
            *state = ptr;
        } else {
            let ptr = self.owned_state(*state, "fmi2GetFMUstate")?;
            unsafe { (*ptr).clone_from(&self.sim) };
        }
        Ok(())
    }

    pub fn set_state(&mut self, state: *mut Simulation<M>) -> CallResult {
        let ptr = self.owned_state(state, "fmi2SetFMUstate")?;
        self.sim.clone_from(unsafe { &*ptr });
        Ok(())
    }

    pub fn free_state(&mut self, state: &mut *mut Simulation<M>) -> CallResult {
        if state.is_null() {
            return Ok(());
        }
        let ptr = self.owned_state(*state, "fmi2FreeFMUstate")?;
        self.states.retain(|&p| p != ptr);
        drop(unsafe { Box::from_raw(ptr) });
        *state = std::ptr::null_mut();
        Ok(())
    }

    fn owned_state(
        &self,
        ptr: *mut Simulation<M>,
        function: &str,
    ) -> CallResult<*mut Simulation<M>> {
        if self.states.contains(&ptr) {
            Ok(ptr)
        } else {
            Err(CallError::error(format!(
                "{function}: {ptr:?} is not an FMU state of this instance (NULL, freed, or from another instance)"
            )))
        }
    }

    pub fn serialize_state(&self, state: *mut Simulation<M>) -> CallResult<Vec<u8>> {
        let ptr = self.owned_state(state, "fmi2SerializeFMUstate")?;
        fmu_state::encode(M::NAME, self.guid, unsafe { &*ptr })
            .map_err(|e| CallError::error(format!("fmi2SerializeFMUstate: {e}")))
    }

    pub fn deserialize_state(
        &mut self,
        bytes: &[u8],
        state: &mut *mut Simulation<M>,
    ) -> CallResult {
        const F: &str = "fmi2DeSerializeFMUstate";
        let sim: Simulation<M> = fmu_state::decode(M::NAME, self.guid, bytes)
            .map_err(|e| CallError::error(format!("{F}: {e}")))?;
        // The checksum catches damage, not a forged or hand-edited state:
        // its time, parameters and inputs must pass the checks a set does.
        if !sim.time.is_finite() {
            return Err(CallError::error(format!(
                "{F}: time {} is not finite",
                sim.time
            )));
        }
        for var in M::variables() {
            if let Kind::Real {
                get, set: Some(_), ..
            } = var.kind
            {
                if matches!(var.causality, Causality::Parameter | Causality::Input) {
                    check_value(var, Value::Real(get(&sim.model)), F)?;
                }
            }
        }
        sim.model
            .validate()
            .map_err(|e| CallError::error(format!("{F}: the state is inconsistent: {e}")))?;
        if state.is_null() {
            let ptr = Box::into_raw(Box::new(sim));
            self.states.push(ptr);
            *state = ptr;
        } else {
            let ptr = self.owned_state(*state, "fmi2DeSerializeFMUstate")?;
            unsafe { *ptr = sim };
        }
        Ok(())
    }

    pub fn last_successful_time(&self) -> CallResult<f64> {
        Ok(self.sim.time)
    }

    /// fmi2GetBooleanStatus(fmi2Terminated): whether the slave wants the
    /// simulation to end (FMI 2.0 section 4.2.3), which ours never do; the
    /// master's own fmi2Terminate is not a request of the slave's.
    pub fn terminated_status(&self) -> CallResult<bool> {
        Ok(false)
    }

    /// Status getters that only make sense after an asynchronous doStep.
    pub fn no_pending_status(&self, function: &str) -> CallResult {
        Err(CallError::discard(format!(
            "{function}: no such status: doStep never returns fmi2Pending (canRunAsynchronuously=false)"
        )))
    }

    /// Functions whose capability flag is false.
    pub fn unsupported(&self, function: &str, flag: &str) -> CallResult {
        Err(CallError::error(format!(
            "{function} is not supported by {} ({flag})",
            M::NAME
        )))
    }

    /// Mark the instance unusable after a panic inside a call.
    pub fn set_fatal(&mut self) {
        self.sim.phase = Fatal;
    }
}

impl<M: FmuModel> Drop for Instance<M> {
    fn drop(&mut self) {
        for ptr in self.states.drain(..) {
            drop(unsafe { Box::from_raw(ptr) });
        }
    }
}

fn get_name(base: BaseType) -> &'static str {
    match base {
        BaseType::Real => "fmi2GetReal",
        BaseType::Integer => "fmi2GetInteger",
        BaseType::Boolean => "fmi2GetBoolean",
        BaseType::String => "fmi2GetString",
    }
}

fn set_name(base: BaseType) -> &'static str {
    match base {
        BaseType::Real => "fmi2SetReal",
        BaseType::Integer => "fmi2SetInteger",
        BaseType::Boolean => "fmi2SetBoolean",
        BaseType::String => "fmi2SetString",
    }
}

/// The first Real output of `model` that is NaN or infinite, if any.
/// A Real output's name and getter, gathered once at instantiation so that
/// the check after every step reads no declaration.
struct RealOutput<M> {
    name: &'static str,
    get: fn(&M) -> f64,
}

fn real_outputs<M>(vars: &[Variable<M>]) -> Vec<RealOutput<M>> {
    vars.iter()
        .filter(|v| v.causality == Causality::Output)
        .filter_map(|v| match v.kind {
            Kind::Real { get, .. } => Some(RealOutput { name: v.name, get }),
            _ => None,
        })
        .collect()
}

fn non_finite_output<M>(model: &M, outputs: &[RealOutput<M>]) -> Option<(&'static str, f64)> {
    outputs.iter().find_map(|o| {
        let x = (o.get)(model);
        (!x.is_finite()).then_some((o.name, x))
    })
}

fn check_value<M>(var: &Variable<M>, value: Value, function: &str) -> CallResult {
    let bad = |why: String| {
        Err(CallError::error(format!(
            "{function}: {} (value reference {}) rejected: {why}",
            var.name, var.value_reference
        )))
    };
    match (&var.kind, value) {
        (Kind::Real { min, max, unit, .. }, Value::Real(v)) => {
            if !v.is_finite() {
                return bad(format!("{v} is not a finite number"));
            }
            if min.is_some_and(|lo| v < lo) || max.is_some_and(|hi| v > hi) {
                return bad(format!(
                    "{v} {} is outside the physical range: it must be {}",
                    unit.name,
                    crate::variables::range_text(*min, *max).unwrap_or_default()
                ));
            }
            Ok(())
        }
        (
            Kind::Integer {
                enumeration: Some(e),
                ..
            },
            Value::Integer(v),
        ) => {
            if e.item(v).is_none() {
                return bad(format!(
                    "{v} is not an item of {} ({})",
                    e.name,
                    e.items
                        .iter()
                        .map(|(n, val, _)| format!("{val} = {n}"))
                        .collect::<Vec<_>>()
                        .join(", ")
                ));
            }
            Ok(())
        }
        (Kind::Integer { min, max, .. }, Value::Integer(v)) => {
            if min.is_some_and(|lo| v < lo) || max.is_some_and(|hi| v > hi) {
                return bad(format!(
                    "{v} is outside the allowed range [{}, {}]",
                    min.unwrap_or(i32::MIN),
                    max.unwrap_or(i32::MAX)
                ));
            }
            Ok(())
        }
        (Kind::Boolean { .. }, Value::Boolean(_)) => Ok(()),
        _ => bad("value of the wrong type".into()),
    }
}

fn apply<M>(var: &Variable<M>, model: &mut M, value: Value) {
    match (&var.kind, value) {
        (Kind::Real { set: Some(set), .. }, Value::Real(v)) => set(model, v),
        (Kind::Integer { set: Some(set), .. }, Value::Integer(v)) => set(model, v),
        (Kind::Boolean { set: Some(set), .. }, Value::Boolean(v)) => set(model, v),
        _ => {}
    }
}
