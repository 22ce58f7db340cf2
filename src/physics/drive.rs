//! The motor, amplifier and harmonic drive of a robot-joint drive with the
//! effects a drive engineer sizes it by (docs/model-reference.md,
//! ElectricActuator: added effects): winding inductance, a voltage or PI
//! current amplifier with voltage and current limits, the catalogue's
//! three-region stiffness, Dahl hysteresis, input-side Stribeck friction
//! (the curve of [`super::friction`], shared with the hydraulic rod), a
//! load-dependent mesh efficiency, and two thermal nodes.
//!
//! The equations stop at the gear's output: [`rates`] takes the output
//! velocity w_l as an argument, so ElectricActuator adds its load inertia,
//! and a drive with a shaft port can take w_l from its input.
//!
//! With every effect off ([`Effects::is_off`]) the FMU integrates seed 000's
//! four equations of [`super::electric`] instead, so that the paper's
//! results stay bit for bit as they were.

use serde::{Deserialize, Serialize};

use super::electric::Parameters;
use super::friction::Stribeck;
use crate::solver::zoh;

/// Reference temperature of `resistance` [K] (25 degC).
pub const REFERENCE_TEMPERATURE: f64 = 298.15;

/// How the amplifier drives the winding.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum DriveMode {
    /// The `voltage` input, clamped to the supply (seed 000).
    #[default]
    Voltage,
    /// The `current_reference` input, through a PI current loop (L > 0)
    /// or as far as the supply voltage allows (L = 0).
    Current,
}

impl DriveMode {
    /// The FMI enumeration value.
    pub fn code(self) -> i32 {
        match self {
            DriveMode::Voltage => 1,
            DriveMode::Current => 2,
        }
    }

    pub fn from_code(code: i32) -> Option<Self> {
        match code {
            1 => Some(DriveMode::Voltage),
            2 => Some(DriveMode::Current),
            _ => None,
        }
    }
}

/// The effects beyond seed 000; `Effects::default()` turns each one off.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Effects {
    /// L [H]; 0 = algebraic current.
    pub winding_inductance: f64,
    pub drive_mode: DriveMode,
    /// f_c [Hz] of the PI current loop (current mode, L > 0).
    pub current_loop_bandwidth: f64,
    /// I_max [A]; 0 = none.
    pub current_limit: f64,
    /// T1 [N.m]; 0 = one linear region of stiffness K1.
    pub torque_t1: f64,
    /// T2 > T1 [N.m].
    pub torque_t2: f64,
    /// K2, K3 [N.m/rad], load side.
    pub stiffness_k2: f64,
    pub stiffness_k3: f64,
    /// theta_h [rad]: width of the hysteresis loop at zero torque; 0 = none.
    pub hysteresis_loss: f64,
    /// T_nl, T_st >= T_nl [N.m], motor side.
    pub no_load_running_torque: f64,
    pub no_load_starting_torque: f64,
    /// w_brk [rad/s], motor side.
    pub breakaway_velocity: f64,
    /// eta in (0, 1]; 1 = lossless mesh.
    pub gear_efficiency: f64,
    /// alpha [1/K]; 0 = resistance independent of the temperature.
    pub resistance_temperature_coefficient: f64,
}

impl Default for Effects {
    fn default() -> Self {
        Effects {
            winding_inductance: 0.0,
            drive_mode: DriveMode::Voltage,
            current_loop_bandwidth: 2000.0,
            current_limit: 0.0,
            torque_t1: 0.0,
            torque_t2: 0.0,
            stiffness_k2: 2.7e4,
            stiffness_k3: 2.7e4,
            hysteresis_loss: 0.0,
            no_load_running_torque: 0.0,
            no_load_starting_torque: 0.0,
            breakaway_velocity: 1.0,
            gear_efficiency: 1.0,
            resistance_temperature_coefficient: 0.0,
        }
    }
}

