//! The JSON Schemas of the `--json` outputs (docs/schema/, issue 11 item 6):
//!
//! - docs/schema/NAME.json is what `gwsus schema NAME` prints (generated
//!   from the Rust types); rewrite them with the bless step
//!   `GWSUS_BLESS=1 cargo test -p gwsus-cli --test json_schema`;
//! - every command's `--json` output on the example files validates
//!   against its schema (the `boon` validator, draft 2020-12), and a
//!   mutated document (a key renamed, a number turned into a string, an
//!   extra key) does not;
//! - the same quantity has the same key on every command: a walk over every
//!   property name of every schema (docs/conventions.md, "JSON keys").

mod common;

use serde_json::Value;
use std::collections::{BTreeMap, BTreeSet};
use std::path::PathBuf;

fn schema_dir() -> PathBuf {
    common::root().join("docs/schema")
}

fn blessing() -> bool {
    std::env::var("GWSUS_BLESS").is_ok_and(|v| v == "1")
}

/// The schema names `gwsus schema` lists.
fn names() -> Vec<String> {
    common::ok(&["schema"])
        .lines()
        .filter_map(|l| l.split_whitespace().next().map(str::to_string))
        .collect()
}

/// Every schema in docs/schema/, by name.
fn schemas() -> BTreeMap<String, Value> {
    names()
        .into_iter()
        .map(|n| {
            let p = schema_dir().join(format!("{n}.json"));
            let t = std::fs::read_to_string(&p)
                .unwrap_or_else(|e| panic!("{}: {e} (bless to write it)", p.display()));
            (n, serde_json::from_str(&t).unwrap())
        })
        .collect()
}

#[test]
fn docs_schemas_are_what_the_code_generates() {
    let names = names();
    assert!(names.len() >= 20, "{names:?}");
    let mut stale = Vec::new();
    for n in &names {
        let text = common::ok(&["schema", n]);
        let p = schema_dir().join(format!("{n}.json"));
        if std::fs::read_to_string(&p).ok().as_deref() != Some(text.as_str()) {
            if blessing() {
                std::fs::create_dir_all(schema_dir()).unwrap();
                std::fs::write(&p, &text).unwrap();
            } else {
                stale.push(n.clone());
            }
        }
    }
    // no file left over from a schema that no longer exists
    for e in std::fs::read_dir(schema_dir()).unwrap() {
        let f = e.unwrap().file_name().to_string_lossy().into_owned();
        let known = f
            .strip_suffix(".json")
            .is_some_and(|n| names.iter().any(|m| m == n));
        if !known {
            if blessing() {
                std::fs::remove_file(schema_dir().join(&f)).unwrap();
            } else {
                stale.push(f);
            }
        }
    }
    assert!(
        stale.is_empty(),
        "docs/schema/ differs from `gwsus schema NAME` for {stale:?}; regenerate with \
         GWSUS_BLESS=1 cargo test -p gwsus-cli --test json_schema"
    );
    assert!(common::fails(&["schema", "no-such-output"]).contains("the schemas are: report"));
}

