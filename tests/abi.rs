//! The C ABI of the runtime, called the way a C master calls it: NULL and
//! foreign pointers, calls out of order, and the FMI 2.0 Co-Simulation state
//! table (FMI 2.0.4 section 4.2.4), written out here independently of the
//! runtime's own table.

mod c_master;

use std::ffi::CString;
use std::ptr::{null, null_mut};

use actuator_fmus::each_fmu;
use actuator_fmus::fmi2::abi::{self, ERROR, OK};
use actuator_fmus::fmi2::{Causality, FmuModel, Kind, Variability};
use actuator_fmus::fmi_sys::fmi2::*;
use actuator_fmus::models::{
    ElectricActuator, HydraulicActuator, SeaImpedanceController, SeaPlant,
};
use c_master::{callbacks, last_message, leaked_callbacks};

fn first_real<M: FmuModel>(causality: Causality, fixed: bool) -> (u32, f64) {
    find_real::<M>(causality, fixed).expect("declared")
}

/// The first Real of this causality, if any (ReferenceSignal has no input).
fn find_real<M: FmuModel>(causality: Causality, fixed: bool) -> Option<(u32, f64)> {
    M::variables().iter().find_map(|v| match v.kind {
        Kind::Real { start, .. }
            if v.causality == causality && (!fixed || v.variability == Variability::Fixed) =>
        {
            Some((v.value_reference, start.unwrap_or(0.0)))
        }
        _ => None,
    })
}

fn instantiate_with<M: FmuModel>(
    name: &str,
    kind: fmi2Type,
    g: &str,
    resources: Option<&str>,
    cb: Option<&fmi2CallbackFunctions>,
) -> fmi2Component {
    let name = CString::new(name).unwrap();
    let g = CString::new(g).unwrap();
    let res = resources.map(|r| CString::new(r).unwrap());
    unsafe {
        abi::instantiate::<M>(
            name.as_ptr(),
            kind,
            g.as_ptr(),
            res.as_ref().map_or(null(), |r| r.as_ptr()),
            cb.map_or(null(), |c| c as *const _),
            0,
            0,
        )
    }
}

fn instantiate<M: FmuModel>(name: &str) -> fmi2Component {
    let cb = leaked_callbacks();
    let c = instantiate_with::<M>(
        name,
        fmi2Type_fmi2CoSimulation,
        M::GUID,
        Some("file:///tmp/"),
        Some(cb),
    );
    assert!(!c.is_null());
    c
}

fn instantiate_refuses_bad_arguments_with_a_message<M: FmuModel>() {
    let cb = callbacks();
    let g = M::GUID.to_string();
    assert!(instantiate_with::<M>(
        "nocb",
        fmi2Type_fmi2CoSimulation,
        &g,
        Some("file:///"),
        None
    )
    .is_null());
    let no_logger = fmi2CallbackFunctions { logger: None, ..cb };
    assert!(instantiate_with::<M>(
        "nolog",
        fmi2Type_fmi2CoSimulation,
        &g,
        Some("file:///"),
        Some(&no_logger)
    )
    .is_null());

    assert!(instantiate_with::<M>(
        "me",
        fmi2Type_fmi2ModelExchange,
        &g,
        Some("file:///"),
        Some(&cb)
    )
    .is_null());
    assert!(last_message("me").contains("ModelExchange"));
    assert!(instantiate_with::<M>(
        "guid",
        fmi2Type_fmi2CoSimulation,
        "{bad}",
        Some("file:///"),
        Some(&cb)
    )
    .is_null());
    assert!(last_message("guid").contains("GUID {bad}"));
    // No model reads resources: NULL, "" (the standard's example master)
    // and a plain path instantiate as a URI does.
    for res in [None, Some(""), Some("resources")] {
        let c = instantiate_with::<M>("res", fmi2Type_fmi2CoSimulation, &g, res, Some(&cb));
        assert!(!c.is_null(), "{}: fmuResourceLocation {res:?}", M::NAME);
        unsafe { abi::free_instance::<M>(c) };
    }
}