/// Two thermal nodes, winding and housing (the convention of Maxon's
/// datasheets): C_w T_w' = P - (T_w - T_h)/R_th1,
/// C_h T_h' = (T_w - T_h)/R_th1 - (T_h - T_amb)/R_th2, C = tau / R_th.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Thermal {
    pub thermal_resistance_winding_housing: f64,
    pub thermal_resistance_housing_ambient: f64,
    pub winding_thermal_time_constant: f64,
    pub housing_thermal_time_constant: f64,
    pub ambient_temperature: f64,
    pub max_winding_temperature: f64,
}

impl Default for Thermal {
    // 3.14 K/W is the datasheet's winding-housing resistance, not pi.
    #[allow(clippy::approx_constant)]
    fn default() -> Self {
        Thermal {
            thermal_resistance_winding_housing: 3.14,
            thermal_resistance_housing_ambient: 32.7,
            winding_thermal_time_constant: 98.0,
            housing_thermal_time_constant: 4680.0,
            ambient_temperature: REFERENCE_TEMPERATURE,
            max_winding_temperature: 428.15,
        }
    }
}

/// The thermal nodes' exact step with the copper loss and the ambient held.
pub type ThermalMap = zoh::StepMap<ThermalKey, 2, 2>;

/// What shapes the thermal map's A and B: R_th1, R_th2, tau_w, tau_h.
pub type ThermalKey = [f64; 4];

impl Thermal {
    /// A and B of x' = A x + B [P, T_amb], x = [T_w, T_h].
    pub fn step_map(&self, h: f64) -> ThermalMap {
        let (r1, r2) = (
            self.thermal_resistance_winding_housing,
            self.thermal_resistance_housing_ambient,
        );
        let c_w = self.winding_thermal_time_constant / r1;
        let c_h = self.housing_thermal_time_constant / r2;
        let a = nalgebra::Matrix2::new(
            -1.0 / (r1 * c_w),
            1.0 / (r1 * c_w),
            1.0 / (r1 * c_h),
            -(1.0 / r1 + 1.0 / r2) / c_h,
        );
        let b = nalgebra::Matrix2::new(1.0 / c_w, 0.0, 0.0, 1.0 / (r2 * c_h));
        ThermalMap::new::<4>(self.map_key(), h, &a, &b)
    }

    /// The key [`Self::step_map`] caches its map under: only the
    /// parameters that shape A and B (four numbers to compare each step).
    pub fn map_key(&self) -> ThermalKey {
        [
            self.thermal_resistance_winding_housing,
            self.thermal_resistance_housing_ambient,
            self.winding_thermal_time_constant,
            self.housing_thermal_time_constant,
        ]
    }
}

/// Inputs held over a step.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    pub voltage: f64,
    pub current_reference: f64,
}

/// State of the drive: torsion phi = theta_m/N - theta_l (load side),
/// motor velocity, current (L > 0), current-loop integrator (current mode,
/// L > 0), hysteresis torque T_d. ElectricActuator appends its load.
pub type DriveState = [f64; 5];
pub const TORSION: usize = 0;
pub const MOTOR_VELOCITY: usize = 1;
pub const CURRENT: usize = 2;
pub const INTEGRATOR: usize = 3;
pub const HYSTERESIS: usize = 4;

/// What the amplifier puts on the winding at one state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Electrical {
    /// V_a [V].
    pub voltage: f64,
    /// I [A].
    pub current: f64,
    /// L I' [V] (0 with L = 0).
    pub inductive_voltage: f64,
    /// Whether the current-loop integrator may integrate (anti-windup).
    pub integrate: bool,
}

/// The rates of [`DriveState`] and the torques of one evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rates {
    pub d: DriveState,
    /// T_tr = T_k(phi) + T_d, what the gear puts on its output.
    pub transmitted_torque: f64,
    pub electrical: Electrical,
    /// T_f [N.m], motor side.
    pub friction_torque: f64,
    /// The mesh loss c |T_tr| / N tanh(w_m / w_Coul) [N.m], motor side.
    pub mesh_loss: f64,
}