/// (schema name, arguments; `@OUT` is a fresh folder). At least one run
/// per command, more where a command has outputs of another shape.
const CASES: &[(&str, &[&str])] = &[
    ("report", &["report", "--json", "--out", "@OUT"]),
    (
        "report",
        &[
            "report",
            "examples/assembly/aigo-chain.toml",
            "--json",
            "--out",
            "@OUT",
        ],
    ),
    (
        "report",
        &[
            "report",
            "examples/assembly/quad-like.toml",
            "--json",
            "--out",
            "@OUT",
        ],
    ),
    (
        "report-ch2",
        &["report", "examples/aigo.toml", "--json", "--out", "@OUT"],
    ),
    ("materials", &["materials", "--json"]),
    (
        "loss",
        &[
            "loss",
            "--material",
            "fused-silica",
            "--ribbon-thickness",
            "50 um",
            "--ribbon-width",
            "1.47 mm",
            "--freq",
            "1,10,100",
            "--json",
        ],
    ),
    (
        "loss",
        &[
            "loss",
            "--material",
            "niobium",
            "--tube-outer-radius",
            "1 mm",
            "--tube-wall",
            "0.5 mm",
            "--motion",
            "axial",
            "--freq",
            "10",
            "--json",
        ],
    ),
    (
        "cryo",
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
    ),
    (
        "study-materials",
        &["study", "materials", "--out", "@OUT", "--json"],
    ),
    ("study-ch4", &["study", "ch4", "--out", "@OUT", "--json"]),
    (
        "field",
        &["field", "examples/electrostatic/aigo_rings.toml", "--json"],
    ),
    (
        "esd",
        &["esd", "examples/electrostatic/aigo_actuator.toml", "--json"],
    ),
    (
        "damping",
        &[
            "damping",
            "examples/electrostatic/aigo_damping.toml",
            "--json",
        ],
    ),
    (
        "damping",
        &[
            "damping",
            "examples/electrostatic/aigo_damping_control_mass.toml",
            "--json",
        ],
    ),
    (
        "modes",
        &[
            "modes",
            "examples/elements/table-4.3-niobium-ribbon.toml",
            "--json",
        ],
    ),
    (
        "modes-assembly",
        &["modes", "examples/assembly/aigo.toml", "--json"],
    ),
    (
        "violin-noise",
        &[
            "violin-noise",
            "examples/elements/table-4.3-niobium-ribbon.toml",
            "--freq",
            "10,100,1000",
            "--json",
        ],
    ),
    (
        "loop",
        &["loop", "examples/control/initial_lock.toml", "--json"],
    ),
    (
        "loop",
        &[
            "loop",
            "examples/control/aigo-suspension-loop-notched.toml",
            "--freq",
            "1:5:100",
            "--json",
        ],
    ),
    ("loop", &["loop", "examples/control/yaw.toml", "--json"]),
    (
        "simulate",
        &["simulate", "examples/control/mirror_stop.toml", "--json"],
    ),
    (
        "simulate",
        &[
            "simulate",
            "examples/control/mirror_stop_velocity.toml",
            "--json",
        ],
    ),
    (
        "simulate-response",
        &[
            "simulate",
            "examples/control/pendulum_pd.toml",
            "--response",
            "step",
            "--json",
        ],
    ),
    (
        "filter",
        &["filter", "zpk([1;10],[0.1;0.1;300],3,\"n\")", "--json"],
    ),
    (
        "tf",
        &[
            "tf",
            "examples/assembly/aigo.toml",
            "--from",
            "ground.L",
            "--to",
            "readout",
            "--freq",
            "0.1:20:100",
            "--json",
        ],
    ),
    (
        "noise",
        &[
            "noise",
            "examples/assembly/aigo.toml",
            "--freq",
            "5:20:3000",
            "--modal",
            "5 kHz",
            "--json",
        ],
    ),
    (
        "statespace",
        &["statespace", "examples/assembly/aigo.toml", "--json"],
    ),
    (
        "sweep",
        &[
            "sweep",
            "examples/elements/pendulum-with-test-mass.toml",
            "--vary",
            "element.section[1].ribbon.thickness=90 um:110 um:2",
            "--metric",
            "freq:violin-x-1",
            "--metric",
            "dilution:pendulum-x",
            "--out",
            "@OUT",
            "--json",
        ],
    ),
    (
        "montecarlo",
        &[
            "montecarlo",
            "examples/elements/pendulum-with-test-mass.toml",
            "--perturb",
            "element.section[1].length=uniform(-1%, 1%)",
            "--samples",
            "3",
            "--seed",
            "3",
            "--metric",
            "freq:violin-x-1",
            "--out",
            "@OUT",
            "--json",
        ],
    ),
    (
        "optimize",
        &[
            "optimize",
            "examples/elements/pendulum-with-test-mass.toml",
            "--vary",
            "element.section[1].ribbon.thickness=50 um:200 um",
            "--maximize",
            "safety_factor",
            "--subject-to",
            "freq:violin-x-1>=100",
            "--json",
        ],
    ),
    (
        "chain",
        &[
            "chain",
            "examples/assembly/quad-1d.toml",
            "--freq",
            "1:5:100",
            "--json",
        ],
    ),
    (
        "pin",
        &["pin", "examples/pin/aigo_niobium_hook.toml", "--json"],
    ),
    (
        "pin",
        &["pin", "examples/pin/aigo_niobium_peg.toml", "--json"],
    ),
];

