//! Command-line tool: generate model descriptions, package the FMUs and the
//! SSP systems, co-simulate them (`run`) and sweep designs over them (`sweep`), and print the SEA analyses of seed 002 (`table1`, `gain-scale`, `sea-bode`,
//! `sea-impedance`, `sea-delays`).

mod cli_sea;
mod cli_sea_freq;
mod cli_sea_impedance;
mod cli_seed000;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{bail, Context, Result};
use clap::{Parser, Subcommand};

use actuator_fmus_tools::{packaging, runner};

#[derive(Parser)]
#[command(
    name = "actuator-fmus",
    version,
    about = "Actuator FMUs: packaging and analysis"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Write <Name>.xml for every FMU (or check the committed files are current).
    /// Also writes the models' GUID constants (src/models/guids.rs), which the FMU binaries carry.
    ModelDescription {
        #[arg(long, default_value = "modelDescription")]
        out: PathBuf,
        /// The models crate's generated GUID constants.
        #[arg(long, default_value = "src/models/guids.rs")]
        guids: PathBuf,
        /// Fail if a file differs from what the declaration generates.
        #[arg(long)]
        check: bool,
    },
    /// Package every FMU as <out>/<Name>.fmu from the built shared libraries, and every system as <out>/<System>.ssp.
    Package {
        /// Where cargo put lib<Name>.so (binaries/linux64).
        #[arg(long, default_value = "target/release")]
        lib_dir: PathBuf,
        /// A further platform: binaries/NAME/ from the libraries cargo built into DIR
        /// (<Name>.dll for win*, lib<Name>.so otherwise); repeatable. scripts/cross.sh
        /// prints these for win64 and aarch64-linux (docs/platforms.md).
        #[arg(long = "platform", value_name = "NAME=DIR", value_parser = packaging::Platform::parse)]
        platforms: Vec<packaging::Platform>,
        #[arg(long, default_value = "dist")]
        out: PathBuf,
    },
    /// Seed 000 PID auto-tuning: gains, margins and settling times, compensated and not.
    Tune(cli_seed000::TuneArgs),
    /// Seed 000 Fig. 8: electric open-loop dominant poles vs the load zero per compensation gain.
    Fig8Poles(cli_seed000::Fig8Args),
    /// What an FMU (.fmu) or SSP system (.ssp) holds: header, default experiment, platforms,
    /// every variable with its attributes; a system's components, connections and parameter bindings.
    Info(runner::info::InfoArgs),
    /// Co-simulate a system (.ssp) or one FMU (.fmu) with a fixed-step master; CSV of chosen variables.
    Run(runner::RunArgs),
    /// Design study of a system (.ssp) or FMU (.fmu): a grid or Latin hypercube of parameter values, metrics of the recorded signals, one CSV row per design, in parallel threads.
    Sweep(runner::sweep::SweepArgs),
    /// Table I of seed 002: critically damped SEA gains and phase margins next to the paper's.
    Table1(cli_sea::Table1Args),
    /// Gain-scale trade-off of seed 002 Fig. 5a: phase margin, settling time, overshoot vs GS.
    GainScale(cli_sea::GainScaleArgs),
    /// Closed-loop Bode data q_j/q_des of seed 002 Fig. 8 per f_n, and the -3 dB bandwidths.
    SeaBode(cli_sea_freq::BodeArgs),
    /// SEA impedance Z(jw) of seed 002 Figs. 6, 7 (four cases, load inertia) with its asymptotes.
    SeaImpedance(cli_sea_impedance::ImpedanceArgs),
    /// Phase margin with an 8 ms stiffness or damping delay (seed 002 Fig. 4 b, c) per f_n.
    SeaDelays(cli_sea_freq::DelaysArgs),
}

