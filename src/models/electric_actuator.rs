//! The ElectricActuator FMU: declaration of its variables and the
//! integration of `physics::electric` over one communication step.

use std::sync::LazyLock;

use serde::{Deserialize, Serialize};

use crate::fmi2::{
    DefaultExperiment, Documentation, Enumeration, FmuModel, ModelError, Provenance, Variable,
};
use crate::physics::drive::{self, DriveMode, Effects, Thermal, ThermalMap};
use crate::physics::electric::{self, Inputs, LoadedState, Parameters, State};
use crate::solver::{self, rosenbrock, StepControl, Tolerances};
use crate::units::*;
use crate::{real_out, real_var};

#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct ElectricActuator {
    pub p: Parameters,
    /// The effects beyond the paper (each off by default).
    pub e: Effects,
    /// The winding and housing thermal nodes' parameters.
    pub thermal: Thermal,
    pub u: Inputs,
    /// I_ref [A], read in current mode only.
    pub current_reference: f64,
    /// The paper's state, integrated while every effect is off.
    pub s: State,
    /// The state with effects, integrated while any is on.
    pub x: LoadedState,
    /// Winding and housing temperatures [K].
    pub temperatures: [f64; 2],
    pub solver: StepControl,
    /// Relative tolerance from fmi2SetupExperiment; 0 = the default.
    pub rtol: f64,
    /// Current at the last communication point, with the voltage held over
    /// the step that ended there. Stored rather than computed on get so that
    /// no output depends directly on an input (the model structure says so).
    pub current: f64,
    /// Every other output at the last communication point, for the same reason.
    pub out: Snapshot,
    /// max_winding_temperature was crossed (warned once per run).
    pub overheated: bool,
    /// Every effect is off: seed 000's equations. Set at initialisation
    /// (the effects are fixed parameters) so that a step need not test them.
    pub paper: bool,
    #[serde(skip)]
    warning: Option<String>,
    #[serde(skip)]
    thermal_map: Option<ThermalMap>,
}

/// The outputs at a communication point (inputs held over the step that ended there).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Snapshot {
    pub torque: f64,
    pub torsion: f64,
    pub angle: f64,
    pub angular_velocity: f64,
    pub motor_angle: f64,
    pub motor_velocity: f64,
    pub applied_voltage: f64,
    pub motor_torque: f64,
    pub friction_torque: f64,
    pub copper_loss: f64,
    pub electrical_power: f64,
    pub mechanical_power: f64,
}

/// Default relative tolerance, also the DefaultExperiment's.
pub const DEFAULT_RTOL: f64 = 1e-7;

/// Integrator settings: relative 1e-7, absolute per state component.
pub const TOLERANCES: Tolerances<4> = Tolerances {
    rtol: DEFAULT_RTOL,
    // torque [N.m], motor velocity [rad/s], load angle [rad], load velocity [rad/s]
    atol: [1e-6, 1e-6, 1e-10, 1e-8],
    max_step: 1e-3,
    max_steps: 2_000_000,
};

/// Tolerances of the state with effects: torsion [rad], motor velocity
/// [rad/s], current [A], current-loop integrator [V], hysteresis torque
/// [N.m], load angle [rad], load velocity [rad/s].
pub const EFFECT_TOLERANCES: Tolerances<7> = Tolerances {
    rtol: DEFAULT_RTOL,
    atol: [4e-11, 1e-6, 1e-6, 1e-6, 1e-6, 1e-10, 1e-8],
    max_step: 1e-3,
    max_steps: 2_000_000,
};

static DRIVE_MODE: Enumeration = Enumeration {
    name: "DriveMode",
    items: &[
        (
            "voltage",
            1,
            "The voltage input drives the winding, clamped to voltage_limit (seed 000)",
        ),
        (
            "current",
            2,
            "current_reference drives the winding through the current loop",
        ),
    ],
};

type E = ElectricActuator;