/// A compiled schema set with every docs/schema/ file.
struct Validator {
    schemas: boon::Schemas,
    index: BTreeMap<String, boon::SchemaIndex>,
}

impl Validator {
    fn new() -> Self {
        let mut schemas = boon::Schemas::new();
        let mut c = boon::Compiler::new();
        let mut index = BTreeMap::new();
        for (n, s) in self::schemas() {
            let url = format!("file:///docs/schema/{n}.json");
            c.add_resource(&url, s).unwrap();
            let i = c
                .compile(&url, &mut schemas)
                .unwrap_or_else(|e| panic!("{n}: {e}"));
            index.insert(n, i);
        }
        Self { schemas, index }
    }
    /// `Err` with the validator's message if `doc` does not validate.
    fn check(&self, name: &str, doc: &Value) -> Result<(), String> {
        let i = self.index[name];
        self.schemas.validate(doc, i).map_err(|e| format!("{e:#}"))
    }
}

fn run_case(args: &[&str]) -> Result<Value, String> {
    static N: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let k = N.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let out = common::temp_dir(&format!("schema-{k}"));
    let args: Vec<String> = args
        .iter()
        .map(|a| a.replace("@OUT", out.join("o").to_str().unwrap()))
        .collect();
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    let (ok, stdout, stderr) = common::run(&refs);
    let _ = std::fs::remove_dir_all(&out);
    if !ok {
        return Err(format!("gwsus {args:?} failed: {stderr}"));
    }
    serde_json::from_str(&stdout).map_err(|e| format!("gwsus {args:?}: not JSON: {e}"))
}

