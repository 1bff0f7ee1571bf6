//! Issue 15: results do not depend on the thread count. 23 commands, each
//! run with `RAYON_NUM_THREADS` = 1, 2 and 8, must print byte-identical
//! `--json` output (parallel sums are ordered: rayon's `collect` keeps the
//! order, and no reduction depends on the split). The commands are the
//! quick ones of each kind (assembly, element, control, electrostatic,
//! material), so the 69 runs take a few seconds in the debug profile.

mod common;

use common::{root, temp_dir};
use std::process::Command;

const COMMANDS: &[&[&str]] = &[
    &["modes", "examples/assembly/aigo.toml", "--json"],
    &["chain", "examples/assembly/quad-1d.toml", "--json"],
    &[
        "modes",
        "examples/assembly/aligo-quad.toml",
        "--fmax",
        "30",
        "--json",
    ],
    &[
        "modes",
        "examples/elements/table-4.3-niobium-ribbon.toml",
        "--json",
    ],
    &[
        "modes",
        "examples/elements/table-3.2-fused-silica-fibre.toml",
        "--json",
    ],
    &[
        "noise",
        "examples/assembly/aigo.toml",
        "--freq",
        "5:40:3000",
        "--json",
    ],
    &[
        "noise",
        "examples/assembly/aligo-quad.toml",
        "--freq",
        "5:20:100",
        "--json",
    ],
    &[
        "tf",
        "examples/assembly/aigo.toml",
        "--from",
        "ground.L",
        "--to",
        "readout",
        "--freq",
        "0.1:80:100",
        "--json",
    ],
    &["statespace", "examples/assembly/aigo.toml", "--json"],
    &[
        "violin-noise",
        "examples/elements/table-4.3-niobium-ribbon.toml",
        "--freq",
        "10,100,1000,3000",
        "--json",
    ],
    &[
        "loss",
        "--material",
        "fused-silica",
        "--ribbon-thickness",
        "50 um",
        "--ribbon-width",
        "1.47 mm",
        "--elements",
        "4",
        "--freq",
        "1,10,100,1000",
        "--json",
    ],
    &[
        "cryo",
        "--material",
        "sapphire",
        "--absorbed-power",
        "0.5 W",
        "--mirror-temperature",
        "20 K",
        "--bath-temperature",
        "4 K",
        "--length",
        "250 mm",
        "--mirror-radius",
        "140 mm",
        "--mirror-thickness",
        "120 mm",
        "--elements",
        "4",
        "--json",
    ],
    &["materials", "--json"],
    &["loop", "examples/control/yaw.toml", "--json"],
    &["loop", "examples/control/local_horizontal.toml", "--json"],
    &["loop", "examples/control/initial_lock.toml", "--json"],
    &["filter", "zpk([1;10],[0.1;0.1;300],3,\"n\")", "--json"],
    &["esd", "examples/electrostatic/aigo_actuator.toml", "--json"],
    &["report", "examples/aigo.toml", "--json", "--out", "@OUT"],
    &[
        "report",
        "examples/assembly/aigo.toml",
        "--json",
        "--out",
        "@OUT",
    ],
    &[
        "damping",
        "examples/electrostatic/aigo_damping.toml",
        "--json",
    ],
    &[
        "damping",
        "examples/electrostatic/aigo_damping_control_mass.toml",
        "--json",
    ],
    &["simulate", "examples/control/mirror_stop.toml", "--json"],
    &[
        "simulate",
        "examples/control/pendulum_pd.toml",
        "--response",
        "step",
        "--json",
    ],
];

#[test]
fn twenty_four_commands_give_the_same_json_on_1_2_and_8_threads() {
    assert_eq!(COMMANDS.len(), 24);
    let out = temp_dir("determinism");
    for (i, args) in COMMANDS.iter().enumerate() {
        let dir = out.join(format!("c{i}"));
        let args: Vec<String> = args
            .iter()
            .map(|a| {
                if *a == "@OUT" {
                    dir.display().to_string()
                } else {
                    a.to_string()
                }
            })
            .collect();
        let mut first: Option<Vec<u8>> = None;
        for threads in ["1", "2", "8"] {
            let o = Command::new(env!("CARGO_BIN_EXE_gwsus"))
                .args(&args)
                .current_dir(root())
                .env("RAYON_NUM_THREADS", threads)
                .output()
                .expect("the gwsus binary runs");
            assert!(
                o.status.success(),
                "gwsus {args:?} on {threads} threads: {}",
                String::from_utf8_lossy(&o.stderr)
            );
            assert!(!o.stdout.is_empty(), "gwsus {args:?}: no output");
            match &first {
                None => first = Some(o.stdout),
                Some(f) => assert!(
                    *f == o.stdout,
                    "gwsus {args:?}: the JSON on {threads} threads differs from 1 thread"
                ),
            }
        }
    }
}