impl Effects {
    /// Every effect off: the paper's equations apply.
    pub fn is_off(&self) -> bool {
        self.winding_inductance == 0.0
            && self.drive_mode == DriveMode::Voltage
            && self.current_limit == 0.0
            && self.torque_t1 == 0.0
            && self.hysteresis_loss == 0.0
            && self.no_load_running_torque == 0.0
            && self.no_load_starting_torque == 0.0
            && self.gear_efficiency == 1.0
            && self.resistance_temperature_coefficient == 0.0
    }

    /// R(T_w) = R (1 + alpha (T_w - 298.15 K)); exactly R when alpha = 0.
    pub fn resistance_at(&self, r: f64, winding_temperature: f64) -> f64 {
        r * (1.0
            + self.resistance_temperature_coefficient
                * (winding_temperature - REFERENCE_TEMPERATURE))
    }

    /// Rules between the effect parameters (each one's own range is
    /// declared with its FMU variable): (name, value, why).
    pub fn validate(&self) -> Result<(), (&'static str, f64, &'static str)> {
        if self.torque_t1 > 0.0 && self.torque_t2 <= self.torque_t1 {
            return Err((
                "torque_t2",
                self.torque_t2,
                "must exceed torque_t1 when torque_t1 > 0 (the catalogue's T2 > T1)",
            ));
        }
        if self.no_load_starting_torque < self.no_load_running_torque {
            return Err((
                "no_load_starting_torque",
                self.no_load_starting_torque,
                "must be at least no_load_running_torque",
            ));
        }
        Ok(())
    }

    /// The friction curve at the motor: T_nl, T_st at w_brk.
    pub fn friction(&self) -> Stribeck {
        Stribeck {
            coulomb: self.no_load_running_torque,
            breakaway: self.no_load_starting_torque,
            breakaway_velocity: self.breakaway_velocity,
        }
    }

    fn has_friction(&self) -> bool {
        self.no_load_running_torque > 0.0 || self.no_load_starting_torque > 0.0
    }

    /// w_Coul = w_brk / 10, the velocity over which the mesh loss changes sign.
    fn coulomb_velocity(&self) -> f64 {
        0.1 * self.breakaway_velocity
    }

    /// Torsion at spring torque T (the catalogue's curve): T/K1 up to T1,
    /// T1/K1 + (T - T1)/K2 up to T2, then + (T - T2)/K3; odd in T.
    pub fn torsion(&self, k1: f64, torque: f64) -> f64 {
        let t = torque.abs();
        let (t1, t2) = (self.torque_t1, self.torque_t2);
        let phi = if t1 == 0.0 || t <= t1 {
            t / k1
        } else if t <= t2 {
            t1 / k1 + (t - t1) / self.stiffness_k2
        } else {
            t1 / k1 + (t2 - t1) / self.stiffness_k2 + (t - t2) / self.stiffness_k3
        };
        phi.copysign(torque)
    }

    /// Spring torque T_k(phi), the inverse of [`Self::torsion`].
    pub fn spring_torque(&self, k1: f64, phi: f64) -> f64 {
        let a = phi.abs();
        let (t1, t2) = (self.torque_t1, self.torque_t2);
        let phi1 = t1 / k1;
        let phi2 = phi1 + (t2 - t1) / self.stiffness_k2;
        let t = if t1 == 0.0 || a <= phi1 {
            k1 * a
        } else if a <= phi2 {
            t1 + self.stiffness_k2 * (a - phi1)
        } else {
            t2 + self.stiffness_k3 * (a - phi2)
        };
        t.copysign(phi)
    }

    /// Energy stored in the spring at torsion phi [J]: the integral of T_k.
    pub fn spring_energy(&self, k1: f64, phi: f64) -> f64 {
        let a = phi.abs();
        let (t1, t2) = (self.torque_t1, self.torque_t2);
        let phi1 = t1 / k1;
        let phi2 = phi1 + (t2 - t1) / self.stiffness_k2;
        if t1 == 0.0 || a <= phi1 {
            0.5 * k1 * a * a
        } else if a <= phi2 {
            0.5 * t1 * phi1 + t1 * (a - phi1) + 0.5 * self.stiffness_k2 * (a - phi1).powi(2)
        } else {
            0.5 * t1 * phi1
                + 0.5 * (t1 + t2) * (phi2 - phi1)
                + t2 * (a - phi2)
                + 0.5 * self.stiffness_k3 * (a - phi2).powi(2)
        }
    }