#[test]
fn every_json_output_validates_against_its_schema() {
    let v = Validator::new();
    // every schema is exercised by at least one case
    let used: BTreeSet<&str> = CASES.iter().map(|c| c.0).collect();
    let unused: Vec<&String> = v
        .index
        .keys()
        .filter(|n| !used.contains(n.as_str()))
        .collect();
    assert!(unused.is_empty(), "no case runs {unused:?}");
    let failures: Vec<String> = std::thread::scope(|s| {
        let handles: Vec<_> = CASES
            .chunks(CASES.len().div_ceil(2))
            .map(|chunk| {
                s.spawn(|| {
                    chunk
                        .iter()
                        .filter_map(|(name, args)| {
                            run_case(args)
                                .and_then(|doc| v.check(name, &doc))
                                .err()
                                .map(|e| format!("gwsus {args:?} against {name}.json: {e}"))
                        })
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap())
            .collect()
    });
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

/// A schema must reject what its command does not print: the check above
/// would pass with schemas that accept anything.
#[test]
fn mutated_documents_are_rejected() {
    let v = Validator::new();
    let doc = run_case(&[
        "noise",
        "examples/assembly/aigo.toml",
        "--freq",
        "5:4:3000",
        "--json",
    ])
    .unwrap();
    v.check("noise", &doc).unwrap();
    // a top-level key renamed
    let mut d = doc.clone();
    let o = d.as_object_mut().unwrap();
    let f = o.remove("frequency_hz").unwrap();
    o.insert("freq".into(), f);
    assert!(v.check("noise", &d).is_err(), "a renamed key validated");
    // a nested key renamed
    let mut d = doc.clone();
    let t = d["by_motion"][0].as_object_mut().unwrap();
    let a = t.remove("name").unwrap();
    t.insert("label".into(), a);
    assert!(
        v.check("noise", &d).is_err(),
        "a renamed nested key validated"
    );
    // a number turned into a string
    let mut d = doc.clone();
    d["frequency_hz"][1] = Value::String("10".into());
    assert!(
        v.check("noise", &d).is_err(),
        "a string for a number validated"
    );
    // an extra key
    let mut d = doc.clone();
    d.as_object_mut()
        .unwrap()
        .insert("extra".into(), Value::Bool(true));
    assert!(v.check("noise", &d).is_err(), "an extra key validated");
    // a motion name outside the vocabulary
    let mut d = doc;
    d["by_motion"][1]["name"] = Value::String("stretch".into());
    assert!(
        v.check("noise", &d).is_err(),
        "motion \"stretch\" validated"
    );
}

/// Every property name in every schema, with the schema of its value, as
/// (schema name, JSON pointer, key, value schema).
fn properties(name: &str, s: &Value, at: &str, out: &mut Vec<(String, String, String, Value)>) {
    match s {
        Value::Object(o) => {
            if let Some(Value::Object(p)) = o.get("properties") {
                for (k, v) in p {
                    out.push((name.into(), at.into(), k.clone(), v.clone()));
                }
            }
            for (k, v) in o {
                properties(name, v, &format!("{at}/{k}"), out);
            }
        }
        Value::Array(a) => {
            for (i, v) in a.iter().enumerate() {
                properties(name, v, &format!("{at}/{i}"), out);
            }
        }
        _ => {}
    }
}

/// Whether a value schema holds numbers (a number, an array of them, an
/// array of arrays, or a `$ref` to none of these: references are followed
/// by the caller's resolve).
fn numeric(v: &Value, defs: &serde_json::Map<String, Value>) -> bool {
    let types = |v: &Value| -> Vec<String> {
        match v.get("type") {
            Some(Value::String(t)) => vec![t.clone()],
            Some(Value::Array(a)) => a
                .iter()
                .filter_map(|t| t.as_str().map(String::from))
                .collect(),
            _ => vec![],
        }
    };
    if let Some(r) = v.get("$ref").and_then(Value::as_str) {
        let d = r.trim_start_matches("#/$defs/");
        return defs.get(d).is_some_and(|x| numeric(x, defs));
    }
    let t = types(v);
    if t.iter().any(|t| t == "number") {
        return true;
    }
    if t.iter().any(|t| t == "array") {
        if let Some(i) = v.get("items") {
            return numeric(i, defs);
        }
        if let Some(Value::Array(p)) = v.get("prefixItems") {
            return p.iter().all(|x| numeric(x, defs));
        }
    }
    v.get("anyOf")
        .and_then(Value::as_array)
        .is_some_and(|a| a.iter().any(|x| numeric(x, defs)))
}

/// Unit suffixes of dimensional quantities (docs/conventions.md).
const UNIT_SUFFIXES: &[&str] = &[
    "_hz",
    "_s",
    "_m",
    "_kg",
    "_n",
    "_pa",
    "_deg",
    "_rad",
    "_k",
    "_w",
    "_v",
    "_f",
    "_db",
    "_m2",
    "_m3",
    "_j",
    "_percent",
    "_m_per_rthz",
    "_m2_per_hz",
    // a loop's plant carries the actuator command u to the sensed output y,
    // in the loop's own units (docs/control.md)
    "_y_per_u",
    "_u_per_y",
    "_m_per_n",
    "_rad_s",
    "_m_s",
    "_n_m",
    "_n_per_m",
    "_n_per_v",
    "_v_per_m",
    "_f_per_m",
    "_f_per_m2",
    "_n_s_per_m",
    "_n_m_per_rad",
    "_rad_per_m",
    "_w_per_k",
    "_w_per_m_k",
    "_kg_m3",
    "_kg_m2",
    "_per_k",
    "_j_per_kg_k",
    "_pa_per_m",
    "_rad_per_rthz",
    "_per_s",
    "_per_kg",
];

/// Keys of numbers without a unit suffix, each with where it may appear
/// (`schema` or `schema/Definition`; empty: everywhere) and the reason it
/// has none: a dimensionless quantity (a ratio, a loss angle, a Q, a count)
/// or a number whose unit the output states another way.
const DIMENSIONLESS: &[(&str, &[&str], &str)] = &[
    ("index", &[], "a count"),
    ("count", &[], "a count"),
    ("n_elements", &[], "a count"),
    ("steps", &[], "a count"),
    ("points", &[], "a count of a study's points"),
    ("q", &[], "a quality factor"),
    ("quality_factor", &[], "a quality factor"),
    ("q_open", &[], "a quality factor"),
    ("q_closed", &[], "a quality factor"),
    ("q_parallel_plate", &[], "a quality factor"),
    ("notch_q", &[], "a quality factor"),
    ("q_eq61_as_printed", &[], "thesis eq. 6.1 as printed (a Q whose printed form has no consistent unit)"),
    ("dilution", &[], "a dilution factor"),
    ("loss_angle", &[], "a loss angle"),
    ("loss_bulk", &[], "a loss angle"),
    ("bulk", &[], "a loss angle"),
    ("surface", &[], "a loss angle"),
    ("thermoelastic", &[], "a loss angle"),
    ("hole_loss", &[], "a loss angle"),
    ("hole_loss_budget", &[], "a loss angle"),
    ("total", &["loss", "report-ch2/LossColumns"], "a loss angle (the sum of bulk, surface, thermoelastic)"),
    ("energy_fraction", &[], "a fraction"),
    ("working_stress_fraction", &[], "a fraction"),
    ("fraction_of_breaking", &[], "a fraction"),
    ("safety_factor", &[], "a ratio of strength to stress"),
    ("element_safety_factor", &[], "a ratio of strength to stress"),
    ("element_stress_factor", &[], "a ratio of stresses"),
    ("bending_stress_over_yield", &[], "a ratio of stresses"),
    ("bending_length_over_l", &[], "a ratio of lengths"),
    ("poisson_ratio", &[], "a ratio"),
    ("ratio_vertical_5mm", &[], "a ratio of noises"),
    ("ratio_horizontal_5mm", &[], "a ratio of noises"),
    ("ground_x", &["report/TransferColumns"], "a ratio of displacements (m/m)"),
    ("open_loop_re", &["loop/ClosedLoopColumns"], "L = P H, dimensionless"),
    ("open_loop_im", &["loop/ClosedLoopColumns"], "L = P H, dimensionless"),
    ("open_loop_abs", &["loop/ClosedLoopColumns"], "L = P H, dimensionless"),
    ("sensitivity_re", &["loop/ClosedLoopColumns"], "S = 1/(1+L), dimensionless"),
    ("sensitivity_im", &["loop/ClosedLoopColumns"], "S = 1/(1+L), dimensionless"),
    ("sensitivity_abs", &["loop/ClosedLoopColumns"], "S = 1/(1+L), dimensionless"),
    ("complementary_sensitivity_re", &["loop/ClosedLoopColumns"], "T = L/(1+L), dimensionless"),
    ("complementary_sensitivity_im", &["loop/ClosedLoopColumns"], "T = L/(1+L), dimensionless"),
    ("complementary_sensitivity_abs", &["loop/ClosedLoopColumns"], "T = L/(1+L), dimensionless"),
    ("y_to_x", &[], "an amplitude coupling"),
    ("z_to_x", &[], "an amplitude coupling"),
    ("x", &["report-ch2/Dilution"], "a dilution factor"),
    ("y", &["report-ch2/Dilution"], "a dilution factor"),
    ("x_eq_2_15_as_printed", &["report-ch2/Dilution"], "a dilution factor"),
    ("estimated_rel_error", &[], "a relative error"),
    ("rel_error_bound", &[], "a relative error"),
    ("tolerance", &[], "a relative tolerance"),
    ("min_return_difference", &[], "|1 + L|, dimensionless"),
    ("size", &["field/BoxPoint"], "in actuator widths"),
    ("beam", &[], "a unit vector"),
    ("direction", &["statespace/MemberLoad"], "a unit vector"),
    ("gain", &["filter"], "a filter's gain (dimensionless)"),
    ("dc_gain", &["filter"], "a filter's gain (dimensionless)"),
    ("re", &["filter", "tf", "chain"], "a transfer function in the unit `from`/`to` name (tf), the object's `magnitude_m_per_n` (chain) or none (filter)"),
    ("im", &["filter", "tf", "chain"], "as `re`"),
    ("magnitude", &["tf", "filter"], "as `re`"),
    ("a", &["statespace"], "a matrix of mixed units, rows and columns named by `states`, `inputs`, `outputs`"),
    ("b", &["statespace"], "as `a`"),
    ("c", &["statespace"], "as `a`"),
    ("d", &["statespace"], "as `a`"),
    ("sag", &["statespace"], "[x, y, z, rx, ry, rz] per body: m and rad"),
    ("force", &["statespace/SpringLoad"], "[force, moment]: N and N m"),
    ("actuation_matrix", &[], "a matrix of mixed units, rows and columns named in its description"),
    ("sensing_matrix", &[], "as `actuation_matrix`"),
    ("drive_matrix", &[], "as `actuation_matrix`"),
    ("actuator_gain", &["damping/Coupling"], "the file's actuator gains, as given"),
    ("sensor_gain", &["damping/Coupling"], "the file's sensor gains, as given"),
    ("rms_open", &["damping/Coupling"], "per DOF L, P, Y: m, rad, rad"),
    ("rms_ideal", &["damping/Coupling"], "as `rms_open`"),
    ("rms_mismatched", &["damping/Coupling"], "as `rms_open`"),
    ("setpoint", &["damping/StepSummary"], "in the DOF's unit (m or rad), named by `dof`"),
    ("final_value", &["damping/StepSummary", "simulate-response"], "in the unit of the signal (the DOF's, or the loop file's)"),
    ("peak", &["simulate-response"], "in the loop file's signal unit (docs/control.md)"),
    ("response", &["simulate-response/ResponseSeries"], "in the loop file's signal unit"),
    ("impulse_feedthrough", &["simulate-response"], "in the loop file's signal unit"),
    ("rms_open", &["loop/NoiseResult"], "in the loop file's signal unit"),
    ("rms_closed", &["loop/NoiseResult"], "in the loop file's signal unit"),
    ("rms_error_open", &["loop/NoiseResult"], "in the loop file's signal unit"),
    ("rms_error_closed", &["loop/NoiseResult"], "in the loop file's signal unit"),
    ("rms_velocity_open", &["loop/NoiseResult"], "in the loop file's signal unit per second"),
    ("rms_velocity_closed", &["loop/NoiseResult"], "in the loop file's signal unit per second"),
    ("rms_velocity_error_open", &["loop/NoiseResult"], "in the loop file's signal unit per second"),
    ("rms_velocity_error_closed", &["loop/NoiseResult"], "in the loop file's signal unit per second"),
    ("mean", &["montecarlo/Statistics"], "in the metric's unit"),
    ("std", &["montecarlo/Statistics"], "in the metric's unit"),
    ("min", &["montecarlo/Statistics"], "in the metric's unit"),
    ("max", &["montecarlo/Statistics"], "in the metric's unit"),
    ("percentiles", &["montecarlo/Statistics"], "in the metric's unit"),
    ("thesis_value", &["study-ch4/ClaimOut"], "in the unit of the claim's `unit`"),
    ("gwsus_value", &["study-ch4/ClaimOut"], "in the unit of the claim's `unit`"),
];

/// Dimensional keys still without a unit suffix: (where, key, unit). Listed
/// in docs/conventions.md ("Where the commands still differ"); an entry
/// that no longer occurs fails the test, so the list only shrinks.
const KNOWN_GAPS: &[(&str, &str, &str)] = &[];

/// Whether `(schema, at)` is in a list of `schema` or `schema/Definition`
/// (anywhere inside that definition).
fn within(places: &[&str], schema: &str, at: &str) -> bool {
    places.is_empty()
        || places.iter().any(|p| match p.split_once('/') {
            Some((s, d)) => {
                let def = format!("/$defs/{d}");
                s == schema
                    && at
                        .strip_prefix(&def)
                        .is_some_and(|r| r.is_empty() || r.starts_with('/'))
            }
            None => *p == schema,
        })
}

/// The key rules over a set of schemas: (violations, the [`KNOWN_GAPS`]
/// seen, every name of the enums that name motions).
fn key_violations(
    all: &BTreeMap<String, Value>,
) -> (Vec<String>, BTreeSet<usize>, BTreeSet<String>) {
    let mut props = Vec::new();
    for (n, s) in all.iter() {
        properties(n, s, "", &mut props);
    }
    let mut bad = Vec::new();
    let mut gaps_seen = BTreeSet::new();
    for (n, at, k, v) in &props {
        let defs = all[n]
            .get("$defs")
            .and_then(Value::as_object)
            .cloned()
            .unwrap_or_default();
        // (a) frequencies are `frequency_hz`, times `time_s`
        let lk = k.to_ascii_lowercase();
        if numeric(v, &defs)
            && matches!(
                lk.as_str(),
                "freq"
                    | "f"
                    | "frequency"
                    | "hz"
                    | "f_hz"
                    | "freq_hz"
                    | "frequencies"
                    | "t"
                    | "time"
                    | "t_s"
            )
        {
            bad.push(format!(
                "{n}.json {at}: key {k:?}: use frequency_hz / time_s"
            ));
        }
        // (b) numbers carry a unit suffix or are listed as dimensionless
        if numeric(v, &defs)
            && !UNIT_SUFFIXES.iter().any(|s| k.ends_with(s))
            && !DIMENSIONLESS
                .iter()
                .any(|(d, w, _)| d == k && within(w, n, at))
        {
            match KNOWN_GAPS
                .iter()
                .position(|(w, g, _)| (g == k || *g == "*") && within(&[w], n, at))
            {
                Some(i) => {
                    gaps_seen.insert(i);
                }
                None => bad.push(format!("{n}.json {at}: key {k:?}: no unit suffix")),
            }
        }
    }
    // (c) one motion vocabulary: every enum that names motions uses the
    // names of gwsus::modes::ModeMotion (`axial`, never `stretch`)
    let mut motion_names = BTreeSet::new();
    fn enums(s: &Value, out: &mut Vec<Vec<String>>) {
        match s {
            Value::Object(o) => {
                if let Some(Value::Array(e)) = o.get("enum") {
                    out.push(
                        e.iter()
                            .filter_map(|x| x.as_str().map(String::from))
                            .collect(),
                    );
                }
                if let Some(Value::String(c)) = o.get("const") {
                    out.push(vec![c.clone()]);
                }
                o.values().for_each(|v| enums(v, out));
            }
            Value::Array(a) => a.iter().for_each(|v| enums(v, out)),
            _ => {}
        }
    }
    let mut found = Vec::new();
    for s in all.values() {
        enums(s, &mut found);
    }
    for e in &found {
        if e.iter()
            .any(|x| matches!(x.as_str(), "bending" | "torsion" | "axial" | "stretch"))
        {
            motion_names.extend(e.iter().cloned());
        }
    }
    if motion_names.contains("stretch") {
        bad.push(format!(
            "motion names {motion_names:?}: `stretch` beside `axial`"
        ));
    }
    (bad, gaps_seen, motion_names)
}

#[test]
fn the_same_quantity_has_the_same_key_on_every_command() {
    let (mut bad, gaps_seen, motion_names) = key_violations(&schemas());
    for (i, g) in KNOWN_GAPS.iter().enumerate() {
        if !gaps_seen.contains(&i) {
            bad.push(format!(
                "known gap {g:?} no longer occurs: remove it here and in docs/conventions.md"
            ));
        }
    }
    assert!(
        motion_names.contains("axial") && motion_names.contains("bending"),
        "no motion enum found: {motion_names:?}"
    );
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

/// The key rules reject what they are for: a frequency not called
/// `frequency_hz`, a length without a unit, `stretch` beside `axial`; and
/// pass a dimensionless key of the allow-list.
#[test]
fn the_key_rules_catch_a_bad_schema() {
    let mut all = BTreeMap::new();
    all.insert(
        "a".to_string(),
        serde_json::json!({
            "type": "object",
            "properties": {
                "freq": { "type": "array", "items": { "type": "number" } },
                "length": { "type": "number" },
                "q": { "type": "number" },
                "name": { "type": "string" },
                "motion": { "enum": ["bending", "stretch", "torsion"] }
            }
        }),
    );
    all.insert(
        "b".to_string(),
        serde_json::json!({
            "$defs": { "M": { "enum": ["axial", "bending"] } },
            "properties": { "t": { "$ref": "#/$defs/T" }, "motion": { "$ref": "#/$defs/M" } },
        }),
    );
    let (bad, _, names) = key_violations(&all);
    let has = |s: &str| bad.iter().any(|b| b.contains(s));
    assert!(has("key \"freq\": use frequency_hz"), "{bad:?}");
    assert!(has("key \"length\": no unit suffix"), "{bad:?}");
    assert!(has("`stretch` beside `axial`"), "{bad:?}");
    assert!(!has("\"q\"") && !has("\"name\""), "{bad:?}");
    assert!(names.contains("axial") && names.contains("stretch"));
    // `freq` breaks both rules (a) and (b)
    assert_eq!(bad.len(), 4, "{bad:?}");
}

/// `$ref` resolved within schema `s` (one level: the generators only refer
/// to `#/$defs/NAME`).
fn resolved<'a>(s: &'a Value, v: &'a Value) -> &'a Value {
    match v.get("$ref").and_then(Value::as_str) {
        Some(r) => s
            .pointer(r.trim_start_matches('#'))
            .unwrap_or_else(|| panic!("dangling {r}")),
        None => v,
    }
}

/// Spectra are column arrays (docs/conventions.md "JSON"): no array whose
/// items are objects with one scalar `frequency_hz` each, except lists of
/// things that each have their own frequency (modes, margin crossings,
/// material crossovers), which are not spectra.
#[test]
fn spectra_are_column_arrays_not_rows() {
    const NOT_SPECTRA: &[&str] = &["ModeRow", "ModeJson", "GainMargin", "Crossover"];
    let mut bad = Vec::new();
    let mut lists = 0;
    for (n, s) in &schemas() {
        let mut objects: Vec<(String, &Value)> = vec![("<root>".into(), s)];
        if let Some(Value::Object(d)) = s.get("$defs") {
            objects.extend(d.iter().map(|(k, v)| (k.clone(), v)));
        }
        for (at, o) in objects {
            let Some(Value::Object(props)) = o.get("properties") else {
                continue;
            };
            for (k, p) in props {
                let Some(items) = p.get("items") else {
                    continue;
                };
                let item = resolved(s, items);
                let scalar_f = item
                    .pointer("/properties/frequency_hz/type")
                    .is_some_and(|t| t == "number");
                if !scalar_f {
                    continue;
                }
                lists += 1;
                let name = items
                    .get("$ref")
                    .and_then(Value::as_str)
                    .map(|r| r.trim_start_matches("#/$defs/"))
                    .unwrap_or("");
                if !NOT_SPECTRA.contains(&name) {
                    bad.push(format!(
                        "{n}.json {at}.{k}: rows of {name:?} with a frequency_hz each"
                    ));
                }
            }
        }
    }
    // the mode lists are found, so the walk sees arrays of rows at all
    assert!(lists >= 4, "{lists}");
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

/// Every command that reads a model file prints the same `model` object:
/// `name`, `kind` (one of gwsus::model::ModelKind), `source` and `set`
/// (docs/conventions.md "JSON"); the others print none.
#[test]
fn every_command_with_a_model_prints_the_same_model_object() {
    const NO_MODEL: &[&str] = &[
        "materials",
        "loss",
        "cryo",
        "study-materials",
        "study-ch4",
        "filter",
    ];
    let all = schemas();
    let mut kinds = BTreeSet::new();
    for (n, s) in &all {
        let m = s.pointer("/properties/model");
        if NO_MODEL.contains(&n.as_str()) {
            assert!(m.is_none(), "{n}: a model key without a model file");
            continue;
        }
        let m = resolved(s, m.unwrap_or_else(|| panic!("{n}: no model key")));
        let req: Vec<&str> = m
            .get("required")
            .and_then(Value::as_array)
            .map(|a| a.iter().filter_map(Value::as_str).collect())
            .unwrap_or_default();
        for k in ["name", "kind", "source", "set"] {
            assert!(req.contains(&k), "{n}: model.{k} not required: {m}");
        }
        let ty = |k: &str| {
            let v = resolved(s, m.pointer(&format!("/properties/{k}")).unwrap());
            v.get("type").cloned().unwrap_or(Value::Null)
        };
        assert_eq!(ty("name"), "string", "{n}");
        assert_eq!(ty("source"), "string", "{n}");
        assert_eq!(ty("set"), "array", "{n}");
        let kind = resolved(s, m.pointer("/properties/kind").unwrap());
        let names: BTreeSet<String> = kind
            .get("enum")
            .and_then(Value::as_array)
            .map(|a| {
                a.iter()
                    .filter_map(|x| x.as_str().map(String::from))
                    .collect()
            })
            .or_else(|| {
                kind.get("oneOf").and_then(Value::as_array).map(|a| {
                    a.iter()
                        .filter_map(|x| x.get("const").and_then(Value::as_str).map(String::from))
                        .collect()
                })
            })
            .unwrap_or_default();
        assert!(
            names.contains("assembly") && names.contains("pin"),
            "{n}: kind {kind}"
        );
        kinds.insert(names);
    }
    // one enum everywhere
    assert_eq!(kinds.len(), 1, "{kinds:?}");
}
