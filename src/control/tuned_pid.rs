//! A PID with load motion compensation as the seed 000 controllers run it:
//! gains given or auto-tuned at initialisation (`pid_tuning`), one sample
//! per communication step, output saturated with anti-windup.

use serde::{Deserialize, Serialize};

use super::pid::{Pid, PidGains};
use super::pid_tuning::{tune_sampled, Criterion};
use crate::analysis::sampled::SampledPlant;

/// Settings a user gives and what the tuning chose.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct TunedPid {
    pub auto_tune: bool,
    /// Gains used when `auto_tune` is off.
    pub manual: PidGains,
    /// c: 1 = nominal compensation, 0 = off.
    pub compensation_gain: f64,
    /// The controller period the gains are tuned for [s].
    pub sample_period: f64,
    /// Gains in use, and the tuned loop's linear figures.
    pub gains: PidGains,
    pub phase_margin_deg: f64,
    pub gain_margin: f64,
    pub gain_reduction_margin: f64,
    pub crossover: f64,
    pub settling_time: f64,
    pub pid: Pid,
}

impl TunedPid {
    /// Choose the gains (tuning on `plant` when auto_tune) and reset the PID.
    pub fn initialize(
        &mut self,
        limits: (f64, f64),
        plant: impl FnOnce() -> Option<SampledPlant>,
    ) -> Result<(), String> {
        if self.auto_tune {
            let sp = plant().ok_or("the controller's plant model cannot be linearised")?;
            let t = tune_sampled(sp, &Criterion::default())
                .map_err(|e| format!("auto-tuning failed: {e}"))?;
            self.gains = t.gains;
            self.phase_margin_deg = t.margins.phase_margin_deg;
            self.gain_margin = t.margins.gain_margin;
            self.gain_reduction_margin = t.margins.gain_reduction_margin;
            self.crossover = t.margins.gain_crossover;
            self.settling_time = t.settling_time;
        } else {
            self.gains = self.manual;
            self.phase_margin_deg = f64::NAN;
            self.gain_margin = f64::NAN;
            self.gain_reduction_margin = f64::NAN;
            self.crossover = f64::NAN;
            self.settling_time = f64::NAN;
        }
        self.pid = Pid::new(self.gains, limits);
        Ok(())
    }

    /// One controller sample: error e, compensation feedforward, step h.
    pub fn update(&mut self, error: f64, compensation: f64, h: f64) -> f64 {
        self.pid.update(error, compensation, h)
    }
}
