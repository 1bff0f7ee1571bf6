//! `gwsus study <name>`: studies that regenerate the thesis's figures.
//! Study code lives in `crate::studies` style submodules; this module only
//! dispatches.

use anyhow::Result;

pub mod ch4;
pub mod materials;

/// Arguments of `gwsus study`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(subcommand)]
    pub study: Study,
}

/// The studies.
#[derive(clap::Subcommand, Debug)]
pub enum Study {
    /// Thesis figs. 2.1-2.7: loss vs frequency, loss and pendulum thermal
    /// noise vs ribbon thickness, coupled y and z noise.
    Materials(materials::Args),
    /// Thesis ch. 4: figs. 4.2-4.5, 4.7-4.10, 4.12, 4.15-4.18, Tables
    /// 4.1-4.4 and every quoted claim beside gwsus's value.
    Ch4(ch4::Args),
}

/// Run a study.
pub fn run(args: Args) -> Result<()> {
    match args.study {
        Study::Materials(a) => materials::run(a),
        Study::Ch4(a) => ch4::run(a),
    }
}