static VARIABLES: LazyLock<Vec<Variable<E>>> = LazyLock::new(|| {
    let mut v = vec![
    // Inputs
    real_var!(E, "voltage", 0, VOLT, u.voltage)
        .input(0.0)
        .describe("Motor voltage V (drive_mode voltage); clamped to [-voltage_limit, voltage_limit]; positive turns the load in the positive direction"),
    real_var!(E, "external_torque", 1, NEWTON_METRE, u.external_torque)
        .input(0.0)
        .describe("External torque on the load, positive in the positive direction"),
    real_var!(E, "current_reference", 2, AMPERE, current_reference)
        .input(0.0)
        .describe("Current reference I_ref of the amplifier (drive_mode current; ignored in voltage mode)"),
    // Outputs
    real_out!(E, "torque", 10, NEWTON_METRE, |m: &E| m.out.torque)
        .output()
        .describe("Torque transmitted to the load T_tr = T_k(phi) + T_d; without effects K_te (theta_m / N - theta_l), seed 000 H(17)"),
    real_out!(E, "angle", 11, RADIAN, |m: &E| m.out.angle)
        .output()
        .display("deg")
        .describe("Load (joint) angle theta_l; 0 at the start"),
    real_out!(E, "angular_velocity", 12, RADIAN_PER_SECOND, |m: &E| m.out.angular_velocity)
        .output()
        .display("deg/s")
        .describe("Load (joint) angular velocity theta_l'"),
    real_out!(E, "motor_angle", 13, RADIAN, |m: &E| m.out.motor_angle)
        .output()
        .display("deg")
        .describe("Rotor angle theta_m = N (theta_l + phi), before the gear; 0 at the start"),
    real_out!(E, "motor_velocity", 14, RADIAN_PER_SECOND, |m: &E| m.out.motor_velocity)
        .output()
        .display("deg/s")
        .describe("Rotor angular velocity theta_m', before the gear"),
    real_out!(E, "current", 15, AMPERE, |m: &E| m.current)
        .output()
        .describe("Motor current I; with L = 0 in voltage mode (V_a - K_w theta_m') / R(T_w), with the inputs held over the last step"),
    real_out!(E, "applied_voltage", 16, VOLT, |m: &E| m.out.applied_voltage)
        .output()
        .describe("Voltage V_a the amplifier puts on the winding (after its voltage and current limits)"),
    real_out!(E, "motor_torque", 17, NEWTON_METRE, |m: &E| m.out.motor_torque)
        .output()
        .display("N.cm")
        .describe("Electromagnetic torque K_i I, motor side"),
    real_out!(E, "friction_torque", 18, NEWTON_METRE, |m: &E| m.out.friction_torque)
        .output()
        .display("N.cm")
        .describe("Input-side friction T_f plus the mesh loss, motor side (viscous motor_damping not included)"),
    real_out!(E, "torsion", 19, RADIAN, |m: &E| m.out.torsion)
        .output()
        .display("arcmin")
        .describe("Harmonic-drive torsion phi = theta_m / N - theta_l, load side"),
    real_out!(E, "winding_temperature", 20, KELVIN, |m: &E| m.temperatures[0])
        .output()
        .display("degC")
        .describe("Winding temperature T_w (thermal node 1)"),
    real_out!(E, "housing_temperature", 21, KELVIN, |m: &E| m.temperatures[1])
        .output()
        .display("degC")
        .describe("Housing temperature (thermal node 2)"),
    real_out!(E, "copper_loss", 22, WATT, |m: &E| m.out.copper_loss)
        .output()
        .describe("Copper loss I^2 R(T_w)"),
    real_out!(E, "electrical_power", 23, WATT, |m: &E| m.out.electrical_power)
        .output()
        .describe("Electrical power into the winding V_a I"),
    real_out!(E, "mechanical_power", 24, WATT, |m: &E| m.out.mechanical_power)
        .output()
        .describe("Mechanical power delivered to the load T_tr theta_l'"),
    ];
    v.extend(crate::electric_parameters!(E, p));
    v.extend(effect_parameters());
    v.extend([
        // Calculated parameters
        real_out!(E, "stall_torque", 200, NEWTON_METRE, |m: &E| m
            .p
            .stall_torque())
        .calculated()
        .describe("Load torque with the motor stalled at voltage_limit, N K_i V_max / R"),
        real_out!(E, "resonance_frequency", 201, RADIAN_PER_SECOND, |m: &E| m
            .p
            .resonance_frequency())
        .calculated()
        .describe("Undamped transmission resonance sqrt(K_te (J_m N^2 + J_l) / (J_m N^2 J_l))"),
    ]);
    v
});

