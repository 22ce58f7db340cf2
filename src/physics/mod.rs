//! Plant physics, free of any FMI types.

pub mod electric;
pub mod hydraulic;
pub mod sea;
