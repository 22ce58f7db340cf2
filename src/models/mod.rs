//! FMU model types: each binds one physics or control module to a
//! variable declaration. No equations live here.
//!
//! [`for_each_fmu`] is the registry: the one list of the project's FMUs.
//! Packaging, the model-description generator, the tests, the fuzz targets
//! and the benchmarks all iterate over it (directly or through
//! [`each_fmu!`](crate::each_fmu)), so a new FMU cannot be left out of any
//! of them; `tests/registry.rs` checks that `fmus/` and `modelDescription/`
//! hold exactly the registered FMUs.

// First, so its macro is in scope for the controllers below.
#[macro_use]
mod tuned_pid_variables;

pub mod electric_actuator;
pub mod electric_torque_controller;
mod guids;
pub mod hydraulic_actuator;
pub mod hydraulic_cylinder;
pub mod hydraulic_force_controller;
pub mod hydraulic_power_unit;
mod hydraulic_variables;
pub mod load_mass;
pub mod plant_parameters;
pub mod reference_signal;
pub mod rotational_load;
pub mod sea_impedance_controller;
pub mod sea_parameters;
pub mod sea_plant;
pub mod sensor;

pub use electric_actuator::ElectricActuator;
pub use electric_torque_controller::ElectricTorqueController;
pub use hydraulic_actuator::HydraulicActuator;
pub use hydraulic_cylinder::HydraulicCylinder;
pub use hydraulic_force_controller::HydraulicForceController;
pub use hydraulic_power_unit::HydraulicPowerUnit;
pub use load_mass::LoadMass;
pub use reference_signal::ReferenceSignal;
pub use rotational_load::RotationalLoad;
pub use sea_impedance_controller::SeaImpedanceController;
pub use sea_plant::SeaPlant;
pub use sensor::{AngleSensor, ForceSensor, PositionSensor, PressureSensor, TorqueSensor};

use crate::fmi2::{FmuModel, Provenance};

/// The model description's author, version, license and generationTool
/// for every model of the project.
pub const PROVENANCE: Provenance = Provenance {
    author: "actuator-fmus contributors",
    version: env!("CARGO_PKG_VERSION"),
    license: "MIT OR Apache-2.0",
    generation_tool: concat!("actuator-fmus ", env!("CARGO_PKG_VERSION")),
};

/// Something to do for each FMU model type.
pub trait FmuVisitor {
    fn visit<M: FmuModel>(&mut self);
}

/// The registry: visits every FMU of the project, in this order (the
/// order of packaging, documentation and test output).
pub fn for_each_fmu(visitor: &mut impl FmuVisitor) {
    visitor.visit::<HydraulicActuator>();
    visitor.visit::<ElectricActuator>();
    visitor.visit::<HydraulicForceController>();
    visitor.visit::<ElectricTorqueController>();
    visitor.visit::<SeaPlant>();
    visitor.visit::<SeaImpedanceController>();
    visitor.visit::<ReferenceSignal>();
    visitor.visit::<HydraulicCylinder>();
    visitor.visit::<LoadMass>();
    visitor.visit::<HydraulicPowerUnit>();
    visitor.visit::<RotationalLoad>();
    visitor.visit::<AngleSensor>();
    visitor.visit::<PositionSensor>();
    visitor.visit::<ForceSensor>();
    visitor.visit::<TorqueSensor>();
    visitor.visit::<PressureSensor>();
}

/// The model identifiers of every registered FMU, in registry order.
pub fn fmu_names() -> Vec<&'static str> {
    struct Names(Vec<&'static str>);
    impl FmuVisitor for Names {
        fn visit<M: FmuModel>(&mut self) {
            self.0.push(M::NAME);
        }
    }
    let mut names = Names(Vec::new());
    for_each_fmu(&mut names);
    names.0
}

/// Visit only the `index`-th registered FMU (modulo their number), for
/// callers that pick a model from a number (the fuzz targets).
pub fn visit_fmu_at(index: usize, visitor: &mut impl FmuVisitor) {
    struct At<'a, V> {
        target: usize,
        seen: usize,
        visitor: &'a mut V,
    }
    impl<V: FmuVisitor> FmuVisitor for At<'_, V> {
        fn visit<M: FmuModel>(&mut self) {
            if self.seen == self.target {
                self.visitor.visit::<M>();
            }
            self.seen += 1;
        }
    }
    let count = fmu_names().len();
    for_each_fmu(&mut At {
        target: index % count,
        seen: 0,
        visitor,
    });
}

/// Call a generic function `check::<M>()` for every registered FMU:
/// `each_fmu!(check)`.
#[macro_export]
macro_rules! each_fmu {
    ($f:ident) => {{
        struct Each;
        impl $crate::models::FmuVisitor for Each {
            fn visit<M: $crate::fmi2::FmuModel>(&mut self) {
                $f::<M>();
            }
        }
        $crate::models::for_each_fmu(&mut Each);
    }};
}
