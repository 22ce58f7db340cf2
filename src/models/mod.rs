//! FMU model types: each binds one physics or control module to a
//! variable declaration. No equations live here.

pub mod electric_actuator;
pub mod hydraulic_actuator;
pub mod sea_impedance_controller;
pub mod sea_plant;

pub use electric_actuator::ElectricActuator;
pub use hydraulic_actuator::HydraulicActuator;
pub use sea_impedance_controller::SeaImpedanceController;
pub use sea_plant::SeaPlant;