/// The parameters of the effects beyond seed 000, each off by default
/// (value references 120 and up).
// 3.14 K/W is the datasheet's winding-housing resistance, not pi.
#[allow(clippy::approx_constant)]
fn effect_parameters() -> Vec<Variable<E>> {
    vec![
        real_var!(E, "winding_inductance", 120, HENRY, e.winding_inductance)
            .parameter(0.0)
            .display("mH")
            .non_negative()
            .describe("Terminal inductance L: L I' = V_a - R(T_w) I - K_w theta_m'; 0 = algebraic current (seed 000)"),
        Variable::<E>::integer(
            "drive_mode",
            121,
            |m: &E| m.e.drive_mode.code(),
            Some(|m: &mut E, v: i32| m.e.drive_mode = DriveMode::from_code(v).unwrap_or_default()),
        )
        .parameter_int(DriveMode::Voltage.code())
        .enumeration(&DRIVE_MODE)
        .range_int(1, 2)
        .describe("Amplifier mode: voltage (the voltage input, seed 000) or current (current_reference through the current loop)"),
        real_var!(E, "current_loop_bandwidth", 122, HERTZ, e.current_loop_bandwidth)
            .parameter(2000.0)
            .positive()
            .describe("Current-loop bandwidth f_c (current mode, L > 0): K_p = 2 pi f_c L, K_i = 2 pi f_c R"),
        real_var!(E, "current_limit", 123, AMPERE, e.current_limit)
            .parameter(0.0)
            .non_negative()
            .describe("Amplifier peak current I_max: |I| <= I_max in both modes; 0 = none"),
        real_var!(E, "torque_t1", 124, NEWTON_METRE, e.torque_t1)
            .parameter(0.0)
            .non_negative()
            .describe("Harmonic-drive limit torque T1 of stiffness region 1 (K1 = transmission_stiffness); 0 = one linear region"),
        real_var!(E, "torque_t2", 125, NEWTON_METRE, e.torque_t2)
            .parameter(0.0)
            .non_negative()
            .describe("Harmonic-drive limit torque T2 > T1 of stiffness region 2"),
        real_var!(E, "stiffness_k2", 126, NEWTON_METRE_PER_RADIAN, e.stiffness_k2)
            .parameter(2.7e4)
            .positive()
            .describe("Torsional stiffness K2 between T1 and T2, load side"),
        real_var!(E, "stiffness_k3", 127, NEWTON_METRE_PER_RADIAN, e.stiffness_k3)
            .parameter(2.7e4)
            .positive()
            .describe("Torsional stiffness K3 beyond T2, load side"),
        real_var!(E, "hysteresis_loss", 128, RADIAN, e.hysteresis_loss)
            .parameter(0.0)
            .display("arcmin")
            .non_negative()
            .describe("Hysteresis loss theta_h: width at zero torque of the torque-torsion loop (Dahl element); 0 = none"),
        real_var!(E, "no_load_running_torque", 129, NEWTON_METRE, e.no_load_running_torque)
            .parameter(0.0)
            .display("N.cm")
            .non_negative()
            .describe("No-load running torque T_nl at the input (motor side): the Coulomb level of the friction"),
        real_var!(E, "no_load_starting_torque", 130, NEWTON_METRE, e.no_load_starting_torque)
            .parameter(0.0)
            .display("N.cm")
            .non_negative()
            .describe("No-load starting torque T_st >= T_nl at the input (motor side): the breakaway friction"),
        real_var!(E, "breakaway_velocity", 131, RADIAN_PER_SECOND, e.breakaway_velocity)
            .parameter(1.0)
            .positive()
            .describe("Motor velocity w_brk at which friction peaks at no_load_starting_torque"),
        real_var!(E, "gear_efficiency", 132, ONE, e.gear_efficiency)
            .parameter(1.0)
            .positive_at_most(1.0)
            .describe("Mesh efficiency eta in (0, 1], both ways (LossyGear): 1 = lossless"),
        real_var!(E, "thermal_resistance_winding_housing", 133, KELVIN_PER_WATT, thermal.thermal_resistance_winding_housing)
            .parameter(3.14)
            .positive()
            .describe("Thermal resistance R_th1 from winding to housing"),
        real_var!(E, "thermal_resistance_housing_ambient", 134, KELVIN_PER_WATT, thermal.thermal_resistance_housing_ambient)
            .parameter(32.7)
            .positive()
            .describe("Thermal resistance R_th2 from housing to ambient"),
        real_var!(E, "winding_thermal_time_constant", 135, SECOND, thermal.winding_thermal_time_constant)
            .parameter(98.0)
            .positive()
            .describe("Thermal time constant tau_w of the winding: C_w = tau_w / R_th1"),
        real_var!(E, "housing_thermal_time_constant", 136, SECOND, thermal.housing_thermal_time_constant)
            .parameter(4680.0)
            .positive()
            .describe("Thermal time constant tau_h of the housing: C_h = tau_h / R_th2"),
        real_var!(E, "ambient_temperature", 137, KELVIN, thermal.ambient_temperature)
            .parameter(298.15)
            .tunable()
            .display("degC")
            .positive()
            .describe("Ambient temperature; both thermal nodes start at it"),
        real_var!(E, "resistance_temperature_coefficient", 138, PER_KELVIN, e.resistance_temperature_coefficient)
            .parameter(0.0)
            .non_negative()
            .describe("alpha: R(T_w) = resistance (1 + alpha (T_w - 298.15 K)); copper 3.93e-3; 0 = fixed resistance"),
        real_var!(E, "max_winding_temperature", 139, KELVIN, thermal.max_winding_temperature)
            .parameter(428.15)
            .display("degC")
            .positive()
            .describe("Winding temperature limit: a warning is logged once when the winding crosses it"),
    ]
}

