//! PositionSensor.so: the FMI 2.0 Co-Simulation ABI for
//! `actuator_fmus::models::PositionSensor`.
#![allow(non_snake_case)]

actuator_fmus::export_fmu!(actuator_fmus::models::PositionSensor);
