//! The SEA parameter declarations shared by SeaPlant and by
//! SeaImpedanceController, which carries a model of the plant under the
//! plant's own names, units, defaults and ranges (docs/model-reference.md,
//! SeaImpedanceController: "the same names, units and defaults as
//! SeaPlant's"). The defaults are [`crate::physics::sea::Parameters::UT_SEA`],
//! the model that gain design uses too.

/// The six SeaPlant model parameters, declared once.
/// `sea_parameters!(Model, first_vr, path.to.parameters)`: an array of
/// Variable<Model> with value references `first_vr` to `first_vr + 5`,
/// reading and writing the fields of the `physics::sea::Parameters` at
/// `path.to.parameters`. The start angles are the plant's own and are not
/// declared here.
#[macro_export]
macro_rules! sea_parameters {
    // One fixed Real parameter: the field `name` of the parameters at
    // `path`, with the UT-SEA value as its start value.
    (@var $m:ty, [$($p:ident).+], $name:ident, $vr:expr, $unit:ident) => {
        $crate::fmi2::Variable::<$m>::real(
            stringify!($name),
            $vr,
            &$crate::units::$unit,
            |m: &$m| m.$($p).+.$name,
            Some(|m: &mut $m, v: f64| m.$($p).+.$name = v),
        )
        .parameter($crate::physics::sea::Parameters::UT_SEA.$name)
    };
    ($m:ty, $first_vr:expr, $($p:ident).+) => {
        [
            $crate::sea_parameters!(@var $m, [$($p).+], motor_inertia, $first_vr, KILOGRAM_SQUARE_METRE)
                .positive()
                .describe("Motor and drivetrain inertia I_m reflected to the joint (times N^2); must be positive"),
            $crate::sea_parameters!(@var $m, [$($p).+], motor_damping, $first_vr + 1, NEWTON_METRE_SECOND_PER_RADIAN)
                .non_negative()
                .describe("Viscous motor and drivetrain friction b_m reflected to the joint (times N^2)"),
            $crate::sea_parameters!(@var $m, [$($p).+], spring_stiffness, $first_vr + 2, NEWTON_METRE_PER_RADIAN)
                .positive()
                .describe("Series spring stiffness k in joint coordinates; must be positive"),
            $crate::sea_parameters!(@var $m, [$($p).+], joint_inertia, $first_vr + 3, KILOGRAM_SQUARE_METRE)
                .positive()
                .describe("Joint (load-side) inertia I_j; must be positive"),
            $crate::sea_parameters!(@var $m, [$($p).+], joint_damping, $first_vr + 4, NEWTON_METRE_SECOND_PER_RADIAN)
                .non_negative()
                .describe("Viscous joint friction b_j"),
            $crate::sea_parameters!(@var $m, [$($p).+], current_gain, $first_vr + 5, NEWTON_METRE_PER_AMPERE)
                .positive()
                .describe("Current-to-joint-torque gain beta = eta N k_tau, seed 002 S(8); must be positive"),
        ]
    };
}
