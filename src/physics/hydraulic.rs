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
//!
//! Effects beyond the paper ([`Effects`]), each off by default so that the
//! defaults compute exactly the equations above:
//!
//! * 4-edge valve with underlap x_u ([`valve`]): Q_A = Q_PA - Q_AT,
//!   Q_B = Q_PB - Q_BT (into the chambers); x_u = 0 is the valve above;
//! * cross-piston leakage Q_L = C_L (p_a - p_b), from A to B;
//! * relief valves to tank, Q_Ri = K_r max(0, p_i - p_t - p_cr) (p_cr = 0:
//!   none), referenced to the tank line they discharge into;
//! * make-up (anti-cavitation) check valves from tank into each chamber,
//!   Q_Mi = K_m max(0, p_t - p_i - p_m) (K_m = 0: none);
//! * spool velocity limit |x_s'| <= v_max (0: none), a valve with B-side
//!   edges r K_v (`flow_ratio_b` r), a double rod d_a: A_a = pi/4 (D^2 - d_a^2);
//! * entrained air eps ([`fluid`]): beta becomes beta_eff(P) of each chamber,
//!   p_a' = beta_eff(P_a)/V_a (Q_A - A_a v - Q_L - Q_RA),
//!   p_b' = beta_eff(P_b)/V_b (Q_B + A_b v + Q_L - Q_RB);
//!   with eps > 0 no cavitation floor is needed (nor used), with eps = 0 it
//!   stays, as a cavity ([`Parameters::cavity_volumes`]): no oil is created;
//! * rod friction F_fr ([`friction`]) with seal friction growing with the
//!   chamber pressures, M v' = F - F_fr - B v - K_l (x - x_0) + F_ext + F_stop;
//! * end-stop stiffness k_s and damping ratio zeta_s as parameters;
//! * hydraulic ports: p_s and p_t are the actuator's inputs, Q_P = Q_PA + Q_PB,
//!   Q_T = Q_AT + Q_BT + Q_RA + Q_RB - Q_MA - Q_MB, hydraulic power p_s Q_P - p_t Q_T;
//! * equilibrium start: p_a(0) with A_a p_a - A_b p_b + F_ext(0) = 0.

use serde::{Deserialize, Serialize};

use super::fluid::Mixture;
pub use super::fluid::ATMOSPHERIC_PRESSURE;
use super::friction::{LuGre, Stribeck};
use super::valve::{self, EdgeCoefficients};
pub use super::valve::{signed_sqrt, EdgeFlows, FLOW_REGULARISATION_DP};

/// Pressure below which pure oil cavitates: -1 bar gauge (the floor of
/// seed 000's model, used when there is no entrained air).
pub const CAVITATION_PRESSURE: f64 = -1e5;

/// The pressure of a pure-oil chamber whose state is xi, and its cavity.
///
/// Pure oil cannot be drawn below the floor p_v; a chamber there holds p_v
/// and opens a cavity V_cav >= 0 with V_cav' = V' - Q, closed again only
/// once refilled. The chamber's state xi carries both: p = max(xi, p_v)
/// and V_cav = max(p_v - xi, 0) V / beta, and xi obeys
/// xi' = beta/V (Q - V') + max(p_v - xi, 0) V'/V, which gives
/// V_cav' = V' - Q exactly below the floor and is continuous across it.
/// Above the floor xi is p and its equation H(3)'s, unchanged.
#[inline]
pub fn floored(xi: f64) -> f64 {
    xi.max(CAVITATION_PRESSURE)
}

/// Smallest chamber volume, as a fraction of the chamber's dead volume.
pub const MINIMUM_VOLUME_FRACTION: f64 = 1e-3;

/// Parameters of seed 000's cylinder, SI units; names as in
/// docs/model-reference.md. A controller's model of the plant is this
/// struct too; there `supply_pressure` and `tank_pressure` are parameters,
/// in HydraulicActuator they are inputs (held over a step like the others).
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
    /// d_a [m]: a second rod through chamber A (double-rod cylinder);
    /// 0 = single rod. A plant parameter only: a controller's model of the
    /// plant keeps the single rod.
    #[serde(default)]
    pub rod_diameter_a: f64,
}

/// Default relief flow gain K_r [m3/(s.Pa)]: 10 bar override at 20 l/min,
/// a datasheet's rated flow over its pressure override.
pub const RELIEF_FLOW_GAIN: f64 = 3.3e-10;

/// Default cracking pressure p_m of the make-up check valves [Pa].
pub const MAKEUP_CRACKING_PRESSURE: f64 = 0.3e5;