impl ElectricActuator {
    /// TOLERANCES scaled to the master's relative tolerance, if it gave one.
    fn tolerances(&self) -> Tolerances<4> {
        TOLERANCES.with_relative(self.rtol)
    }

    fn drive_inputs(&self) -> drive::Inputs {
        drive::Inputs {
            voltage: self.u.voltage,
            current_reference: self.current_reference,
        }
    }

    /// R(T_w) at the current winding temperature.
    fn resistance(&self) -> f64 {
        self.e
            .resistance_at(self.p.resistance, self.temperatures[0])
    }

    /// The outputs and the current at the present state and inputs.
    fn snapshot(&self) -> (f64, Snapshot) {
        if self.e.is_off() {
            self.paper_snapshot()
        } else {
            self.effects_snapshot()
        }
    }

    /// [`Self::snapshot`] with every effect off: seed 000's equations.
    fn paper_snapshot(&self) -> (f64, Snapshot) {
        let (p, s, u) = (&self.p, &self.s, &self.u);
        let i = p.current(u, s);
        let v_a = p.clamped_voltage(u);
        let torque = s[electric::TORQUE];
        let w_l = s[electric::VELOCITY];
        (
            i,
            Snapshot {
                torque,
                torsion: torque / p.transmission_stiffness,
                angle: s[electric::ANGLE],
                angular_velocity: w_l,
                motor_angle: p.motor_angle(s),
                motor_velocity: s[electric::MOTOR_VELOCITY],
                applied_voltage: v_a,
                motor_torque: p.torque_constant * i,
                friction_torque: 0.0,
                copper_loss: i * i * p.resistance,
                electrical_power: v_a * i,
                mechanical_power: torque * w_l,
            },
        )
    }

    /// [`Self::paper_snapshot`]'s copper loss alone (the step's start).
    fn paper_copper_loss(&self) -> f64 {
        let i = self.p.current(&self.u, &self.s);
        i * i * self.p.resistance
    }

    /// [`Self::snapshot`] with any effect on.
    fn effects_snapshot(&self) -> (f64, Snapshot) {
        let (p, x) = (&self.p, &self.x);
        let r = self.resistance();
        let w_l = x[electric::LOAD_VELOCITY];
        let q = self
            .e
            .rates(p, &self.drive_inputs(), r, &electric::drive_part(x), w_l);
        let i = q.electrical.current;
        (
            i,
            Snapshot {
                torque: q.transmitted_torque,
                torsion: x[drive::TORSION],
                angle: x[electric::LOAD_ANGLE],
                angular_velocity: w_l,
                motor_angle: p.gear_ratio * (x[electric::LOAD_ANGLE] + x[drive::TORSION]),
                motor_velocity: x[drive::MOTOR_VELOCITY],
                applied_voltage: q.electrical.voltage,
                motor_torque: p.torque_constant * i,
                friction_torque: q.friction_torque + q.mesh_loss,
                copper_loss: i * i * r,
                electrical_power: q.electrical.voltage * i,
                mechanical_power: q.transmitted_torque * w_l,
            },
        )
    }

    /// Advance the thermal nodes over `step` with the copper loss held at
    /// `power` (the mean of the step's start and end); warn once when the
    /// winding crosses max_winding_temperature.
    fn heat(&mut self, power: f64, step: f64) {
        let th = &self.thermal;
        let map = ThermalMap::cached(&mut self.thermal_map, &th.map_key(), step, || {
            th.step_map(step)
        });
        let t = map.advance(
            &nalgebra::Vector2::new(self.temperatures[0], self.temperatures[1]),
            &nalgebra::Vector2::new(power, th.ambient_temperature),
        );
        self.temperatures = [t[0], t[1]];
        if !self.overheated && t[0] > th.max_winding_temperature {
            self.overheated = true;
            self.warning = Some(format!(
                "winding_temperature {:.1} K ({:.1} degC) exceeds max_winding_temperature {:.1} K",
                t[0],
                t[0] - 273.15,
                th.max_winding_temperature
            ));
        }
    }
}

