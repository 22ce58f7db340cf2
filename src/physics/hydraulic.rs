//! Valve-controlled asymmetric hydraulic cylinder driving a mass (HyQ HFE).
//!
//! Seed 000 (Boaventura et al., "On the role of load motion compensation in
//! high-performance force control") eqs. H(3), H(12)-H(14), and
//! docs/model-reference.md, section HydraulicActuator. Symbols follow the paper:
//!
//! * spool, 2nd order:    x_s'' = w_v^2 (u - x_s) - 2 D_v w_v x_s',  |x_s| <= 1
//! * orifices:            Q = K_v x_s sqrt(dp),  K_v = Q_n / sqrt(dp_n)
//!   (x_s >= 0: P -> A and B -> T; x_s < 0: P -> B and A -> T)
//! * chambers, H(3):      p_a' = beta/V_a (Q_a - A_a v),  p_b' = beta/V_b (-Q_b + A_b v)
//!   with V_a = V_0a + A_a x,  V_b = V_0b + A_b (L - x),  Q_b = flow out of B
//! * load cell force:     F = A_a p_a - A_b p_b
//! * load:                M v' = F - B v - K_l (x - x_0) + F_ext + F_stop
//! * stiffness, H(12,14): K_th A_e = beta A_a^2 (1/V_a + alpha^2/V_b)

use serde::{Deserialize, Serialize};

/// Pressure below which the oil cavitates: -1 bar gauge.
pub const CAVITATION_PRESSURE: f64 = -1e5;
/// Pressure drop below which the orifice law is smoothed: sqrt(dp) has an
/// infinite slope at 0, which no integrator can follow. Above ~10 bar the
/// regularised flow differs from sqrt(dp) by less than 0.01 %.
pub const FLOW_REGULARISATION_DP: f64 = 1e5;
/// End-stop contact stiffness [N/m]: keeps the full supply force within
/// 0.03 mm of the stop; impacts add at most a few tenths of a millimetre.
pub const STOP_STIFFNESS: f64 = 1e8;
/// Damping ratio of the end-stop contact (so impacts do not ring).
pub const STOP_DAMPING_RATIO: f64 = 0.7;

/// Parameters, SI units; names as in docs/model-reference.md.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Parameters {
    pub piston_diameter: f64,
    pub rod_diameter: f64,
    pub stroke: f64,
    pub dead_volume_a: f64,
    pub dead_volume_b: f64,
    pub bulk_modulus: f64,
    pub supply_pressure: f64,
    pub tank_pressure: f64,
    pub nominal_flow: f64,
    pub nominal_pressure_drop: f64,
    pub valve_natural_frequency: f64,
    pub valve_damping: f64,
    pub load_mass: f64,
    pub load_damping: f64,
    pub load_stiffness: f64,
    pub position_start: f64,
    pub pressure_b_start: f64,
}

/// Inputs held over a communication step.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    /// Valve command u, clamped to [-1, 1].
    pub valve_command: f64,
    pub external_force: f64,
}

/// State vector: spool position and velocity, chamber pressures, load position and velocity.
pub type State = [f64; 6];
pub const SPOOL: usize = 0;
pub const SPOOL_VELOCITY: usize = 1;
pub const PRESSURE_A: usize = 2;
pub const PRESSURE_B: usize = 3;
pub const POSITION: usize = 4;
pub const VELOCITY: usize = 5;

impl Parameters {
    /// Piston area A_a = A_p.
    pub fn area_a(&self) -> f64 {
        std::f64::consts::PI * self.piston_diameter.powi(2) / 4.0
    }

    /// Annulus area A_b.
    pub fn area_b(&self) -> f64 {
        std::f64::consts::PI * (self.piston_diameter.powi(2) - self.rod_diameter.powi(2)) / 4.0
    }

    /// Area ratio alpha = A_b / A_a.
    pub fn alpha(&self) -> f64 {
        self.area_b() / self.area_a()
    }

    /// Orifice coefficient K_v = Q_n / sqrt(dp_n).
    pub fn flow_coefficient(&self) -> f64 {
        self.nominal_flow / self.nominal_pressure_drop.sqrt()
    }

    /// Chamber volumes (V_a, V_b) at piston position x.
    pub fn volumes(&self, x: f64) -> (f64, f64) {
        (
            self.dead_volume_a + self.area_a() * x,
            self.dead_volume_b + self.area_b() * (self.stroke - x),
        )
    }

    /// Hydraulic stiffness K_th A_e [N/m] at position x, H(12) times H(14).
    pub fn hydraulic_stiffness(&self, x: f64) -> f64 {
        let (va, vb) = self.volumes(x);
        let alpha = self.alpha();
        self.bulk_modulus * self.area_a().powi(2) * (1.0 / va + alpha * alpha / vb)
    }

    /// Chamber A start pressure that makes F(0) = 0: alpha * p_b0.
    pub fn pressure_a_start(&self) -> f64 {
        self.alpha() * self.pressure_b_start
    }

    pub fn initial_state(&self) -> State {
        [
            0.0,
            0.0,
            self.pressure_a_start(),
            self.pressure_b_start,
            self.position_start,
            0.0,
        ]
    }

    /// Load-cell force F = A_a p_a - A_b p_b.
    pub fn force(&self, s: &State) -> f64 {
        self.area_a() * s[PRESSURE_A] - self.area_b() * s[PRESSURE_B]
    }

