//! The HydraulicActuator FMU: declaration of its variables and the
//! integration of `physics::hydraulic` over one communication step.

use std::sync::LazyLock;

use serde::{Deserialize, Serialize};

use crate::fmi2::{DefaultExperiment, Documentation, FmuModel, ModelError, Provenance, Variable};
use crate::physics::hydraulic::{self, Effects, Inputs, Parameters, State};
use crate::solver::{self, rosenbrock, StepControl, Tolerances};
use crate::units::*;
use crate::{real_out, real_var};

#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct HydraulicActuator {
    /// Seed 000's cylinder; its supply_pressure and tank_pressure are inputs here.
    pub p: Parameters,
    /// The effects beyond the paper (each off by default).
    pub e: Effects,
    pub u: Inputs,
    pub s: State,
    /// LuGre bristle deflection z [m] (0 with the smooth friction curve).
    pub bristle: f64,
    /// p_a(0), fixed at initialisation (the calculated parameter pressure_a_start).
    pub pressure_a_start: f64,
    pub solver: StepControl,
    /// Relative tolerance from fmi2SetupExperiment; 0 = the default.
    pub rtol: f64,
}

/// Default relative tolerance, also the DefaultExperiment's.
pub const DEFAULT_RTOL: f64 = 1e-7;

/// Integrator settings: relative 1e-7, absolute per state component.
pub const TOLERANCES: Tolerances<6> = Tolerances {
    rtol: 1e-7,
    // spool [1], spool velocity [1/s], p_a, p_b [Pa], x [m], v [m/s]
    atol: [1e-7, 1e-4, 1.0, 1.0, 1e-10, 1e-8],
    max_step: 1e-3,
    max_steps: 2_000_000,
};

/// TOLERANCES with the LuGre bristle state: absolute 1e-11 m of z (1e-4 N
/// of bristle force at the default sigma_0), scaled as `tol` is.
pub fn lugre_tolerances(tol: &Tolerances<6>) -> Tolerances<7> {
    let scale = tol.rtol / TOLERANCES.rtol;
    Tolerances {
        rtol: tol.rtol,
        atol: std::array::from_fn(|i| if i < 6 { tol.atol[i] } else { 1e-11 * scale }),
        max_step: tol.max_step,
        max_steps: tol.max_steps,
    }
}

type H = HydraulicActuator;

/// 0.3 s (seed 000 Fig. 5) at the 0.1 ms controller period, tolerance
/// DEFAULT_RTOL: HydraulicActuator's and HydraulicCylinder's.
pub const HYDRAULIC_EXPERIMENT: DefaultExperiment = DefaultExperiment {
    start_time: 0.0,
    stop_time: 0.3,
    tolerance: DEFAULT_RTOL,
    step_size: 1e-4,
};

/// The valve and chamber equations' references beside seed 000.
pub const MERRITT: &str = "H. E. Merritt, Hydraulic Control Systems, Wiley, 1967.";
pub const DORMAND_PRINCE: &str = "E. Hairer, S. P. Nørsett, G. Wanner, Solving Ordinary Differential Equations I, Springer, 1993 (Dormand–Prince 5(4)).";

/// The paper the seed 000 FMUs follow.
pub const SEED_000: &str = "T. Boaventura, M. Focchi, M. Frigerio, J. Buchli, C. Semini, G. A. Medrano-Cerda, \
     D. G. Caldwell, \"On the role of load motion compensation in high-performance force control\", \
     IEEE/RSJ IROS 2012 (seed 000).";

static VARIABLES: LazyLock<Vec<Variable<H>>> = LazyLock::new(|| {
    let mut v = vec![
        // Inputs
        real_var!(H, "valve_command", 0, ONE, u.valve_command)
            .input(0.0)
            .describe(
                "Normalised servo-valve command u; clamped to [-1, 1]; positive extends the piston",
            ),
        real_var!(H, "external_force", 1, NEWTON, u.external_force)
            .input(0.0)
            .describe("External force on the load, positive in the extending direction"),
        // Outputs
        real_out!(H, "force", 10, NEWTON, |m: &H| m.p.force(&m.e, &m.s))
            .output()
            .describe("Load-cell force F = A_a p_a - A_b p_b"),
        real_out!(H, "position", 11, METRE, |m: &H| m.s[hydraulic::POSITION])
            .output()
            .display("mm")
            .describe("Piston (load) position x; 0 = fully retracted"),
        real_out!(H, "velocity", 12, METRE_PER_SECOND, |m: &H| m.s
            [hydraulic::VELOCITY])
        .output()
        .describe("Piston (load) velocity v"),
    ];
    v.extend(crate::hydraulic_outputs!(H; stiffness: []; friction: []));
    v.extend(crate::hydraulic_parameters!(H, p; supply: input));
    // Effects beyond seed 000, each off by default.
    v.extend(crate::hydraulic_effect_parameters!(H));
    v.extend([
        real_var!(H, "end_stop_damping_ratio", 130, ONE, e.end_stop_damping_ratio)
            .parameter(0.7)
            .non_negative()
            .describe("Damping ratio zeta_s of the end-stop contact: c_s = 2 zeta_s sqrt(k_s M)"),
        Variable::<H>::boolean(
            "start_in_equilibrium",
            131,
            |m: &H| m.e.start_in_equilibrium,
            Some(|m: &mut H, x: bool| m.e.start_in_equilibrium = x),
        )
        .parameter_bool(false)
        .describe(
            "Start with the load at rest: p_a(0) = (A_b p_b(0) - F_ext(0)) / A_a instead of \
             alpha p_b(0) (F(0) = 0)",
        ),
        // Calculated parameters
        real_out!(H, "pressure_a_start", 200, PASCAL, |m: &H| m.pressure_a_start)
            .calculated()
            .display("bar")
            .describe(
                "Initial pressure in chamber A: alpha * pressure_b_start, or with start_in_equilibrium \
                 (A_b pressure_b_start - F_ext(0)) / A_a",
            ),
    ]);
    v.extend(crate::cylinder_areas!(H));
    v
});

