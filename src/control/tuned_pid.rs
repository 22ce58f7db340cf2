//! A PID with load motion compensation as the seed 000 controllers run it:
//! gains given or auto-tuned at initialisation (`pid_tuning`), one sample
//! per communication step, output saturated with anti-windup.

use serde::{Deserialize, Serialize};

use super::pid::{Pid, PidGains};
use super::pid_tuning::{tune_sampled, Criterion, Tuning};
use crate::analysis::sampled::SampledPlant;

/// The relative difference between a doStep's size and `sample_period`
/// that counts as the same period (a master's k h rounding).
pub const PERIOD_TOLERANCE: f64 = 1e-9;

/// The parameter a sampled controller's gains are designed for; a master
/// must step the controller at exactly this period.
pub const SAMPLE_PERIOD: &str = "sample_period";

/// The last tuning and the plant it was for. A master that sets inputs in
/// Initialization Mode makes the FMU initialise again (FMI 2.0 section
/// 4.2.4); the plant, from the parameters only, is then the same and the
/// tuning (tens of ms) is not repeated. A cache: not part of an FMU
/// state's bytes, and equal whatever it holds.
#[derive(Debug, Clone, Default)]
pub struct LastTuning(Option<(SampledPlant, Tuning)>);

impl PartialEq for LastTuning {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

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
    #[serde(skip)]
    pub last_tuning: LastTuning,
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
            let t = match &self.last_tuning.0 {
                Some((last, t)) if *last == sp => t.clone(),
                _ => {
                    let t = tune_sampled(sp.clone(), &Criterion::default())
                        .map_err(|e| format!("auto-tuning failed: {e}"))?;
                    self.last_tuning.0 = Some((sp, t.clone()));
                    t
                }
            };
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

    /// The step `h` a master asks for, if the gains were tuned for it:
    /// they were designed for `sample_period`, and at another period the
    /// sampled loop is another loop, with other margins or none, so a step
    /// of another size is refused rather than run.
    pub fn check_step(&self, h: f64) -> Result<(), String> {
        let period = self.sample_period;
        if (h - period).abs() <= PERIOD_TOLERANCE * period {
            return Ok(());
        }
        Err(format!(
            "communicationStepSize {h} s differs from sample_period {period} s, the period \
             the controller is designed for: set sample_period to the master's step ({h} s) \
             before initialisation"
        ))
    }

    /// One controller sample: error e, compensation feedforward, step h.
    pub fn update(&mut self, error: f64, compensation: f64, h: f64) -> f64 {
        self.pid.update(error, compensation, h)
    }
}