fn null_and_foreign_components_are_refused_without_crashing<M: FmuModel>() {
    let mut junk = [0u64; 64];
    let foreign = junk.as_mut_ptr() as fmi2Component;
    for c in [null_mut(), foreign] {
        unsafe {
            assert_eq!(abi::enter_initialization_mode::<M>(c), ERROR);
            assert_eq!(abi::do_step::<M>(c, 0.0, 1e-3), ERROR);
            assert_eq!(abi::get_real::<M>(c, null(), 0, null_mut()), ERROR);
            assert_eq!(abi::reset::<M>(c), ERROR);
            abi::free_instance::<M>(c);
        }
    }
}

fn null_arrays_and_buffers_are_errors_and_empty_calls_succeed<M: FmuModel>() {
    let c = instantiate::<M>("arrays");
    unsafe {
        assert_eq!(abi::enter_initialization_mode::<M>(c), OK);
        assert_eq!(abi::exit_initialization_mode::<M>(c), OK);
        assert_eq!(abi::get_real::<M>(c, null(), 0, null_mut()), OK);
        assert_eq!(abi::get_real::<M>(c, null(), 2, null_mut()), ERROR);
        assert!(last_message("arrays").contains("vr is NULL but 2 elements"));
        let vr = [first_real::<M>(Causality::Output, false).0];
        assert_eq!(abi::get_real::<M>(c, vr.as_ptr(), 1, null_mut()), ERROR);
        assert_eq!(abi::set_real::<M>(c, vr.as_ptr(), 1, null()), ERROR);
        // Wrong base type for a value reference.
        let mut i = [0i32];
        assert_eq!(
            abi::get_integer::<M>(c, vr.as_ptr(), 1, i.as_mut_ptr()),
            ERROR
        );
        assert!(last_message("arrays").contains("not a Integer variable"));
        assert_eq!(abi::get_fmu_state::<M>(c, null_mut()), ERROR);
        let mut size = 0usize;
        let mut state: fmi2FMUstate = null_mut();
        assert_eq!(abi::get_fmu_state::<M>(c, &mut state), OK);
        assert_eq!(abi::serialized_fmu_state_size::<M>(c, state, &mut size), OK);
        let mut small = vec![0 as fmi2Byte; size - 1];
        assert_eq!(
            abi::serialize_fmu_state::<M>(c, state, small.as_mut_ptr(), small.len()),
            ERROR
        );
        assert!(last_message("arrays").contains("too small"));
        // A state pointer this instance never handed out.
        let mut bogus = [0u8; 16];
        assert_eq!(
            abi::set_fmu_state::<M>(c, bogus.as_mut_ptr() as fmi2FMUstate),
            ERROR
        );
        assert_eq!(abi::free_fmu_state::<M>(c, &mut state), OK);
        assert!(state.is_null());
        assert_eq!(abi::free_fmu_state::<M>(c, null_mut()), OK);
        abi::free_instance::<M>(c);
    }
}

#[derive(Clone, Copy, PartialEq, Debug)]
enum S {
    Instantiated,
    Init,
    StepComplete,
    Terminated,
    Error,
}

/// Put a fresh instance into state `s`; None if the model cannot get there
/// (only a failing model step reaches Error, and not every model can fail).
fn in_state<M: FmuModel>(name: &str, s: S) -> Option<fmi2Component> {
    let c = instantiate::<M>(name);
    unsafe {
        if s == S::Instantiated {
            return Some(c);
        }
        assert_eq!(abi::enter_initialization_mode::<M>(c), OK);
        if s == S::Init {
            return Some(c);
        }
        assert_eq!(abi::exit_initialization_mode::<M>(c), OK);
        match s {
            S::Terminated => assert_eq!(abi::terminate::<M>(c), OK),
            // A step so long an error-controlled integrator gives up.
            S::Error if abi::do_step::<M>(c, 0.0, 1e7) != ERROR => {
                abi::free_instance::<M>(c);
                return None;
            }
            _ => {}
        }
    }
    Some(c)
}

type Call = Box<dyn Fn(fmi2Component) -> fmi2Status>;