/// Errors are printed here, one line with their causes, so that no
/// backtrace follows them even when RUST_BACKTRACE is set; status 1. A
/// closed standard output (`run ... | head -1`) ends quietly with status 0.
fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return argument_error(e),
    };
    match run(cli.command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if runner::output::is_broken_pipe(&e) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

/// clap's verdict on the arguments: help and version as clap prints them
/// (status 0), every error as one line with status 1, without clap's tips
/// (which suggest `-- -1` for a negative number), keeping its suggestion
/// of a close name.
fn argument_error(e: clap::Error) -> ExitCode {
    use clap::error::{ContextKind, ContextValue, ErrorKind};
    if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
        let _ = e.print();
        return ExitCode::SUCCESS;
    }
    if e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand {
        eprintln!("error: a command is needed; see actuator-fmus --help");
        return ExitCode::FAILURE;
    }
    let text = e.render().to_string();
    let first = text.lines().next().unwrap_or("invalid arguments");
    let first = first.strip_prefix("error: ").unwrap_or(first);
    let mut line = first.to_string();
    // "the following required arguments were not provided:" and their names.
    if let (true, Some(ContextValue::Strings(names))) =
        (line.ends_with(':'), e.get(ContextKind::InvalidArg))
    {
        line.push(' ');
        line.push_str(&names.join(", "));
    }
    for kind in [
        ContextKind::SuggestedArg,
        ContextKind::SuggestedSubcommand,
        ContextKind::SuggestedValue,
    ] {
        match e.get(kind) {
            Some(ContextValue::String(s)) => line.push_str(&format!(" (did you mean {s}?)")),
            Some(ContextValue::Strings(v)) if !v.is_empty() => {
                line.push_str(&format!(" (did you mean {}?)", v.join(" or ")))
            }
            _ => {}
        }
    }
    let command = std::env::args()
        .nth(1)
        .filter(|a| !a.starts_with('-') && e.kind() != ErrorKind::InvalidSubcommand)
        .map(|c| format!("{c} "))
        .unwrap_or_default();
    eprintln!("error: {line}; see actuator-fmus {command}--help");
    ExitCode::FAILURE
}

fn run(command: Command) -> Result<()> {
    match command {
        Command::ModelDescription { out, guids, check } => model_descriptions(&out, &guids, check),
        Command::Package {
            lib_dir,
            platforms,
            out,
        } => {
            let mut all = vec![packaging::Platform::linux64(&lib_dir)];
            all.extend(platforms);
            for fmu in packaging::all_fmus() {
                let path = packaging::write_fmu_for(&fmu, &all, &out)?;
                println!("wrote {}", path.display());
            }
            for system in packaging::systems::all_systems() {
                let path = packaging::ssp::write_ssp(&system, &out, &out)?;
                println!("wrote {}", path.display());
            }
            Ok(())
        }
        Command::Tune(args) => cli_seed000::tune(&args),
        Command::Fig8Poles(args) => cli_seed000::fig8_poles(&args),
        Command::Info(args) => runner::info::info(&args),
        Command::Run(args) => runner::run(&args),
        Command::Sweep(args) => runner::sweep::sweep(&args),
        Command::Table1(args) => cli_sea::table1(&args),
        Command::GainScale(args) => cli_sea::gain_scale(&args),
        Command::SeaBode(args) => cli_sea_freq::sea_bode(&args),
        Command::SeaImpedance(args) => cli_sea_impedance::sea_impedance(&args),
        Command::SeaDelays(args) => cli_sea_freq::sea_delays(&args),
    }
}

fn model_descriptions(out: &Path, guids: &Path, check: bool) -> Result<()> {
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let fmus = packaging::all_fmus();
    let mut files: Vec<(PathBuf, String)> = fmus
        .iter()
        .map(|fmu| {
            (
                out.join(format!("{}.xml", fmu.name)),
                (fmu.model_description)(),
            )
        })
        .collect();
    files.push((guids.to_path_buf(), packaging::guids_source(&fmus)));
    let mut stale = Vec::new();
    for (path, text) in files {
        if check {
            if std::fs::read_to_string(&path).ok().as_deref() != Some(text.as_str()) {
                stale.push(path.display().to_string());
            }
        } else {
            std::fs::write(&path, text)
                .with_context(|| format!("cannot write {}", path.display()))?;
            println!("wrote {}", path.display());
        }
    }
    if !stale.is_empty() {
        bail!(
            "stale model descriptions: {} (regenerate: target/release/actuator-fmus model-description, then rebuild)",
            stale.join(", ")
        );
    }
    let old: Vec<&str> = fmus
        .iter()
        .filter(|f| f.guid_constant != (f.guid)())
        .map(|f| f.name)
        .collect();
    if check && !old.is_empty() {
        bail!(
            "{} carry an old GUID constant: rebuild (cargo build --release --workspace)",
            old.join(", ")
        );
    }
    Ok(())
}