    /// T_h = K1 theta_h / 2, the torque at which the Dahl element saturates.
    pub fn hysteresis_torque_limit(&self, k1: f64) -> f64 {
        0.5 * k1 * self.hysteresis_loss
    }

    /// Current-loop gains (K_p [V/A], K_i [V/(A.s)]) for winding L, R:
    /// 2 pi f_c L and 2 pi f_c R, which cancel the winding's pole and leave
    /// I / I_ref = w_c / (s + w_c) with the rotor blocked.
    pub fn current_loop_gains(&self, resistance: f64) -> (f64, f64) {
        let w_c = 2.0 * std::f64::consts::PI * self.current_loop_bandwidth;
        (w_c * self.winding_inductance, w_c * resistance)
    }

    /// The amplifier and winding at motor velocity w_m, current state i
    /// (used when L > 0) and integrator x_i; `r` = R(T_w).
    pub fn electrical(
        &self,
        p: &Parameters,
        u: &Inputs,
        r: f64,
        w_m: f64,
        i: f64,
        x_i: f64,
    ) -> Electrical {
        let v_max = p.voltage_limit;
        let emf = p.back_emf_constant * w_m;
        let i_max = if self.current_limit > 0.0 {
            self.current_limit
        } else {
            f64::INFINITY
        };
        let l = self.winding_inductance;
        match (self.drive_mode, l > 0.0) {
            (DriveMode::Voltage, false) => {
                let v = u.voltage.clamp(-v_max, v_max);
                let current = ((v - emf) / r).clamp(-i_max, i_max);
                Electrical {
                    voltage: if current.abs() < i_max {
                        v
                    } else {
                        r * current + emf
                    },
                    current,
                    inductive_voltage: 0.0,
                    integrate: false,
                }
            }
            (DriveMode::Current, false) => {
                let want = u.current_reference.clamp(-i_max, i_max);
                let current = want.clamp((-v_max - emf) / r, (v_max - emf) / r);
                Electrical {
                    voltage: r * current + emf,
                    current,
                    inductive_voltage: 0.0,
                    integrate: false,
                }
            }
            (mode, true) => {
                let (v, integrate) = match mode {
                    DriveMode::Voltage => (u.voltage.clamp(-v_max, v_max), false),
                    DriveMode::Current => {
                        let (k_p, _) = self.current_loop_gains(r);
                        let e = u.current_reference.clamp(-i_max, i_max) - i;
                        let demand = k_p * e + x_i;
                        let v = demand.clamp(-v_max, v_max);
                        // Anti-windup: stop integrating while the output is
                        // saturated and the error would drive it further.
                        (v, v == demand || e * demand < 0.0)
                    }
                };
                let mut drop = v - r * i - emf;
                let mut voltage = v;
                // At the current limit the amplifier holds |I| there.
                if (i >= i_max && drop > 0.0) || (i <= -i_max && drop < 0.0) {
                    voltage = r * i + emf;
                    drop = 0.0;
                }
                Electrical {
                    voltage,
                    current: i,
                    inductive_voltage: drop,
                    integrate,
                }
            }
        }
    }

