//! The HydraulicPowerUnit FMU: declaration of its variables and the
//! integration of `physics::power_unit` over one communication step.
//!
//! Each step is solved piece by piece in closed form
//! (`physics::power_unit`'s `advance`): exact while the relief valve is
//! closed, across the precharge and at the -1 bar floor; with the valve
//! open the capacitance is frozen over a piece that moves the pressure by
//! at most sqrt(rtol) of itself. One power function per 0.1 ms step.

use std::sync::LazyLock;

use serde::{Deserialize, Serialize};

use crate::fmi2::{DefaultExperiment, Documentation, FmuModel, ModelError, Provenance, Variable};
use crate::physics::power_unit::{Inputs, Parameters, State, OIL};
use crate::solver;
use crate::units::*;
use crate::{real_out, real_var};

#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct HydraulicPowerUnit {
    pub p: Parameters,
    pub u: Inputs,
    pub s: State,
    /// Relative tolerance from fmi2SetupExperiment; 0 = the default.
    pub rtol: f64,
    /// Steps since the gas law was last evaluated by the power function.
    pub steps_since_exact: u32,
}

/// Default relative tolerance, also the DefaultExperiment's.
pub const DEFAULT_RTOL: f64 = 1e-7;

/// Steps between evaluations of the gas law by the power function.
const EXACT_EVERY: u32 = 256;

type U = HydraulicPowerUnit;

const START: Parameters = Parameters::DEFAULT;

static VARIABLES: LazyLock<Vec<Variable<U>>> = LazyLock::new(|| {
    vec![
        // Input
        real_var!(U, "supply_flow", 0, CUBIC_METRE_PER_SECOND, u.supply_flow)
            .input(0.0)
            .display("l/min")
            .describe("Flow Q_demand drawn from the supply line (HydraulicActuator.supply_flow)"),
        // Outputs
        real_out!(U, "supply_pressure", 10, PASCAL, |m: &U| m.p.pressure(&m.s))
            .output()
            .display("bar")
            .describe(
                "Supply pressure p_s, gauge (to HydraulicActuator.supply_pressure); held at -1 bar \
                 while a cavity is open",
            ),
        real_out!(U, "relief_flow", 11, CUBIC_METRE_PER_SECOND, |m: &U| m
            .p
            .relief_flow(m.p.pressure(&m.s)))
        .output()
        .display("l/min")
        .describe("Flow through the relief valve to tank, Q_r = K_r max(0, p_s - p_r)"),
        real_out!(U, "accumulator_oil_volume", 12, CUBIC_METRE, |m: &U| m.s[OIL])
        .output()
        .display("l")
        .describe("Oil in the accumulator, V_oil = V_0 (1 - (P_0/P_s)^(1/n)) above the precharge, else 0"),
        real_out!(U, "pump_power", 13, WATT, |m: &U| m.p.pump_power(m.p.pressure(&m.s)))
            .output()
            .describe("Hydraulic power of the pump, p_s Q_pump"),
        real_out!(U, "stored_energy", 14, JOULE, |m: &U| m.p.stored_energy(&m.s))
            .output()
            .describe(
                "Energy stored from 0 gauge: V_line p_s^2/(2 beta) in the line's oil plus \
                 (P_s V_gas - P_0 V_0)/(n - 1) - p_atm V_oil in the gas",
            ),
        real_out!(U, "cavity_volume", 15, CUBIC_METRE, |m: &U| m.p.cavity_volume(&m.s))
            .output()
            .display("cm3")
            .describe(
                "Cavity in the supply line at the -1 bar floor: demand beyond the pump's delivery \
                 met from the void, V_cav' = Q_demand + Q_r - Q_pump, refilled before the pressure rises",
            ),
        // Parameters
        real_var!(U, "pump_flow", 100, CUBIC_METRE_PER_SECOND, p.pump_flow)
            .parameter(START.pump_flow)
            .display("l/min")
            .non_negative()
            .describe("Pump delivery Q_pump (constant speed, fixed displacement)"),
        real_var!(U, "relief_pressure", 101, PASCAL, p.relief_pressure)
            .parameter(START.relief_pressure)
            .display("bar")
            .non_negative()
            .describe("Cracking pressure p_r of the relief valve, gauge"),
        real_var!(U, "relief_flow_gain", 102, CUBIC_METRE_PER_SECOND_PASCAL, p.relief_flow_gain)
            .parameter(START.relief_flow_gain)
            .display("l/(min.bar)")
            .positive()
            .describe("Relief valve flow gain K_r: Q_r = K_r max(0, p_s - p_r)"),
        real_var!(U, "line_volume", 103, CUBIC_METRE, p.line_volume)
            .parameter(START.line_volume)
            .display("l")
            .positive()
            .describe("Oil volume V_line of the supply line (pump outlet to the consumer)"),
        real_var!(U, "accumulator_volume", 104, CUBIC_METRE, p.accumulator_volume)
            .parameter(START.accumulator_volume)
            .display("l")
            .non_negative()
            .describe("Accumulator size V_0: gas volume at and below the precharge; 0 = no accumulator"),
        real_var!(U, "precharge_pressure", 105, PASCAL, p.precharge_pressure)
            .parameter(START.precharge_pressure)
            .display("bar")
            .non_negative()
            .describe("Gas precharge, gauge: P_0 = precharge_pressure + 101325 Pa absolute"),
        real_var!(U, "polytropic_exponent", 106, ONE, p.polytropic_exponent)
            .parameter(START.polytropic_exponent)
            .range(1.0, 2.0)
            .describe("Polytropic exponent n of the gas: P V_gas^n constant; 1 isothermal, 1.4 adiabatic nitrogen"),
        real_var!(U, "bulk_modulus", 107, PASCAL, p.bulk_modulus)
            .parameter(START.bulk_modulus)
            .display("bar")
            .positive()
            .describe("Bulk modulus beta of the oil in the line"),
        // Calculated parameters
        real_out!(U, "supply_pressure_start", 200, PASCAL, |m: &U| m
            .p
            .steady_pressure())
        .calculated()
        .display("bar")
        .describe("Initial supply pressure: the steady value with no demand, p_r + Q_pump/K_r"),
    ]
});

