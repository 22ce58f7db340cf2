//! FMU model types: each binds one physics or control module to a
//! variable declaration. No equations live here.

pub mod hydraulic_actuator;

pub use hydraulic_actuator::HydraulicActuator;
