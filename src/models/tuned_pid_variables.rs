//! The variables of [`crate::control::tuned_pid::TunedPid`], declared once for both
//! seed 000 controllers.

/// The variables every tuned-PID controller declares: settings (value
/// references 300-306) and what was used (400-408), with the gains' units.
/// The settings' ranges are declared here and enforced on set: c in
/// [0, 10], manual gains >= 0, sample_period in [1 us, 0.1 s] (the
/// auto-tune's step analysis takes its 30 s horizon in samples of it).
/// `tuned_pid_variables!(Model, path.to.tuned_pid, KP_UNIT, KI_UNIT, KD_UNIT)`.
macro_rules! tuned_pid_variables {
    ($m:ty, $($t:ident).+, $kp:expr, $ki:expr, $kd:expr) => {
        [
            $crate::real_var!($m, "compensation_gain", 300, $crate::units::ONE, $($t).+ . compensation_gain)
                .parameter(1.0)
                .range(0.0, 10.0)
                .describe("Load motion compensation gain c: 1 = nominal, 0 = off, 0.8 = 20 % under-, 1.2 = 20 % over-compensated"),
            $crate::fmi2::Variable::<$m>::boolean(
                "auto_tune",
                301,
                |m: &$m| m.$($t).+ .auto_tune,
                Some(|m: &mut $m, v: bool| m.$($t).+ .auto_tune = v),
            )
            .parameter_bool(true)
            .describe("Tune the PID at initialisation: fastest non-oscillatory response with PM >= 60 deg on the controller's linearised plant"),
            $crate::real_var!($m, "proportional_gain", 302, $kp, $($t).+ .manual.kp)
                .parameter(0.0)
                .non_negative()
                .describe("K_p when auto_tune is off"),
            $crate::real_var!($m, "integral_gain", 303, $ki, $($t).+ .manual.ki)
                .parameter(0.0)
                .non_negative()
                .describe("K_i when auto_tune is off"),
            $crate::real_var!($m, "derivative_gain", 304, $kd, $($t).+ .manual.kd)
                .parameter(0.0)
                .non_negative()
                .describe("K_d when auto_tune is off"),
            $crate::real_var!($m, "derivative_filter_time", 305, $crate::units::SECOND, $($t).+ .manual.tf)
                .parameter(0.0)
                .non_negative()
                .describe("Time constant T_f of the derivative filter when auto_tune is off"),
            $crate::real_var!($m, "sample_period", 306, $crate::units::SECOND, $($t).+ .sample_period)
                .parameter(1e-4)
                .display("ms")
                .range(1e-6, 0.1)
                .describe("Controller period the gains are tuned for; a doStep of any other size is refused (fmi2Error), so set it to the master's communication step"),
            $crate::real_out!($m, "proportional_gain_used", 400, $kp, |m: &$m| m.$($t).+ .gains.kp)
                .calculated()
                .searched()
                .describe("K_p in use"),
            $crate::real_out!($m, "integral_gain_used", 401, $ki, |m: &$m| m.$($t).+ .gains.ki)
                .calculated()
                .searched()
                .describe("K_i in use"),
            $crate::real_out!($m, "derivative_gain_used", 402, $kd, |m: &$m| m.$($t).+ .gains.kd)
                .calculated()
                .searched()
                .describe("K_d in use"),
            $crate::real_out!($m, "derivative_filter_time_used", 403, $crate::units::SECOND, |m: &$m| m.$($t).+ .gains.tf)
                .calculated()
                .searched()
                .describe("T_f in use"),
            $crate::real_out!($m, "phase_margin", 404, $crate::units::RADIAN, |m: &$m| m.$($t).+ .phase_margin_deg.to_radians())
                .calculated()
                .searched()
                .display("deg")
                .describe("Phase margin of the tuned sampled loop on the controller's model (NaN when auto_tune is off)"),
            $crate::real_out!($m, "gain_margin", 405, $crate::units::ONE, |m: &$m| m.$($t).+ .gain_margin)
                .calculated()
                .searched()
                .describe("Gain margin of the tuned loop: smallest 1/|L| at its phase crossovers below |L| = 1 (inf if none, NaN when auto_tune is off)"),
            $crate::real_out!($m, "gain_reduction_margin", 408, $crate::units::ONE, |m: &$m| m.$($t).+ .gain_reduction_margin)
                .calculated()
                .searched()
                .describe("Factor by which the loop gain may fall before a conditionally stable tuned loop goes unstable: |L| at its phase crossovers above |L| = 1 (a load spring makes them; inf if none, NaN when auto_tune is off)"),
            $crate::real_out!($m, "crossover_frequency", 406, $crate::units::RADIAN_PER_SECOND, |m: &$m| m.$($t).+ .crossover)
                .calculated()
                .searched()
                .describe("Gain crossover of the tuned loop"),
            $crate::real_out!($m, "predicted_settling_time", 407, $crate::units::SECOND, |m: &$m| m.$($t).+ .settling_time)
                .calculated()
                .searched()
                .display("ms")
                .describe("2 % settling time of the tuned linear loop's step response"),
        ]
    };
}