/// The calls of the table with the states FMI 2.0 allows them in.
fn calls<M: FmuModel>() -> Vec<(&'static str, Call, &'static [S])> {
    use S::*;
    const LIVE: &[S] = &[Instantiated, Init, StepComplete, Terminated, Error];
    let input = find_real::<M>(Causality::Input, false);
    let (param, p) = first_real::<M>(Causality::Parameter, true);
    let (output, _) = first_real::<M>(Causality::Output, false);
    let mut calls: Vec<(&'static str, Call, &'static [S])> = unsafe {
        vec![
            (
                "fmi2SetupExperiment",
                Box::new(|c| abi::setup_experiment::<M>(c, 0, 0.0, 0.0, 0, 0.0)),
                &[Instantiated],
            ),
            (
                "fmi2EnterInitializationMode",
                Box::new(|c| abi::enter_initialization_mode::<M>(c)),
                &[Instantiated],
            ),
            (
                "fmi2ExitInitializationMode",
                Box::new(|c| abi::exit_initialization_mode::<M>(c)),
                &[Init],
            ),
            (
                "fmi2Terminate",
                Box::new(|c| abi::terminate::<M>(c)),
                &[StepComplete],
            ),
            ("fmi2Reset", Box::new(|c| abi::reset::<M>(c)), LIVE),
            (
                "fmi2SetDebugLogging",
                Box::new(|c| abi::set_debug_logging::<M>(c, 1, 0, null())),
                LIVE,
            ),
            (
                "fmi2GetReal",
                Box::new(move |c| {
                    let mut v = [0.0];
                    abi::get_real::<M>(c, [output].as_ptr(), 1, v.as_mut_ptr())
                }),
                &[Init, StepComplete, Terminated, Error],
            ),
            (
                "fmi2SetReal(fixed parameter)",
                Box::new(move |c| abi::set_real::<M>(c, [param].as_ptr(), 1, [p].as_ptr())),
                &[Instantiated, Init],
            ),
            (
                "fmi2DoStep",
                Box::new(|c| abi::do_step::<M>(c, 0.0, 1e-4)),
                &[StepComplete],
            ),
            (
                "fmi2GetFMUstate",
                Box::new(|c| {
                    let mut s: fmi2FMUstate = null_mut();
                    abi::get_fmu_state::<M>(c, &mut s)
                }),
                LIVE,
            ),
            (
                "fmi2CancelStep",
                Box::new(|c| abi::cancel_step::<M>(c)),
                &[],
            ),
            (
                "fmi2GetRealStatus",
                Box::new(|c| {
                    let mut t = 0.0;
                    abi::get_real_status::<M>(c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut t)
                }),
                &[StepComplete, Terminated],
            ),
        ]
    };
    if let Some((input, u)) = input {
        calls.push((
            "fmi2SetReal(input)",
            Box::new(move |c| unsafe { abi::set_real::<M>(c, [input].as_ptr(), 1, [u].as_ptr()) }),
            &[Instantiated, Init, StepComplete],
        ));
    }
    calls
}

fn check_state_table<M: FmuModel>() {
    use S::*;
    let mut checked = 0;
    let calls = calls::<M>();
    let expected = calls.len() * 4;
    for (name, call, allowed) in calls {
        for s in [Instantiated, Init, StepComplete, Terminated, Error] {
            let inst = format!("table-{}-{name}-{s:?}", M::NAME);
            let Some(c) = in_state::<M>(&inst, s) else {
                continue;
            };
            let status = call(c);
            if allowed.contains(&s) {
                assert_eq!(
                    status,
                    OK,
                    "{} {name} in {s:?}: {}",
                    M::NAME,
                    last_message(&inst)
                );
            } else {
                assert_eq!(status, ERROR, "{} {name} must be refused in {s:?}", M::NAME);
                let msg = last_message(&inst);
                assert!(
                    msg.contains("not allowed")
                        || msg.contains("cannot set")
                        || msg.contains("only allowed"),
                    "{name} in {s:?}: {msg:?}"
                );
            }
            unsafe { abi::free_instance::<M>(c) };
            checked += 1;
        }
    }
    assert!(checked >= expected, "{}: {checked} cases", M::NAME);
}

#[test]
fn state_table_of_fmi2_cosimulation_is_enforced_for_every_fmu() {
    each_fmu!(check_state_table);
}

fn unsupported_functions_say_so<M: FmuModel>() {
    let c = in_state::<M>("unsupported", S::StepComplete).unwrap();
    unsafe {
        let st = abi::unsupported::<M>(
            c,
            abi::Function::GetDirectionalDerivative,
            "providesDirectionalDerivative=false",
        );
        assert_eq!(st, ERROR);
        assert!(last_message("unsupported").contains("not supported"));
        abi::free_instance::<M>(c);
    }
}