    /// Rates of the drive at state x with the gear's output turning at
    /// w_l, and the torques they come from; `r` = R(T_w).
    pub fn rates(&self, p: &Parameters, u: &Inputs, r: f64, x: &DriveState, w_l: f64) -> Rates {
        let [phi, w_m, i, x_i, t_d] = *x;
        let n = p.gear_ratio;
        let k1 = p.transmission_stiffness;
        let dphi = w_m / n - w_l;
        let dt_d = if self.hysteresis_loss > 0.0 {
            let t_h = self.hysteresis_torque_limit(k1);
            k1 * dphi * (1.0 - dphi.signum() * t_d / t_h)
        } else {
            0.0
        };
        let t_tr = self.spring_torque(k1, phi) + t_d;
        let el = self.electrical(p, u, r, w_m, i, x_i);
        let friction = if self.has_friction() {
            self.friction().force(w_m)
        } else {
            0.0
        };
        let mesh_loss = self.mesh_loss(t_tr, n, w_m);
        let dw_m = (p.torque_constant * el.current
            - p.motor_damping * w_m
            - friction
            - (t_tr / n + mesh_loss))
            / p.motor_inertia;
        let di = if self.winding_inductance > 0.0 {
            el.inductive_voltage / self.winding_inductance
        } else {
            0.0
        };
        let dx_i = if el.integrate {
            let (_, k_i) = self.current_loop_gains(r);
            k_i * (u.current_reference.clamp(-self.limit(), self.limit()) - i)
        } else {
            0.0
        };
        Rates {
            d: [dphi, dw_m, di, dx_i, dt_d],
            transmitted_torque: t_tr,
            electrical: el,
            friction_torque: friction,
            mesh_loss,
        }
    }

    fn limit(&self) -> f64 {
        if self.current_limit > 0.0 {
            self.current_limit
        } else {
            f64::INFINITY
        }
    }

    /// LossyGear's loss with one efficiency both ways: c |T_tr| / N
    /// tanh(w_m / w_Coul), c = 1/eta - 1 while the motor drives
    /// (T_tr w_m >= 0), 1 - eta while the load drives.
    pub fn mesh_loss(&self, t_tr: f64, n: f64, w_m: f64) -> f64 {
        if self.gear_efficiency == 1.0 {
            return 0.0;
        }
        let eta = self.gear_efficiency;
        let c = if t_tr * w_m >= 0.0 {
            1.0 / eta - 1.0
        } else {
            1.0 - eta
        };
        c * t_tr.abs() / n * (w_m / self.coulomb_velocity()).tanh()
    }

    /// The stiff diagonal entries of the drive's Jacobian (each only where
    /// negative): d(w_m')/dw_m (friction, mesh loss, back-emf with L = 0),
    /// d(I')/dI, d(T_d')/dT_d.
    pub fn stiff_diagonal(&self, p: &Parameters, r: f64, x: &DriveState, w_l: f64) -> DriveState {
        let [phi, w_m, _, _, t_d] = *x;
        let n = p.gear_ratio;
        let k1 = p.transmission_stiffness;
        let mut damping = p.motor_damping;
        if self.has_friction() {
            damping += self.friction().slope(w_m);
        }
        if self.gear_efficiency < 1.0 {
            let t_tr = self.spring_torque(k1, phi) + t_d;
            let eta = self.gear_efficiency;
            let c = if t_tr * w_m >= 0.0 {
                1.0 / eta - 1.0
            } else {
                1.0 - eta
            };
            let w_c = self.coulomb_velocity();
            let th = (w_m / w_c).tanh();
            damping += c * t_tr.abs() / n * (1.0 - th * th) / w_c;
        }
        let l = self.winding_inductance;
        let mut d_i = 0.0;
        if l > 0.0 {
            d_i = -r / l;
            if self.drive_mode == DriveMode::Current {
                d_i -= self.current_loop_gains(r).0 / l;
            }
        } else if self.drive_mode == DriveMode::Voltage {
            damping += p.torque_constant * p.back_emf_constant / r;
        }
        let d_t_d = if self.hysteresis_loss > 0.0 {
            -k1 * (w_m / n - w_l).abs() / self.hysteresis_torque_limit(k1)
        } else {
            0.0
        };
        [0.0, -damping / p.motor_inertia, d_i, 0.0, d_t_d].map(|d: f64| d.min(0.0))
    }

    /// Keep the state physical after each integrator step: |I| <= I_max,
    /// |T_d| <= T_h.
    pub fn project(&self, p: &Parameters, x: &mut DriveState) {
        if self.current_limit > 0.0 {
            x[CURRENT] = x[CURRENT].clamp(-self.current_limit, self.current_limit);
        }
        if self.hysteresis_loss > 0.0 {
            let t_h = self.hysteresis_torque_limit(p.transmission_stiffness);
            x[HYSTERESIS] = x[HYSTERESIS].clamp(-t_h, t_h);
        }
    }
}
