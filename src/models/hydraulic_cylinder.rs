//! The HydraulicCylinder FMU: HydraulicActuator's valve and cylinder with a
//! rod port instead of a load. The equations are `physics::hydraulic`'s
//! (`Parameters::rod_port_derivatives`, `rod_force`): one implementation
//! for both FMUs.

use std::sync::LazyLock;

use serde::{Deserialize, Serialize};

use super::hydraulic_actuator::{
    validate_ported, DORMAND_PRINCE, HYDRAULIC_EXPERIMENT, MERRITT, SEED_000, TOLERANCES,
};
use crate::fmi2::{DefaultExperiment, Documentation, FmuModel, ModelError, Provenance, Variable};
use crate::physics::hydraulic::{self, Effects, Parameters, State};
use crate::solver::{self, rosenbrock, StepControl, Tolerances};
use crate::units::*;
use crate::{real_out, real_var};

/// Inputs, held over a step (the rod moves at rod_velocity over it).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct RodPortInputs {
    pub valve_command: f64,
    pub rod_position: f64,
    pub rod_velocity: f64,
}

#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct HydraulicCylinder {
    /// The cylinder's parameters; the load fields are unused (there is no
    /// load), supply_pressure and tank_pressure are inputs.
    pub p: Parameters,
    pub e: Effects,
    /// c_s [N.s/m], the end stops' damping coefficient.
    pub end_stop_damping: f64,
    pub u: RodPortInputs,
    /// Spool, spool velocity, p_a, p_b, and the rod's x and v over the step.
    pub s: State,
    /// LuGre bristle deflection z [m] (0 with the smooth friction curve).
    pub bristle: f64,
    pub pressure_a_start: f64,
    pub solver: StepControl,
    pub rtol: f64,
}

type C = HydraulicCylinder;

/// HydraulicActuator's end-stop damping 2 * 0.7 * sqrt(1e8 N/m * 50 kg),
/// so that the cylinder on a 50 kg LoadMass has the actuator's stops.
pub const END_STOP_DAMPING: f64 = 98_994.949_366_116_66;

static VARIABLES: LazyLock<Vec<Variable<C>>> = LazyLock::new(|| {
    let mut v = vec![
        // Inputs
        real_var!(C, "valve_command", 0, ONE, u.valve_command)
            .input(0.0)
            .describe(
                "Normalised servo-valve command u; clamped to [-1, 1]; positive extends the piston",
            ),
        real_var!(C, "rod_position", 1, METRE, u.rod_position)
            .input(0.04)
            .display("mm")
            .describe(
                "Rod (piston) position x at the start of the step, 0 = fully retracted; \
                 over the step x(t) = rod_position + rod_velocity (t - t_k)",
            ),
        real_var!(C, "rod_velocity", 2, METRE_PER_SECOND, u.rod_velocity)
            .input(0.0)
            .display("mm/s")
            .describe("Rod velocity v, held over the step; positive extends"),
        // Outputs
        real_out!(C, "force", 10, NEWTON, |m: &C| m.p.rod_force(
            &m.e,
            m.end_stop_damping,
            &m.state(),
            m.bristle
        ))
        .output()
        .feedthrough(&["rod_position", "rod_velocity"])
        .describe(
            "Force of the cylinder on its rod, A_a p_a - A_b p_b - F_fr + F_stop; positive extends",
        ),
        real_out!(C, "piston_force", 21, NEWTON, |m: &C| m.p.force(&m.e, &m.s))
            .output()
            .describe(
                "Force of the oil on the piston, F = A_a p_a - A_b p_b \
                 (HydraulicActuator's load-cell force)",
            ),
    ];
    v.extend(crate::hydraulic_outputs!(C; stiffness: ["rod_position"]; friction: ["rod_velocity"]));
    v.extend(crate::hydraulic_parameters!(C, p; supply: input; no load));
    v.extend(crate::hydraulic_effect_parameters!(C));
    v.extend([
        real_var!(
            C,
            "end_stop_damping",
            132,
            NEWTON_SECOND_PER_METRE,
            end_stop_damping
        )
        .parameter(END_STOP_DAMPING)
        .non_negative()
        .describe(
            "Damping c_s of the end-stop contact (default: HydraulicActuator's \
                 2 * 0.7 * sqrt(k_s * 50 kg))",
        ),
        real_out!(C, "pressure_a_start", 200, PASCAL, |m: &C| m
            .pressure_a_start)
        .calculated()
        .display("bar")
        .describe("Initial pressure in chamber A: alpha * pressure_b_start, so F(0) = 0"),
    ]);
    v.extend(crate::cylinder_areas!(C));
    v
});