/// Only an error-controlled integrator can fail a step; HydraulicActuator has one.
#[test]
fn error_state_recovers_by_restoring_an_fmu_state() {
    type M = HydraulicActuator;
    let c = in_state::<M>("recover", S::StepComplete).unwrap();
    unsafe {
        let mut saved: fmi2FMUstate = null_mut();
        assert_eq!(abi::get_fmu_state::<M>(c, &mut saved), OK);
        assert_eq!(abi::do_step::<M>(c, 0.0, 1e7), ERROR);
        assert!(last_message("recover").contains("internal steps"));
        assert_eq!(
            abi::do_step::<M>(c, 0.0, 1e-3),
            ERROR,
            "Error state refuses doStep"
        );
        assert_eq!(abi::set_fmu_state::<M>(c, saved), OK);
        assert_eq!(abi::do_step::<M>(c, 0.0, 1e-3), OK);
        abi::free_instance::<M>(c);
    }
}

fn damaged_or_foreign_serialised_states_are_refused<M: FmuModel>() {
    let c = in_state::<M>("serial", S::StepComplete).unwrap();
    unsafe {
        let mut state: fmi2FMUstate = null_mut();
        assert_eq!(abi::get_fmu_state::<M>(c, &mut state), OK);
        let mut size = 0usize;
        assert_eq!(abi::serialized_fmu_state_size::<M>(c, state, &mut size), OK);
        let mut bytes = vec![0 as fmi2Byte; size];
        assert_eq!(
            abi::serialize_fmu_state::<M>(c, state, bytes.as_mut_ptr(), size),
            OK
        );
        let try_load = |data: &[fmi2Byte]| {
            let mut out: fmi2FMUstate = null_mut();
            let st = abi::deserialize_fmu_state::<M>(c, data.as_ptr(), data.len(), &mut out);
            (st, out)
        };
        let (st, good) = try_load(&bytes);
        assert_eq!(st, OK);
        assert!(!good.is_null());
        for cut in [0, 1, 8, size / 2, size - 1] {
            let (st, out) = try_load(&bytes[..cut]);
            assert_eq!(st, ERROR, "truncated to {cut}");
            assert!(out.is_null());
        }
        let mut longer = bytes.clone();
        longer.extend_from_slice(&[0; 7]);
        assert_eq!(try_load(&longer).0, ERROR);
        let mut corrupt = bytes.clone();
        corrupt[size / 2] ^= 0x11;
        assert_eq!(try_load(&corrupt).0, ERROR);
        assert!(last_message("serial").contains("checksum"));
        // Same bytes, another model's GUID: patch the GUID inside the envelope.
        let mut foreign = bytes.clone();
        let g = M::GUID.to_string();
        let at = foreign
            .windows(g.len())
            .position(|w| w.iter().map(|&b| b as u8).eq(g.bytes()))
            .unwrap();
        foreign[at + 1] = if foreign[at + 1] as u8 == b'0' {
            b'1'
        } else {
            b'0'
        } as fmi2Byte;
        assert_eq!(try_load(&foreign).0, ERROR);
        assert!(last_message("serial").contains("another model"));
        assert_eq!(
            abi::deserialize_fmu_state::<M>(c, null(), 10, &mut state),
            ERROR
        );
        abi::free_instance::<M>(c);
    }
}

#[test]
fn instantiate_refuses_bad_arguments_with_a_message_for_every_fmu() {
    each_fmu!(instantiate_refuses_bad_arguments_with_a_message);
}

#[test]
fn null_and_foreign_components_are_refused_without_crashing_for_every_fmu() {
    each_fmu!(null_and_foreign_components_are_refused_without_crashing);
}

#[test]
fn null_arrays_and_buffers_are_errors_and_empty_calls_succeed_for_every_fmu() {
    each_fmu!(null_arrays_and_buffers_are_errors_and_empty_calls_succeed);
}

#[test]
fn unsupported_functions_say_so_for_every_fmu() {
    each_fmu!(unsupported_functions_say_so);
}

#[test]
fn damaged_or_foreign_serialised_states_are_refused_for_every_fmu() {
    each_fmu!(damaged_or_foreign_serialised_states_are_refused);
}

