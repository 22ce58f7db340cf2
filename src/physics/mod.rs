//! Plant physics, free of any FMI types.

pub mod drive;
pub mod electric;
pub mod fluid;
pub mod friction;
pub mod hydraulic;
pub mod load_mass;
pub mod power_unit;
pub mod rotational_load;
pub mod sea;
pub mod sea_effects;
pub mod sensor;
pub mod valve;