impl HydraulicCylinder {
    /// The state at the communication point: the chambers' state with the
    /// rod where the inputs put it.
    pub fn state(&self) -> State {
        let mut s = self.s;
        s[hydraulic::POSITION] = self.u.rod_position;
        s[hydraulic::VELOCITY] = self.u.rod_velocity;
        s
    }

    fn tolerances(&self) -> Tolerances<6> {
        TOLERANCES.with_relative(self.rtol)
    }
}

impl FmuModel for HydraulicCylinder {
    const GUID: &str = super::guids::HYDRAULIC_CYLINDER;
    const PROVENANCE: Provenance = super::PROVENANCE;
    const NAME: &'static str = "HydraulicCylinder";
    const DESCRIPTION: &'static str =
        "Valve-controlled asymmetric hydraulic cylinder with a rod port (HydraulicActuator without its load)";
    const DEFAULT_EXPERIMENT: DefaultExperiment = HYDRAULIC_EXPERIMENT;

    fn variables() -> &'static [Variable<Self>] {
        &VARIABLES
    }

    fn documentation() -> Documentation {
        Documentation {
            body_html: include_str!("hydraulic_cylinder.html"),
            references: &[SEED_000, MERRITT, DORMAND_PRINCE],
        }
    }

    fn validate(&self) -> Result<(), ModelError> {
        validate_ported(&self.p, &self.e)
    }

    fn initialize(&mut self) -> Result<(), ModelError> {
        self.pressure_a_start = self.p.pressure_a_start();
        let (x, v) = (self.u.rod_position, self.u.rod_velocity);
        self.s = [
            0.0,
            0.0,
            self.pressure_a_start,
            self.p.pressure_b_start,
            x,
            v,
        ];
        self.bristle = 0.0;
        self.solver = StepControl::default();
        Ok(())
    }

    fn set_tolerance(&mut self, relative: f64) {
        self.rtol = solver::master_rtol(relative);
    }

    /// Dormand–Prince 5(4) on the valve and chamber states, with the rod
    /// carried along as x' = v, v' = 0 (so x(t) = x_k + v_k (t - t_k)
    /// exactly). Friction acts on the rod, not on these states, so the
    /// equations are no stiffer with it than without.
    fn do_step(&mut self, time: f64, step: f64) -> Result<(), ModelError> {
        let tol = self.tolerances();
        self.s = self.state();
        let (p, e, command) = (&self.p, &self.e, self.u.valve_command);
        if e.lugre() {
            // The bristles ride along as a 7th state; d(z')/dz = -sigma_0
            // |v|/g is stiff at speed, so the Rosenbrock-W method.
            let mut s = hydraulic::join(&self.s, self.bristle);
            rosenbrock::integrate(
                |s| p.lugre_rod_port_derivatives(e, command, s),
                |s| p.lugre_rod_port_diagonal(e, s),
                |s| p.project_lugre(e, s),
                time,
                time + step,
                &mut s,
                &mut self.solver,
                &super::hydraulic_actuator::lugre_tolerances(&tol),
            )
            .map_err(|e| ModelError::new(e.to_string()))?;
            (self.s, self.bristle) = hydraulic::split(&s);
            return Ok(());
        }
        solver::integrate(
            |_, s| p.rod_port_derivatives(e, command, s),
            |s| p.project(e, s),
            time,
            time + step,
            &mut self.s,
            &mut self.solver,
            &tol,
        )
        .map_err(|e| ModelError::new(e.to_string()))
    }
}