/// The rules between parameters of a cylinder whose supply and tank
/// pressures are inputs, and between its effect parameters.
pub fn validate_ported(p: &Parameters, e: &Effects) -> Result<(), ModelError> {
    let error = |(name, value, why)| ModelError::parameter(name, value, why);
    p.validate_cylinder().map_err(error)?;
    e.validate().map_err(error)
}

impl HydraulicActuator {
    /// The state at the communication point.
    pub fn state(&self) -> State {
        self.s
    }

    /// TOLERANCES scaled to the master's relative tolerance, if it gave one.
    fn tolerances(&self) -> Tolerances<6> {
        TOLERANCES.with_relative(self.rtol)
    }
}

impl FmuModel for HydraulicActuator {
    const GUID: &str = super::guids::HYDRAULIC_ACTUATOR;
    const PROVENANCE: Provenance = super::PROVENANCE;
    const NAME: &'static str = "HydraulicActuator";
    const DESCRIPTION: &'static str =
        "Valve-controlled asymmetric hydraulic cylinder driving a mass (HyQ HFE joint, seed 000)";
    const DEFAULT_EXPERIMENT: DefaultExperiment = HYDRAULIC_EXPERIMENT;

    fn variables() -> &'static [Variable<Self>] {
        &VARIABLES
    }

    fn documentation() -> Documentation {
        Documentation {
            body_html: include_str!("hydraulic_actuator.html"),
            references: &[
                SEED_000,
                MERRITT,
                DORMAND_PRINCE,
                "J. Rang, L. Angermann, New Rosenbrock W-methods of order 3 for partial differential algebraic equations of index 1, BIT Numerical Mathematics 45, 2005 (ROS34PW2, used with friction).",
            ],
        }
    }

    /// Rules between parameters. Supply and tank pressures are inputs here:
    /// any finite values are accepted, a supply below the tank pressure
    /// drives oil backwards through the valve (the orifices are signed).
    fn validate(&self) -> Result<(), ModelError> {
        validate_ported(&self.p, &self.e)
    }

    fn initialize(&mut self) -> Result<(), ModelError> {
        self.s = self
            .p
            .initial_state(&self.e, &self.u)
            .map_err(|(name, value, why)| ModelError::parameter(name, value, why))?;
        self.pressure_a_start = self.s[hydraulic::PRESSURE_A];
        self.bristle = 0.0;
        self.solver = StepControl::default();
        Ok(())
    }

    fn set_tolerance(&mut self, relative: f64) {
        self.rtol = solver::master_rtol(relative);
    }

    /// Dormand–Prince 5(4); with friction, whose F_C / v_Coul damping makes
    /// the equations stiff near v = 0, the Rosenbrock-W method ROS34PW2 with
    /// the stiff diagonal of the Jacobian (docs/model-reference.md,
    /// Numerical method).
    fn do_step(&mut self, time: f64, step: f64) -> Result<(), ModelError> {
        let tol = self.tolerances();
        let (p, e, u) = (&self.p, &self.e, &self.u);
        let result = if e.lugre() {
            let mut s = hydraulic::join(&self.s, self.bristle);
            let r = rosenbrock::integrate(
                |s| p.lugre_derivatives(e, u, s),
                |s| p.lugre_stiff_diagonal(e, s),
                |s| p.project_lugre(e, s),
                time,
                time + step,
                &mut s,
                &mut self.solver,
                &lugre_tolerances(&tol),
            );
            (self.s, self.bristle) = hydraulic::split(&s);
            r
        } else if e.has_friction() {
            rosenbrock::integrate(
                |s| p.derivatives(e, u, s),
                |s| p.stiff_diagonal(e, s),
                |s| p.project(e, s),
                time,
                time + step,
                &mut self.s,
                &mut self.solver,
                &tol,
            )
        } else {
            solver::integrate(
                |_, s| p.derivatives(e, u, s),
                |s| p.project(e, s),
                time,
                time + step,
                &mut self.s,
                &mut self.solver,
                &tol,
            )
        };
        result.map_err(|e| ModelError::new(e.to_string()))
    }
}