/// The rod friction law.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum FrictionModel {
    /// The smooth Stribeck curve of F_C, F_brk, v_brk ([`Stribeck`]).
    #[default]
    Smooth,
    /// LuGre, with a bristle state ([`LuGre`]): sticks below breakaway.
    LuGre,
}

/// Default LuGre bristle stiffness sigma_0 [N/m].
pub const BRISTLE_STIFFNESS: f64 = 1e7;
/// Default LuGre bristle damping sigma_1 [N.s/m]: critical,
/// 2 sqrt(sigma_0 M), for the default 50 kg.
pub const BRISTLE_DAMPING: f64 = 4.5e4;

/// The effects beyond seed 000. `Effects::default()` turns every one off.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Effects {
    /// x_u, normalised like the spool: > 0 underlap, < 0 overlap.
    pub valve_underlap: f64,
    /// C_L [m3/(s.Pa)].
    pub piston_leakage: f64,
    /// p_cr [Pa]; 0 = no relief valves.
    pub relief_pressure: f64,
    /// K_r [m3/(s.Pa)].
    pub relief_flow_gain: f64,
    /// eps, free air per volume of mixture at atmospheric pressure.
    pub air_fraction: f64,
    /// F_C [N].
    pub coulomb_friction: f64,
    /// F_brk >= F_C [N].
    pub breakaway_friction: f64,
    /// v_brk [m/s].
    pub breakaway_velocity: f64,
    /// f_p [N/Pa]: seal friction per unit of chamber pressure.
    pub friction_pressure_coefficient: f64,
    /// K_m [m3/(s.Pa)] of the make-up check valves tank -> chamber; 0 = none.
    pub makeup_flow_gain: f64,
    /// p_m [Pa], the make-up valves' cracking pressure.
    pub makeup_cracking_pressure: f64,
    /// v_max [1/s]: |x_s'| <= v_max; 0 = no limit.
    pub spool_velocity_limit: f64,
    /// r: the B-side edges' orifice coefficient is r K_v (1 = symmetric).
    pub flow_ratio_b: f64,
    /// Smooth Stribeck curve or LuGre.
    pub friction_model: FrictionModel,
    /// LuGre sigma_0 [N/m].
    pub bristle_stiffness: f64,
    /// LuGre sigma_1 [N.s/m].
    pub bristle_damping: f64,
    /// k_s [N/m].
    pub end_stop_stiffness: f64,
    /// zeta_s: c_s = 2 zeta_s sqrt(k_s M).
    pub end_stop_damping_ratio: f64,
    /// Start with the load at rest under F_ext(0) instead of F(0) = 0.
    pub start_in_equilibrium: bool,
}

impl Default for Effects {
    fn default() -> Self {
        Effects {
            valve_underlap: 0.0,
            piston_leakage: 0.0,
            relief_pressure: 0.0,
            relief_flow_gain: RELIEF_FLOW_GAIN,
            air_fraction: 0.0,
            coulomb_friction: 0.0,
            breakaway_friction: 0.0,
            breakaway_velocity: 1e-3,
            friction_pressure_coefficient: 0.0,
            makeup_flow_gain: 0.0,
            makeup_cracking_pressure: MAKEUP_CRACKING_PRESSURE,
            spool_velocity_limit: 0.0,
            flow_ratio_b: 1.0,
            friction_model: FrictionModel::Smooth,
            bristle_stiffness: BRISTLE_STIFFNESS,
            bristle_damping: BRISTLE_DAMPING,
            end_stop_stiffness: 1e8,
            end_stop_damping_ratio: 0.7,
            start_in_equilibrium: false,
        }
    }
}

impl Effects {
    /// True when any friction coefficient is set: the equations are then
    /// stiff near v = 0 (F_C / v_Coul acts as a large damper).
    pub fn has_friction(&self) -> bool {
        self.lugre()
            || self.coulomb_friction > 0.0
            || self.breakaway_friction > 0.0
            || self.friction_pressure_coefficient > 0.0
    }

    /// The oil of a chamber: beta and eps.
    pub fn mixture(&self, bulk_modulus: f64) -> Mixture {
        Mixture {
            bulk_modulus,
            air_fraction: self.air_fraction,
        }
    }

    /// The friction law at chamber pressures p_a, p_b: F_C' and F_brk' grow
    /// by f_p (max(p_a, 0) + max(p_b, 0)).
    pub fn friction_at(&self, p_a: f64, p_b: f64) -> Stribeck {
        let seal = self.friction_pressure_coefficient * (p_a.max(0.0) + p_b.max(0.0));
        Stribeck {
            coulomb: self.coulomb_friction + seal,
            breakaway: self.breakaway_friction + seal,
            breakaway_velocity: self.breakaway_velocity,
        }
    }