impl FmuModel for HydraulicPowerUnit {
    const GUID: &str = super::guids::HYDRAULIC_POWER_UNIT;
    const PROVENANCE: Provenance = super::PROVENANCE;
    const NAME: &'static str = "HydraulicPowerUnit";
    const DESCRIPTION: &'static str =
        "Hydraulic power unit: constant-flow pump, relief valve, gas accumulator and supply line";
    const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment {
        start_time: 0.0,
        stop_time: 0.3,
        tolerance: DEFAULT_RTOL,
        step_size: 1e-4,
    };

    fn variables() -> &'static [Variable<Self>] {
        &VARIABLES
    }

    fn documentation() -> Documentation {
        Documentation {
            body_html: include_str!("hydraulic_power_unit.html"),
            references: &["H. E. Merritt, Hydraulic Control Systems, Wiley, 1967."],
        }
    }

    /// Every parameter's range is declared (and so enforced at
    /// fmi2SetReal); no rule ties parameters together: a precharge above
    /// the relief pressure, say, only leaves the accumulator empty.
    fn validate(&self) -> Result<(), ModelError> {
        Ok(())
    }

    fn initialize(&mut self) -> Result<(), ModelError> {
        self.s = self.p.initial_state();
        self.steps_since_exact = 0;
        Ok(())
    }

    fn set_tolerance(&mut self, relative: f64) {
        self.rtol = solver::master_rtol(relative);
    }

    fn do_step(&mut self, _time: f64, step: f64) -> Result<(), ModelError> {
        let rtol = if self.rtol > 0.0 {
            self.rtol
        } else {
            DEFAULT_RTOL
        };
        // The series' rounding is re-anchored on the power function every
        // EXACT_EVERY steps (each step adds about 1e-16 of V_gas).
        let exact = self.steps_since_exact == 0;
        self.p
            .advance(self.u.supply_flow, &mut self.s, step, rtol, exact)
            .map_err(|e| ModelError::new(e.to_string()))?;
        self.steps_since_exact = (self.steps_since_exact + 1) % EXACT_EVERY;
        Ok(())
    }
}
