//! The `gwsus` command-line tool. This file is the definition of the CLI:
//! every subcommand is declared here with its documentation (the flags live
//! beside each command in `commands/`); the work is done by the `gwsus`
//! library and the modules beside this file.

use anyhow::Result;
use clap::{Parser, Subcommand};

mod args;
mod commands;
mod model;
mod output;
mod plot;

/// gwsus: test-mass suspensions of gravitational-wave detectors.
///
/// SI units throughout; arguments accept units ("25 um", "5 kHz").
/// Frame: x along the beam (L), y transverse (T), z vertical up (V).
#[derive(Parser, Debug)]
#[command(name = "gwsus", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// The main job: a full report on a suspension model (the embedded AIGO
    /// test mass, as a 6-DOF assembly with exact ribbons, when no model is
    /// given).
    Report(commands::report::Args),
    /// The material database (thesis Tables 2.1-2.3 plus standard values).
    Materials(commands::materials::Args),
    /// Loss angles of an element by mechanism (bulk, surface,
    /// thermoelastic) at given frequencies.
    Loss(commands::loss::Args),
    /// Cryogenic sizing: the fibre radius that holds a mirror at a
    /// temperature (thesis eq. 2.11).
    Cryo(commands::cryo::Args),
    /// Studies that regenerate the thesis's figures.
    Study(commands::study::Args),
    /// Capacitance and force of comb or ring electrodes from the field
    /// solver (thesis app. A).
    Field(commands::field::Args),
    /// Electrostatic actuator and capacitive sensor: forces, bias range,
    /// quadrant matrices, stiffness, damping, pitch coupling (thesis ch. 6).
    Esd(commands::esd::Args),
    /// Local damping of the test mass: PID loops from the quadrant
    /// capacitive sensors to the electrostatic actuators in x, pitch and
    /// yaw around an assembly model (thesis sec. 6.4).
    Damping(commands::damping::Args),
    /// Natural modes (violin, bounce, torsion, pendulum) of an element
    /// problem below a frequency, with dilution factors, Q and end
    /// amplitudes.
    Modes(commands::modes::Args),
    /// Thermal displacement noise at an end of an element problem: exact
    /// (fluctuation-dissipation) and the modal sum of thesis eq. 3.9.
    ViolinNoise(commands::violin_noise::Args),
    /// Analyse a control loop file: margins, stability, noise and RMS.
    Loop(commands::loop_cmd::Args),
    /// Time-domain simulation: the mirror stop of thesis sec. 5.4.1 (a
    /// `[mirror_stop]` file), or the closed-loop impulse or step response
    /// of a loop file (`--response`).
    Simulate(commands::simulate::Args),
    /// Evaluate and convert a Foton zpk filter string.
    Filter(commands::filter::Args),
    /// Transfer function of an assembly model: force, torque or ground
    /// motion to displacement, angle or the readout (complex, all losses).
    Tf(commands::assembly_cmds::TfArgs),
    /// Suspension thermal noise at the readout (fluctuation-dissipation on
    /// D(w)), with the breakdown by element, mechanism and motion.
    Noise(commands::assembly_cmds::NoiseArgs),
    /// The lumped model (massless wires): equilibrium, modes and the
    /// state-space matrices A, B, C, D with named inputs and outputs.
    Statespace(commands::assembly_cmds::StateSpaceArgs),
    /// Parameter sweep of a model: metrics on a grid of values of any
    /// model paths (docs/studies.md); `sweep merge` joins shards.
    Sweep(commands::sweep::Args),
    /// Tolerance Monte Carlo: metrics of randomly perturbed models, their
    /// statistics and rank correlations (docs/studies.md).
    Montecarlo(commands::montecarlo::Args),
    /// Bounded derivative-free optimisation of a metric over model values
    /// (docs/studies.md).
    Optimize(commands::optimize::Args),
    /// A 1-D isolation chain (longitudinal and vertical, pygwinc's quad
    /// physics): test-mass transfer functions and thermal noise by stage.
    Chain(commands::chain::Args),
    /// Contact pin of a removable modular suspension element (thesis sec.
    /// 4.5): contact forces and areas, bending stress and deflection.
    Pin(commands::pin::Args),
    /// The JSON Schema of a command's `--json` output (docs/schema/); the
    /// list of schemas without NAME.
    Schema(commands::schema::Args),
}

/// Die quietly on a closed pipe (`gwsus materials | head`), as Unix tools
/// do, instead of panicking in `println!`.
fn restore_sigpipe() {
    #[cfg(unix)]
    // SAFETY: called once at start-up, before any thread exists; SIG_DFL is
    // a valid disposition for SIGPIPE.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

fn main() {
    restore_sigpipe();
    let cli = Cli::parse();
    let result: Result<()> = match cli.command {
        Command::Report(a) => commands::report::run(a),
        Command::Materials(a) => commands::materials::run(a),
        Command::Loss(a) => commands::loss::run(a),
        Command::Cryo(a) => commands::cryo::run(a),
        Command::Study(a) => commands::study::run(a),
        Command::Field(a) => commands::field::run(a),
        Command::Esd(a) => commands::esd::run(a),
        Command::Damping(a) => commands::damping::run(a),
        Command::Modes(a) => commands::modes::run(a),
        Command::ViolinNoise(a) => commands::violin_noise::run(a),
        Command::Loop(a) => commands::loop_cmd::run(a),
        Command::Simulate(a) => commands::simulate::run(a),
        Command::Filter(a) => commands::filter::run(a),
        Command::Tf(a) => commands::assembly_cmds::run_tf(a),
        Command::Noise(a) => commands::assembly_cmds::run_noise(a),
        Command::Statespace(a) => commands::assembly_cmds::run_statespace(a),
        Command::Chain(a) => commands::chain::run(a),
        Command::Pin(a) => commands::pin::run(a),
        Command::Schema(a) => commands::schema::run(a),
        Command::Sweep(a) => commands::sweep::run(a),
        Command::Montecarlo(a) => commands::montecarlo::run(a),
        Command::Optimize(a) => commands::optimize::run(a),
    };
    if let Err(e) = result {
        eprintln!("error: {e:#}");
        std::process::exit(1);
    }
}