    /// Whether the friction is LuGre's (with its bristle state).
    pub fn lugre(&self) -> bool {
        self.friction_model == FrictionModel::LuGre
    }

    /// The LuGre law at chamber pressures p_a, p_b (seal friction as in
    /// [`Self::friction_at`]).
    pub fn lugre_at(&self, p_a: f64, p_b: f64) -> LuGre {
        let curve = self.friction_at(p_a, p_b);
        LuGre {
            coulomb: curve.coulomb,
            breakaway: curve.breakaway,
            breakaway_velocity: curve.breakaway_velocity,
            bristle_stiffness: self.bristle_stiffness,
            bristle_damping: self.bristle_damping,
        }
    }

    /// Rules between the effect parameters (each one's own range is declared
    /// with its FMU variable).
    pub fn validate(&self) -> Result<(), (&'static str, f64, &'static str)> {
        if self.breakaway_friction < self.coulomb_friction {
            return Err((
                "breakaway_friction",
                self.breakaway_friction,
                "must be at least coulomb_friction",
            ));
        }
        if self.lugre() && self.coulomb_friction <= 0.0 {
            return Err((
                "coulomb_friction",
                self.coulomb_friction,
                "must be positive with friction_model = lugre (z' = v - sigma_0 |v| z / g(v) \
                 divides by g >= coulomb_friction)",
            ));
        }
        Ok(())
    }
}

/// Inputs held over a communication step (HydraulicActuator's supply and
/// tank pressures, also held, are `Parameters::supply_pressure` and
/// `tank_pressure`).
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

/// With LuGre friction the bristle deflection z [m] rides along as a 7th
/// state (kept out of [`State`] so the default integration is unchanged).
pub type LuGreState = [f64; 7];
pub const BRISTLE: usize = 6;

/// (the 6 states, z) of a LuGre state.
#[inline]
pub fn split(s: &LuGreState) -> (State, f64) {
    (std::array::from_fn(|i| s[i]), s[BRISTLE])
}

/// A LuGre state from the 6 states and z.
#[inline]
pub fn join(s: &State, z: f64) -> LuGreState {
    std::array::from_fn(|i| if i < BRISTLE { s[i] } else { z })
}

/// Every flow at one state [m3/s].
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Flows {
    /// The four metering edges.
    pub valve: EdgeFlows,
    /// Q_L, across the piston from A to B.
    pub leakage: f64,
    /// Q_RA, Q_RB: relief valves, chamber to tank.
    pub relief_a: f64,
    pub relief_b: f64,
    /// Q_MA, Q_MB: make-up check valves, tank to chamber.
    pub makeup_a: f64,
    pub makeup_b: f64,
}

impl Flows {
    /// Q_P = Q_PA + Q_PB, drawn from the supply port.
    pub fn supply(&self) -> f64 {
        self.valve.pa + self.valve.pb
    }

    /// Q_T = Q_AT + Q_BT + Q_RA + Q_RB - Q_MA - Q_MB, returned to the tank port.
    pub fn tank(&self) -> f64 {
        self.valve.at + self.valve.bt + self.relief_a + self.relief_b
            - self.makeup_a
            - self.makeup_b
    }
}