    /// Valve flows (Q_a into chamber A, Q_b out of chamber B) for spool x_s.
    pub fn valve_flows(&self, x_s: f64, p_a: f64, p_b: f64) -> (f64, f64) {
        let k = self.flow_coefficient() * x_s;
        let (ps, pt) = (self.supply_pressure, self.tank_pressure);
        if x_s >= 0.0 {
            (k * signed_sqrt(ps - p_a), k * signed_sqrt(p_b - pt))
        } else {
            (k * signed_sqrt(p_a - pt), k * signed_sqrt(ps - p_b))
        }
    }

    /// Contact force of the end stops at x = 0 and x = L (pushes back only).
    pub fn stop_force(&self, x: f64, v: f64) -> f64 {
        let c = 2.0 * STOP_DAMPING_RATIO * (STOP_STIFFNESS * self.load_mass).sqrt();
        if x < 0.0 {
            (-STOP_STIFFNESS * x - c * v).max(0.0)
        } else if x > self.stroke {
            (-STOP_STIFFNESS * (x - self.stroke) - c * v).min(0.0)
        } else {
            0.0
        }
    }

    /// Right-hand side of the state equations.
    pub fn derivatives(&self, u: &Inputs, s: &State) -> State {
        let [x_s, v_s, p_a, p_b, x, v] = *s;
        let (wv, dv) = (self.valve_natural_frequency, self.valve_damping);
        let command = u.valve_command.clamp(-1.0, 1.0);

        // Spool with hard limits: it stops at |x_s| = 1.
        let mut dx_s = v_s;
        let mut dv_s = wv * wv * (command - x_s) - 2.0 * dv * wv * v_s;
        if (x_s >= 1.0 && v_s >= 0.0 && dv_s > 0.0) || (x_s <= -1.0 && v_s <= 0.0 && dv_s < 0.0) {
            dx_s = 0.0;
            dv_s = 0.0;
        }

        // Chambers, H(3).
        let (q_a, q_b) = self.valve_flows(x_s.clamp(-1.0, 1.0), p_a, p_b);
        let (va, vb) = self.volumes(x);
        let beta = self.bulk_modulus;
        let mut dp_a = beta / va * (q_a - self.area_a() * v);
        let mut dp_b = beta / vb * (-q_b + self.area_b() * v);
        // Cavitation: the pressure cannot fall below the vapour floor.
        if p_a <= CAVITATION_PRESSURE && dp_a < 0.0 {
            dp_a = 0.0;
        }
        if p_b <= CAVITATION_PRESSURE && dp_b < 0.0 {
            dp_b = 0.0;
        }

        // Load.
        let f = self.area_a() * p_a - self.area_b() * p_b;
        let spring = self.load_stiffness * (x - self.position_start);
        let dv = (f - self.load_damping * v - spring + u.external_force + self.stop_force(x, v))
            / self.load_mass;

        [dx_s, dv_s, dp_a, dp_b, v, dv]
    }

    /// Keep the state physical after each integrator step.
    pub fn project(&self, s: &mut State) {
        if s[SPOOL] > 1.0 {
            s[SPOOL] = 1.0;
            s[SPOOL_VELOCITY] = s[SPOOL_VELOCITY].min(0.0);
        } else if s[SPOOL] < -1.0 {
            s[SPOOL] = -1.0;
            s[SPOOL_VELOCITY] = s[SPOOL_VELOCITY].max(0.0);
        }
        s[PRESSURE_A] = s[PRESSURE_A].max(CAVITATION_PRESSURE);
        s[PRESSURE_B] = s[PRESSURE_B].max(CAVITATION_PRESSURE);
    }

    /// The rules between parameters, checked before initialisation. The
    /// range of each parameter on its own (diameters, volumes, ... > 0,
    /// dampings >= 0, tank pressure and start pressure >= -1 bar, start
    /// position >= 0) is declared with its FMU variable, where the runtime
    /// enforces it on every set (`models::plant_parameters`).
    pub fn validate(&self) -> Result<(), (&'static str, f64, &'static str)> {
        if self.rod_diameter >= self.piston_diameter {
            return Err((
                "rod_diameter",
                self.rod_diameter,
                "must be smaller than piston_diameter",
            ));
        }
        if self.supply_pressure <= self.tank_pressure {
            return Err((
                "supply_pressure",
                self.supply_pressure,
                "must exceed tank_pressure",
            ));
        }
        if self.position_start > self.stroke {
            return Err((
                "position_start",
                self.position_start,
                "must not exceed stroke (it lies within [0, stroke])",
            ));
        }
        // alpha < 1 whenever the rod is thinner than the piston: p_max = p_s.
        let p_max = self.supply_pressure / self.alpha().max(1.0);
        if self.pressure_b_start > p_max {
            return Err((
                "pressure_b_start",
                self.pressure_b_start,
                "must not exceed supply_pressure",
            ));
        }
        Ok(())
    }
}

/// sign(dp) sqrt(|dp|), smoothed below FLOW_REGULARISATION_DP:
/// dp / (dp^2 + dp0^2)^(1/4) is smooth, odd, has slope 1/sqrt(dp0) at 0 and
/// tends to sign(dp) sqrt(|dp|) for |dp| >> dp0.
pub fn signed_sqrt(dp: f64) -> f64 {
    let dp0 = FLOW_REGULARISATION_DP;
    dp / (dp * dp + dp0 * dp0).sqrt().sqrt()
}
