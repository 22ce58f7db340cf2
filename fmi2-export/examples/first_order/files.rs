//! Writes the example FMU's unpacked archive: modelDescription.xml,
//! documentation/index.html and binaries/linux64/FirstOrder.so.
//!
//! cargo build --release -p fmi2-export --example first_order
//! cargo run --release -p fmi2-export --features xml --example first_order_files -- \
//!     target/release/examples/libfirst_order.so target/FirstOrder
//! (cd target/FirstOrder && zip -r ../FirstOrder.fmu .)

mod model;

use std::path::Path;
use std::process::ExitCode;

use fmi2_export::documentation::documentation_html;
use fmi2_export::model_description::{guid, model_description_xml};
use fmi2_export::FmuModel;
use model::FirstOrder;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [library, out] = args.as_slice() else {
        eprintln!("usage: first_order_files LIBRARY.so OUT_DIR");
        return ExitCode::FAILURE;
    };
    if FirstOrder::GUID != guid::<FirstOrder>() {
        eprintln!(
            "the declaration changed: set FirstOrder::GUID to \"{}\"",
            guid::<FirstOrder>()
        );
        return ExitCode::FAILURE;
    }
    let out = Path::new(out);
    let binary = out
        .join("binaries/linux64")
        .join(format!("{}.so", FirstOrder::NAME));
    let written = std::fs::create_dir_all(binary.parent().unwrap())
        .and_then(|_| std::fs::create_dir_all(out.join("documentation")))
        .and_then(|_| std::fs::copy(library, &binary))
        .and_then(|_| {
            std::fs::write(
                out.join("modelDescription.xml"),
                model_description_xml::<FirstOrder>(),
            )
        })
        .and_then(|_| {
            std::fs::write(
                out.join("documentation/index.html"),
                documentation_html::<FirstOrder>(),
            )
        });
    match written {
        Ok(()) => {
            println!("wrote {}", out.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("cannot write {}: {e}", out.display());
            ExitCode::FAILURE
        }
    }
}