#[test]
fn another_models_component_is_refused() {
    // A master that mixes up two FMUs' components gets an error, not a misread.
    let hydraulic = instantiate::<HydraulicActuator>("mixed-up");
    unsafe {
        assert_eq!(abi::enter_initialization_mode::<SeaPlant>(hydraulic), ERROR);
        assert_eq!(
            abi::do_step::<SeaImpedanceController>(hydraulic, 0.0, 1e-3),
            ERROR
        );
        abi::free_instance::<ElectricActuator>(hydraulic); // ignored: not its instance
        assert_eq!(
            abi::enter_initialization_mode::<HydraulicActuator>(hydraulic),
            OK
        );
        abi::free_instance::<HydraulicActuator>(hydraulic);
    }
}

/// A model whose step panics, standing in for a bug: the only way into the
/// Fatal state.
#[derive(Clone, Default, serde::Serialize, serde::Deserialize)]
struct Faulty {
    x: f64,
}

static FAULTY_VARS: &[actuator_fmus::fmi2::Variable<Faulty>] =
    &[
        actuator_fmus::real_var!(Faulty, "x", 0, actuator_fmus::units::ONE, x)
            .input(0.0)
            .describe("an input"),
    ];

impl FmuModel for Faulty {
    const NAME: &'static str = "Faulty";
    const DESCRIPTION: &'static str = "panics in doStep";
    const GUID: &'static str = "{faulty}";
    const PROVENANCE: actuator_fmus::fmi2::Provenance = actuator_fmus::models::PROVENANCE;
    const DEFAULT_EXPERIMENT: actuator_fmus::fmi2::DefaultExperiment =
        actuator_fmus::fmi2::DefaultExperiment {
            start_time: 0.0,
            stop_time: 1.0,
            tolerance: 1e-6,
            step_size: 1e-3,
        };
    fn variables() -> &'static [actuator_fmus::fmi2::Variable<Self>] {
        FAULTY_VARS
    }
    fn documentation() -> actuator_fmus::fmi2::Documentation {
        actuator_fmus::fmi2::Documentation {
            body_html: "",
            references: &[],
        }
    }
    fn validate(&self) -> Result<(), actuator_fmus::fmi2::ModelError> {
        Ok(())
    }
    fn initialize(&mut self) -> Result<(), actuator_fmus::fmi2::ModelError> {
        Ok(())
    }
    fn do_step(&mut self, _: f64, _: f64) -> Result<(), actuator_fmus::fmi2::ModelError> {
        panic!("index out of bounds (simulated bug)")
    }
}

#[test]
fn a_panic_becomes_fmi2_fatal_and_the_fatal_state_refuses_everything_but_free() {
    let c = instantiate::<Faulty>("fatal");
    unsafe {
        assert_eq!(abi::enter_initialization_mode::<Faulty>(c), OK);
        assert_eq!(abi::exit_initialization_mode::<Faulty>(c), OK);
        assert_eq!(abi::do_step::<Faulty>(c, 0.0, 1e-3), abi::FATAL);
        assert!(
            last_message("fatal").contains("internal error (index out of bounds (simulated bug))")
        );
        // Fatal (FMI 2.0 4.2.4): no function but fmi2FreeInstance may be called.
        let mut v = [0.0];
        assert_eq!(
            abi::get_real::<Faulty>(c, [0u32].as_ptr(), 1, v.as_mut_ptr()),
            abi::FATAL
        );
        assert_eq!(abi::reset::<Faulty>(c), abi::FATAL);
        let mut s: fmi2FMUstate = null_mut();
        assert_eq!(abi::get_fmu_state::<Faulty>(c, &mut s), abi::FATAL);
        assert_eq!(
            abi::set_debug_logging::<Faulty>(c, 1, 0, null()),
            abi::FATAL
        );
        assert!(last_message("fatal").contains("state Fatal"));
        abi::free_instance::<Faulty>(c);
    }
}

#[test]
fn the_terminated_status_is_the_slaves_request_never_the_masters_terminate() {
    // FMI 2.0 section 4.2.3: fmi2Terminated says whether the slave wants
    // the simulation to end; ours never ask, also after fmi2Terminate.
    type M = actuator_fmus::models::SeaPlant;
    let c = in_state::<M>("status", S::Terminated).unwrap();
    let mut v = 1;
    unsafe {
        assert_eq!(
            abi::get_boolean_status::<M>(c, fmi2StatusKind_fmi2Terminated, &mut v),
            OK
        );
        abi::free_instance::<M>(c);
    }
    assert_eq!(v, 0);
}