impl FmuModel for ElectricActuator {
    const GUID: &str = super::guids::ELECTRIC_ACTUATOR;
    const PROVENANCE: Provenance = super::PROVENANCE;
    const NAME: &'static str = "ElectricActuator";
    const DESCRIPTION: &'static str =
        "DC motor driving an inertial load through an elastic harmonic drive (HyQ HAA joint, seed 000), with current loop, amplifier limits, catalogue stiffness, hysteresis, friction, mesh efficiency and heating";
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
            body_html: include_str!("electric_actuator.html"),
            references: &[
                crate::models::hydraulic_actuator::SEED_000,
                "E. Hairer, S. P. Nørsett, G. Wanner, Solving Ordinary Differential Equations I, Springer, 1993 (Dormand–Prince 5(4)).",
                "J. Rang, L. Angermann, New Rosenbrock W-methods of order 3 for partial differential algebraic equations of index 1, BIT Numerical Mathematics 45, 2005 (ROS34PW2, used with the effects).",
                "P. R. Dahl, Solid friction damping of mechanical vibrations, AIAA Journal 14(12), 1976 (the hysteresis element).",
            ],
        }
    }

    /// Rules between parameters (each one's own range is declared with it
    /// and enforced on set): T2 > T1 when T1 > 0, T_st >= T_nl.
    fn validate(&self) -> Result<(), ModelError> {
        self.e
            .validate()
            .map_err(|(name, value, why)| ModelError::parameter(name, value, why))
    }

    fn initialize(&mut self) -> Result<(), ModelError> {
        self.s = self.p.initial_state();
        self.x = [0.0; 7];
        self.temperatures = [self.thermal.ambient_temperature; 2];
        self.overheated = false;
        self.paper = self.e.is_off();
        self.warning = None;
        self.solver = StepControl::default();
        (self.current, self.out) = self.snapshot();
        Ok(())
    }

    fn set_tolerance(&mut self, relative: f64) {
        self.rtol = solver::master_rtol(relative);
    }

    /// Without effects: Dormand–Prince 5(4) on seed 000's four equations.
    /// With any: ROS34PW2 with the stiff diagonal of the Jacobian (current
    /// loop, friction near zero speed, Dahl element), resistance R(T_w)
    /// held over the step. Then the thermal nodes, exactly over the step.
    fn do_step(&mut self, time: f64, step: f64) -> Result<(), ModelError> {
        let paper = self.paper;
        // Copper loss at the start of the step, with the new inputs.
        let p0 = if paper {
            self.paper_copper_loss()
        } else {
            self.effects_snapshot().1.copper_loss
        };
        if paper {
            let tol = self.tolerances();
            let (p, u) = (&self.p, &self.u);
            solver::integrate(
                |_, s| p.derivatives(u, s),
                |_| {},
                time,
                time + step,
                &mut self.s,
                &mut self.solver,
                &tol,
            )
            .map_err(|e| ModelError::new(e.to_string()))?;
        } else {
            let tol = EFFECT_TOLERANCES.with_relative(self.rtol);
            let (p, e, t_ext) = (&self.p, &self.e, self.u.external_torque);
            let du = self.drive_inputs();
            let r = self.resistance();
            rosenbrock::integrate(
                |x| p.loaded_derivatives(e, &du, t_ext, r, x),
                |x| p.loaded_stiff_diagonal(e, r, x),
                |x| {
                    let mut d = electric::drive_part(x);
                    e.project(p, &mut d);
                    x[..5].copy_from_slice(&d);
                },
                time,
                time + step,
                &mut self.x,
                &mut self.solver,
                &tol,
            )
            .map_err(|e| ModelError::new(e.to_string()))?;
        }
        (self.current, self.out) = if paper {
            self.paper_snapshot()
        } else {
            self.effects_snapshot()
        };
        let power = 0.5 * (p0 + self.out.copper_loss);
        self.heat(power, step);
        Ok(())
    }

    fn take_warning(&mut self) -> Option<String> {
        self.warning.take()
    }
}
