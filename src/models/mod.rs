//! FMU model types: each binds one physics or control module to a
//! variable declaration. No equations live here.

pub mod electric_actuator;
pub mod electric_torque_controller;
pub mod hydraulic_actuator;
pub mod hydraulic_force_controller;
pub mod plant_parameters;
pub mod reference_signal;
pub mod sea_impedance_controller;
pub mod sea_plant;

pub use electric_actuator::ElectricActuator;
pub use electric_torque_controller::ElectricTorqueController;
pub use hydraulic_actuator::HydraulicActuator;
pub use hydraulic_force_controller::HydraulicForceController;
pub use reference_signal::ReferenceSignal;
pub use sea_impedance_controller::SeaImpedanceController;
pub use sea_plant::SeaPlant;
