//! The `actuator-fmus` command's library: FMU and SSP packaging
//! ([`packaging`]) and the co-simulation runner and sweeps ([`runner`]).
//! Everything that imports FMUs, writes archives or parses command lines
//! lives here, not in the models crate the FMU binaries link.

pub mod packaging;
pub mod runner;
