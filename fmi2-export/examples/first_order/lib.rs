//! The example FMU's shared library: `cargo build --release -p fmi2-export
//! --example first_order` writes target/release/examples/libfirst_order.so.
#![allow(non_snake_case)]

mod model;

fmi2_export::export_fmu!(model::FirstOrder);
