//! Plant physics, free of any FMI types.

pub mod hydraulic;