impl Parameters {
    /// Piston area A_a = pi D^2 / 4, or pi (D^2 - d_a^2) / 4 with a rod in A.
    pub fn area_a(&self) -> f64 {
        if self.rod_diameter_a > 0.0 {
            std::f64::consts::PI * (self.piston_diameter.powi(2) - self.rod_diameter_a.powi(2))
                / 4.0
        } else {
            std::f64::consts::PI * self.piston_diameter.powi(2) / 4.0
        }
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

    /// Chamber volumes (V_a, V_b) at piston position x. Neither falls below
    /// MINIMUM_VOLUME_FRACTION of its dead volume, which only a soft end
    /// stop driven far beyond the stroke could reach (with the default stop
    /// the piston stays within 0.5 mm of the stroke, the dead volumes take
    /// 5 and 8 mm of travel).
    pub fn volumes(&self, x: f64) -> (f64, f64) {
        (
            (self.dead_volume_a + self.area_a() * x)
                .max(MINIMUM_VOLUME_FRACTION * self.dead_volume_a),
            (self.dead_volume_b + self.area_b() * (self.stroke - x))
                .max(MINIMUM_VOLUME_FRACTION * self.dead_volume_b),
        )
    }

    /// Rates of growth of the chamber volumes (V_a', V_b') at x moving at
    /// v: A_a v and -A_b v, 0 where a volume rests on its minimum.
    pub fn volume_rates(&self, x: f64, v: f64) -> (f64, f64) {
        let a_open =
            self.dead_volume_a + self.area_a() * x > MINIMUM_VOLUME_FRACTION * self.dead_volume_a;
        let b_open = self.dead_volume_b + self.area_b() * (self.stroke - x)
            > MINIMUM_VOLUME_FRACTION * self.dead_volume_b;
        (
            if a_open { self.area_a() * v } else { 0.0 },
            if b_open { -self.area_b() * v } else { 0.0 },
        )
    }

    /// Hydraulic stiffness K_th A_e [N/m] of pure oil at position x, H(12) times H(14).
    pub fn hydraulic_stiffness(&self, x: f64) -> f64 {
        let (va, vb) = self.volumes(x);
        let alpha = self.alpha();
        self.bulk_modulus * self.area_a().powi(2) * (1.0 / va + alpha * alpha / vb)
    }

    /// Hydraulic stiffness A_a^2 beta_eff(P_a)/V_a + A_b^2 beta_eff(P_b)/V_b
    /// at state s: H(12,14) with the effective bulk modulus of each chamber.
    /// A chamber with an open cavity adds nothing: moving the piston into it
    /// first refills the cavity, at constant pressure.
    pub fn stiffness(&self, e: &Effects, s: &State) -> f64 {
        if e.air_fraction == 0.0 {
            let (cav_a, cav_b) = (
                s[PRESSURE_A] < CAVITATION_PRESSURE,
                s[PRESSURE_B] < CAVITATION_PRESSURE,
            );
            if !cav_a && !cav_b {
                return self.hydraulic_stiffness(s[POSITION]);
            }
            let (va, vb) = self.volumes(s[POSITION]);
            let a = if cav_a {
                0.0
            } else {
                self.area_a().powi(2) / va
            };
            let b = if cav_b {
                0.0
            } else {
                self.area_b().powi(2) / vb
            };
            return self.bulk_modulus * (a + b);
        }
        let oil = e.mixture(self.bulk_modulus);
        let (va, vb) = self.volumes(s[POSITION]);
        self.area_a().powi(2) * oil.bulk_modulus_at(s[PRESSURE_A]) / va
            + self.area_b().powi(2) * oil.bulk_modulus_at(s[PRESSURE_B]) / vb
    }

    /// Chamber A start pressure that makes F(0) = 0: alpha * p_b0.
    pub fn pressure_a_start(&self) -> f64 {
        self.alpha() * self.pressure_b_start
    }

    /// Initial state: at rest, spool centred, x = position_start, p_b =
    /// pressure_b_start, and p_a = alpha p_b (F(0) = 0) or, with
    /// `start_in_equilibrium`, (A_b p_b - F_ext(0)) / A_a (load at rest).
    /// Err when that p_a is below the cavitation floor.
    pub fn initial_state(
        &self,
        e: &Effects,
        u: &Inputs,
    ) -> Result<State, (&'static str, f64, &'static str)> {
        let p_a = if e.start_in_equilibrium {
            (self.area_b() * self.pressure_b_start - u.external_force) / self.area_a()
        } else {
            self.pressure_a_start()
        };
        if p_a < CAVITATION_PRESSURE {
            return Err((
                "pressure_b_start",
                self.pressure_b_start,
                "is too low for start_in_equilibrium under this external_force: \
                 p_a(0) = (A_b pressure_b_start - external_force) / A_a would be below -1 bar",
            ));
        }
        Ok([
            0.0,
            0.0,
            p_a,
            self.pressure_b_start,
            self.position_start,
            0.0,
        ])
    }

    /// Chamber pressures (p_a, p_b) at state s: the states themselves, or
    /// for pure oil held at the floor while a cavity is open ([`floored`]).
    #[inline]
    pub fn pressures(&self, e: &Effects, s: &State) -> (f64, f64) {
        if e.air_fraction == 0.0 {
            (floored(s[PRESSURE_A]), floored(s[PRESSURE_B]))
        } else {
            (s[PRESSURE_A], s[PRESSURE_B])
        }
    }

    /// Cavity volumes (V_cav,a, V_cav,b) [m3] of pure oil at state s:
    /// max(p_v - xi, 0) V / beta ([`floored`]); 0 with entrained air.
    pub fn cavity_volumes(&self, e: &Effects, s: &State) -> (f64, f64) {
        if e.air_fraction != 0.0 {
            return (0.0, 0.0);
        }
        let (va, vb) = self.volumes(s[POSITION]);
        (
            (CAVITATION_PRESSURE - s[PRESSURE_A]).max(0.0) * va / self.bulk_modulus,
            (CAVITATION_PRESSURE - s[PRESSURE_B]).max(0.0) * vb / self.bulk_modulus,
        )
    }

    /// Load-cell force F = A_a p_a - A_b p_b.
    pub fn force(&self, e: &Effects, s: &State) -> f64 {
        let (p_a, p_b) = self.pressures(e, s);
        self.area_a() * p_a - self.area_b() * p_b
    }

    /// Seed 000's critically centred valve, as the controllers model it:
    /// (Q_a into A, Q_b out of B) for spool x_s.
    pub fn valve_flows(&self, x_s: f64, p_a: f64, p_b: f64) -> (f64, f64) {
        let q = self.edge_flows(&Effects::default(), x_s, p_a, p_b);
        (q.into_a(), -q.into_b())
    }

    /// Orifice coefficients of the A-side and B-side edges: K_v and r K_v.
    #[inline]
    fn edge_coefficients(&self, e: &Effects) -> EdgeCoefficients {
        let k_v = self.flow_coefficient();
        EdgeCoefficients {
            a: k_v,
            b: k_v * e.flow_ratio_b,
        }
    }

    /// The four valve edge flows for spool x_s (clamped to its travel).
    #[inline]
    pub fn edge_flows(&self, e: &Effects, x_s: f64, p_a: f64, p_b: f64) -> EdgeFlows {
        valve::edge_flows(
            self.edge_coefficients(e),
            e.valve_underlap,
            x_s.clamp(-1.0, 1.0),
            self.supply_pressure,
            self.tank_pressure,
            p_a,
            p_b,
        )
    }

    /// Relief flow Q_R = K_r max(0, p - p_t - p_cr) of a chamber at p (0 without relief valves).
    #[inline]
    fn relief_flow(&self, e: &Effects, p: f64) -> f64 {
        if e.relief_pressure > 0.0 {
            e.relief_flow_gain * (p - self.tank_pressure - e.relief_pressure).max(0.0)
        } else {
            0.0
        }
    }

    /// Make-up flow Q_M = K_m max(0, p_t - p - p_m) into a chamber at p.
    #[inline]
    fn makeup_flow(&self, e: &Effects, p: f64) -> f64 {
        if e.makeup_flow_gain > 0.0 {
            e.makeup_flow_gain * (self.tank_pressure - p - e.makeup_cracking_pressure).max(0.0)
        } else {
            0.0
        }
    }

    /// Every flow at state s.
    #[inline]
    pub fn flows(&self, e: &Effects, s: &State) -> Flows {
        let (p_a, p_b) = self.pressures(e, s);
        Flows {
            valve: self.edge_flows(e, s[SPOOL], p_a, p_b),
            leakage: e.piston_leakage * (p_a - p_b),
            relief_a: self.relief_flow(e, p_a),
            relief_b: self.relief_flow(e, p_b),
            makeup_a: self.makeup_flow(e, p_a),
            makeup_b: self.makeup_flow(e, p_b),
        }
    }

    /// Hydraulic power p_s Q_P - p_t Q_T [W] taken from the supply.
    pub fn hydraulic_power(&self, e: &Effects, s: &State) -> f64 {
        let q = self.flows(e, s);
        self.supply_pressure * q.supply() - self.tank_pressure * q.tank()
    }

    /// Friction force F_fr on the rod [N] (0 without friction), LuGre's
    /// with bristle deflection z.
    pub fn friction_force(&self, e: &Effects, s: &State, z: f64) -> f64 {
        if !e.has_friction() {
            return 0.0;
        }
        let (p_a, p_b) = self.pressures(e, s);
        if e.lugre() {
            e.lugre_at(p_a, p_b).force(s[VELOCITY], z)
        } else {
            e.friction_at(p_a, p_b).force(s[VELOCITY])
        }
    }

    /// LuGre's bristle rate z' at state s (0 with the smooth curve).
    pub fn bristle_rate(&self, e: &Effects, s: &State, z: f64) -> f64 {
        if !e.lugre() {
            return 0.0;
        }
        let (p_a, p_b) = self.pressures(e, s);
        e.lugre_at(p_a, p_b).bristle_rate(s[VELOCITY], z)
    }

    /// End-stop damping c_s = 2 zeta_s sqrt(k_s M) of the load mass M.
    pub fn stop_damping(&self, e: &Effects) -> f64 {
        2.0 * e.end_stop_damping_ratio * (e.end_stop_stiffness * self.load_mass).sqrt()
    }

    /// Contact force of the end stops at x = 0 and x = L (pushes back
    /// only), with stop stiffness k_s and damping `damping` = c_s.
    pub fn stop_force(&self, e: &Effects, damping: f64, x: f64, v: f64) -> f64 {
        let k = e.end_stop_stiffness;
        if x < 0.0 {
            (-k * x - damping * v).max(0.0)
        } else if x > self.stroke {
            (-k * (x - self.stroke) - damping * v).min(0.0)
        } else {
            0.0
        }
    }

    /// The force the cylinder puts on its rod, F - F_fr + F_stop, with end
    /// stop damping c_s: HydraulicCylinder's output, HydraulicActuator's
    /// drive of the load.
    pub fn rod_force(&self, e: &Effects, stop_damping: f64, s: &State, z: f64) -> f64 {
        let (x, v) = (s[POSITION], s[VELOCITY]);
        self.force(e, s) - self.friction_force(e, s, z) + self.stop_force(e, stop_damping, x, v)
    }

    /// Spool rates (x_s', v_s'): x_s'' = w_v^2 (u - x_s) - 2 D_v w_v x_s',
    /// with |x_s'| <= v_max when a spool velocity limit is set (the
    /// velocity state then rests on the limit while the drive pushes on).
    #[inline]
    fn spool_rates(&self, e: &Effects, command: f64, x_s: f64, v_s: f64) -> (f64, f64) {
        let (wv, dv) = (self.valve_natural_frequency, self.valve_damping);
        let accel = wv * wv * (command - x_s) - 2.0 * dv * wv * v_s;
        let limit = e.spool_velocity_limit;
        if limit > 0.0 {
            let held = (v_s >= limit && accel > 0.0) || (v_s <= -limit && accel < 0.0);
            (v_s.clamp(-limit, limit), if held { 0.0 } else { accel })
        } else {
            (v_s, accel)
        }
    }

    /// Rates of the valve and chamber states (spool position and velocity,
    /// p_a, p_b) for valve command u, with the rod at s[POSITION] moving at
    /// s[VELOCITY]. The same equations for HydraulicActuator, whose load
    /// moves the rod, and HydraulicCylinder, whose rod port is an input.
    pub fn valve_and_chamber_rates(&self, e: &Effects, valve_command: f64, s: &State) -> [f64; 4] {
        let [x_s, v_s, xi_a, xi_b, x, v] = *s;
        let command = valve_command.clamp(-1.0, 1.0);

        // Spool. With |u| <= 1 the spring pulls it back from its limits by
        // itself; an overshoot beyond |x_s| = 1 is cut by `project`.
        let (dx_s, dv_s) = self.spool_rates(e, command, x_s, v_s);

        // Chambers, H(3), with leakage, relief and make-up valves and
        // entrained air.
        let q = self.flows(e, s);
        let (p_a, p_b) = self.pressures(e, s);
        let (va, vb) = self.volumes(x);
        let oil = e.mixture(self.bulk_modulus);
        let mut dp_a = oil.bulk_modulus_at(p_a) / va
            * (q.valve.into_a() - self.area_a() * v - q.leakage - q.relief_a + q.makeup_a);
        let mut dp_b = oil.bulk_modulus_at(p_b) / vb
            * (q.valve.into_b() + self.area_b() * v + q.leakage - q.relief_b + q.makeup_b);
        // Pure oil below the floor: the state carries the cavity (`floored`).
        if e.air_fraction == 0.0 && (xi_a < CAVITATION_PRESSURE || xi_b < CAVITATION_PRESSURE) {
            let (grow_a, grow_b) = self.volume_rates(x, v);
            dp_a += (CAVITATION_PRESSURE - xi_a).max(0.0) * grow_a / va;
            dp_b += (CAVITATION_PRESSURE - xi_b).max(0.0) * grow_b / vb;
        }
        [dx_s, dv_s, dp_a, dp_b]
    }

    /// Right-hand side of HydraulicActuator's state equations: the valve
    /// and chambers, and the load M v' = F_rod - B v - K_l (x - x_0) + F_ext
    /// with F_rod = [`Self::rod_force`].
    pub fn derivatives(&self, e: &Effects, u: &Inputs, s: &State) -> State {
        self.derivatives_with_friction(e, u, s, self.friction_force(e, s, 0.0))
    }

    /// [`Self::derivatives`] with LuGre's bristle deflection z as a 7th
    /// state: [.., z'].
    pub fn lugre_derivatives(&self, e: &Effects, u: &Inputs, s: &LuGreState) -> LuGreState {
        let (body, z) = split(s);
        let d = self.derivatives_with_friction(e, u, &body, self.friction_force(e, &body, z));
        join(&d, self.bristle_rate(e, &body, z))
    }

    /// Right-hand side with the friction force f_fr given.
    fn derivatives_with_friction(&self, e: &Effects, u: &Inputs, s: &State, f_fr: f64) -> State {
        let [dx_s, dv_s, dp_a, dp_b] = self.valve_and_chamber_rates(e, u.valve_command, s);
        let (x, v) = (s[POSITION], s[VELOCITY]);
        let spring = self.load_stiffness * (x - self.position_start);
        // F_rod = F - F_fr + F_stop, summed in this order so that the
        // defaults' trajectories stay bitwise those of seed 000's equations.
        let dv = (self.force(e, s) - f_fr - self.load_damping * v - spring
            + u.external_force
            + self.stop_force(e, self.stop_damping(e), x, v))
            / self.load_mass;
        [dx_s, dv_s, dp_a, dp_b, v, dv]
    }

    /// Right-hand side for a rod port (HydraulicCylinder): the valve and
    /// chambers, with the rod moving at the constant velocity s[VELOCITY]
    /// over the step, so x(t) = x_k + v_k (t - t_k) exactly.
    pub fn rod_port_derivatives(&self, e: &Effects, valve_command: f64, s: &State) -> State {
        let [dx_s, dv_s, dp_a, dp_b] = self.valve_and_chamber_rates(e, valve_command, s);
        [dx_s, dv_s, dp_a, dp_b, s[VELOCITY], 0.0]
    }

    /// [`Self::rod_port_derivatives`] with LuGre's bristles as a 7th state.
    pub fn lugre_rod_port_derivatives(
        &self,
        e: &Effects,
        valve_command: f64,
        s: &LuGreState,
    ) -> LuGreState {
        let (body, z) = split(s);
        let d = self.rod_port_derivatives(e, valve_command, &body);
        join(&d, self.bristle_rate(e, &body, z))
    }

    /// The rod port's stiff diagonal with LuGre's bristles: the chambers'
    /// and d(z')/dz (the rod's velocity is an input, v' = 0).
    pub fn lugre_rod_port_diagonal(&self, e: &Effects, s: &LuGreState) -> LuGreState {
        let (body, _) = split(s);
        let mut j = self.stiff_diagonal(e, &body);
        j[VELOCITY] = 0.0;
        let (p_a, p_b) = self.pressures(e, &body);
        let decay = e.lugre_at(p_a, p_b).bristle_decay(body[VELOCITY]);
        join(&j, decay.min(0.0))
    }

    /// [`Self::project`] on a LuGre state (z needs none).
    pub fn project_lugre(&self, e: &Effects, s: &mut LuGreState) {
        let (mut body, z) = split(s);
        self.project(e, &mut body);
        *s = join(&body, z);
    }

    /// [`Self::stiff_diagonal`] with LuGre's bristles: the bristle damping
    /// in d(v')/dv and d(z')/dz = -sigma_0 |v| / g(v).
    pub fn lugre_stiff_diagonal(&self, e: &Effects, s: &LuGreState) -> LuGreState {
        let (body, z) = split(s);
        let mut j = self.stiff_diagonal(e, &body);
        let (p_a, p_b) = self.pressures(e, &body);
        let law = e.lugre_at(p_a, p_b);
        let v = body[VELOCITY];
        j[VELOCITY] = (j[VELOCITY] - law.slope(v, z) / self.load_mass).min(0.0);
        join(&j, law.bristle_decay(v).min(0.0))
    }

    /// The stiff diagonal entries of the Jacobian, the Jacobian
    /// approximation of the Rosenbrock-W integrator: d(v')/dv (friction,
    /// viscous and end-stop damping) and d(p_i')/dp_i (valve edges, leakage,
    /// relief and make-up valves; a cavity's -V_i'/V_i), each only where
    /// negative, and 0 for the other states.
    pub fn stiff_diagonal(&self, e: &Effects, s: &State) -> State {
        let [x_s, _, _, _, x, v] = *s;
        let (p_a, p_b) = self.pressures(e, s);
        let mut damping = self.load_damping;
        if e.has_friction() && !e.lugre() {
            damping += e.friction_at(p_a, p_b).slope(v);
        }
        if x < 0.0 || x > self.stroke {
            damping += self.stop_damping(e);
        }
        let (g_a, g_b) = valve::port_conductances(
            self.edge_coefficients(e),
            e.valve_underlap,
            x_s.clamp(-1.0, 1.0),
            self.supply_pressure,
            self.tank_pressure,
            p_a,
            p_b,
        );
        let relief = |p: f64| {
            let open = e.relief_pressure > 0.0 && p > self.tank_pressure + e.relief_pressure;
            let relief = if open { e.relief_flow_gain } else { 0.0 };
            let makeup =
                e.makeup_flow_gain > 0.0 && p < self.tank_pressure - e.makeup_cracking_pressure;
            relief + if makeup { e.makeup_flow_gain } else { 0.0 }
        };
        let oil = e.mixture(self.bulk_modulus);
        let (va, vb) = self.volumes(x);
        let mut j = [0.0; 6];
        j[PRESSURE_A] = -oil.bulk_modulus_at(p_a) / va * (g_a + e.piston_leakage + relief(p_a));
        j[PRESSURE_B] = -oil.bulk_modulus_at(p_b) / vb * (g_b + e.piston_leakage + relief(p_b));
        if e.air_fraction == 0.0 {
            let (grow_a, grow_b) = self.volume_rates(x, v);
            if s[PRESSURE_A] < CAVITATION_PRESSURE {
                j[PRESSURE_A] = -grow_a / va;
            }
            if s[PRESSURE_B] < CAVITATION_PRESSURE {
                j[PRESSURE_B] = -grow_b / vb;
            }
        }
        j[VELOCITY] = -damping / self.load_mass;
        j.map(|d| d.min(0.0))
    }

    /// Keep the state physical after each integrator step: spool travel and
    /// velocity limit. (Pure oil's floor needs no projection: below it the
    /// chamber state is its cavity, [`floored`].)
    pub fn project(&self, e: &Effects, s: &mut State) {
        if s[SPOOL] > 1.0 {
            s[SPOOL] = 1.0;
            s[SPOOL_VELOCITY] = s[SPOOL_VELOCITY].min(0.0);
        } else if s[SPOOL] < -1.0 {
            s[SPOOL] = -1.0;
            s[SPOOL_VELOCITY] = s[SPOOL_VELOCITY].max(0.0);
        }
        let limit = e.spool_velocity_limit;
        if limit > 0.0 {
            s[SPOOL_VELOCITY] = s[SPOOL_VELOCITY].clamp(-limit, limit);
        }
    }

    /// Oil held by the chambers, ((V_a - V_cav,a) / v(P_a), (V_b - V_cav,b)
    /// / v(P_b)) [m3 at atmospheric pressure]: the quantity the pressure
    /// equations conserve.
    pub fn oil_content(&self, e: &Effects, s: &State) -> (f64, f64) {
        let oil = e.mixture(self.bulk_modulus);
        let (va, vb) = self.volumes(s[POSITION]);
        let (cav_a, cav_b) = self.cavity_volumes(e, s);
        let (p_a, p_b) = self.pressures(e, s);
        (
            (va - cav_a) / oil.specific_volume(p_a),
            (vb - cav_b) / oil.specific_volume(p_b),
        )
    }

    /// The rules between the cylinder's parameters, checked before
    /// initialisation. The range of each parameter on its own (diameters,
    /// volumes, ... > 0, dampings >= 0, tank pressure and start pressure at
    /// least -1 bar, start position >= 0) is declared with its FMU variable,
    /// where the runtime enforces it on every set (`models::plant_parameters`).
    pub fn validate_cylinder(&self) -> Result<(), (&'static str, f64, &'static str)> {
        if self.rod_diameter >= self.piston_diameter {
            return Err((
                "rod_diameter",
                self.rod_diameter,
                "must be smaller than piston_diameter",
            ));
        }
        if self.rod_diameter_a >= self.piston_diameter {
            return Err((
                "rod_diameter_a",
                self.rod_diameter_a,
                "must be smaller than piston_diameter (0 = single-rod cylinder)",
            ));
        }
        if self.position_start > self.stroke {
            return Err((
                "position_start",
                self.position_start,
                "must not exceed stroke (it lies within [0, stroke])",
            ));
        }
        Ok(())
    }

    /// `validate_cylinder` and the rules of a fixed supply (a controller's
    /// plant model, where supply and tank pressures are parameters): supply
    /// above tank, and pressure_b_start at most supply_pressure.
    pub fn validate(&self) -> Result<(), (&'static str, f64, &'static str)> {
        self.validate_cylinder()?;
        if self.supply_pressure <= self.tank_pressure {
            return Err((
                "supply_pressure",
                self.supply_pressure,
                "must exceed tank_pressure",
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
