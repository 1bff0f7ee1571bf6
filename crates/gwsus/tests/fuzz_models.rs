//! The mutation harness of issue 15 (item 8): every example model file
//! (assemblies, the 1-D chain, elements, control loops, mirror stops,
//! contact pins, field problems, actuators and local damping) mutated one
//! field at a time, in the
//! issue's classes - deleted, zeroed, negated, NaN, infinity, 1e300, 1e-300,
//! a wrong unit (or an unknown name), a wrong type, duplicated (array
//! entries), an unknown key - then parsed and analysed through the library
//! under a per-case time budget.
//!
//! Each case must end in one of two ways: a result whose numbers are all
//! finite, or an error whose message names a field (a key of the mutated
//! path, the name of the table entry it is in, or the file's line shown by
//! the TOML reader). A panic, a case over the budget, a non-finite number
//! in a result or an error naming nothing fails the test, and the failing
//! cases are printed with their file, path and mutation.
//!
//! CI runs a fixed-seed sample: `GWSUS_FUZZ_CASES` cases (default 300),
//! drawn with `GWSUS_FUZZ_SEED` (default 20261220). Run it long with
//! `GWSUS_FUZZ_CASES=all` (every case, about 9000) or a larger count and
//! another seed (docs/reliability.md). `GWSUS_FUZZ_BUDGET_S` sets the
//! per-case budget (default 20 s in the debug test profile), and
//! `GWSUS_FUZZ_ONLY` keeps the files whose path contains it (e.g.
//! `electrostatic`).
//!
//! Regressions it found are kept as named tests at the end of this file.

use gwsus::material::MaterialDb;
use gwsus::model::assembly::load_model;
use gwsus::model::chain::ChainFile;
use gwsus::model::element::ElementFile;
use gwsus::model::esd::EsdFile;
use gwsus::model::field::FieldFile;
use gwsus::model::loopfile::LoopSpec;
use gwsus::modes::ModeOptions;
use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::{Duration, Instant};
use toml::Value;

#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    Assembly,
    Element,
    Loop,
    /// A 1-D chain file (`gwsus chain`).
    Chain,
    /// A contact-pin file (`gwsus pin`).
    Pin,
    /// A field-problem file (`gwsus field`).
    Field,
    /// An actuator file (`gwsus esd`).
    Esd,
    /// A local-damping file (`gwsus damping`).
    Damping,
    /// A mirror-stop file (`gwsus simulate`).
    MirrorStop,
}

#[derive(Clone, Debug)]
enum Seg {
    Key(String),
    Index(usize),
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Mutation {
    Delete,
    Zero,
    Negate,
    Nan,
    Inf,
    Huge,
    Tiny,
    WrongUnit,
    WrongType,
    Duplicate,
    UnknownKey,
}

const ALL: [Mutation; 11] = [
    Mutation::Delete,
    Mutation::Zero,
    Mutation::Negate,
    Mutation::Nan,
    Mutation::Inf,
    Mutation::Huge,
    Mutation::Tiny,
    Mutation::WrongUnit,
    Mutation::WrongType,
    Mutation::Duplicate,
    Mutation::UnknownKey,
];

#[derive(Clone, Debug)]
struct Case {
    kind: Kind,
    file: PathBuf,
    path: Vec<Seg>,
    mutation: Mutation,
}

fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

fn files() -> Vec<(Kind, PathBuf)> {
    let mut v = vec![];
    for (dir, kind) in [
        ("assembly", Kind::Assembly),
        ("elements", Kind::Element),
        ("control", Kind::Loop),
        ("pin", Kind::Pin),
        ("electrostatic", Kind::Field),
    ] {
        let mut fs: Vec<PathBuf> = std::fs::read_dir(examples().join(dir))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|x| x == "toml"))
            // bad_*.toml are invalid on purpose (checked by their own test)
            .filter(|p| !p.file_name().unwrap().to_string_lossy().starts_with("bad_"))
            .collect();
        fs.sort();
        v.extend(fs.into_iter().map(|p| {
            let text = std::fs::read_to_string(&p).unwrap_or_default();
            let root: Value = toml::from_str(&text).unwrap_or(Value::Integer(0));
            let has = |k: &str| root.get(k).is_some();
            // the 1-D chain file lives with the assemblies; actuator and
            // damping files with the field problems
            let kind = if has("stage") {
                Kind::Chain
            } else if kind == Kind::Loop && has("mirror_stop") {
                Kind::MirrorStop
            } else if kind == Kind::Field && has("capacitance") {
                Kind::Esd
            } else if kind == Kind::Field && has("model") {
                Kind::Damping
            } else {
                kind
            };
            (kind, p)
        }));
    }
    v
}

fn path_text(path: &[Seg]) -> String {
    let mut s = String::new();
    for p in path {
        match p {
            Seg::Key(k) => {
                if !s.is_empty() {
                    s.push('.');
                }
                s.push_str(k);
            }
            Seg::Index(i) => s.push_str(&format!("[{i}]")),
        }
    }
    s
}

/// Every node of a document: tables, arrays and leaves, by path.
fn nodes(v: &Value, path: &mut Vec<Seg>, out: &mut Vec<(Vec<Seg>, Value)>) {
    out.push((path.clone(), v.clone()));
    match v {
        Value::Table(t) => {
            for (k, x) in t {
                path.push(Seg::Key(k.clone()));
                nodes(x, path, out);
                path.pop();
            }
        }
        Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                path.push(Seg::Index(i));
                nodes(x, path, out);
                path.pop();
            }
        }
        _ => {}
    }
}

/// `"25 um"` as (25, "um").
fn number_with_unit(s: &str) -> Option<(f64, String)> {
    let s = s.trim();
    let (num, unit) = match s.find(' ') {
        Some(i) => (&s[..i], s[i + 1..].trim()),
        None => (s, ""),
    };
    num.parse::<f64>().ok().map(|x| (x, unit.to_string()))
}

/// The mutated node, or None where the class does not apply.
fn mutate_value(v: &Value, m: Mutation) -> Option<Value> {
    use Mutation::*;
    let unit_str = |x: &str, unit: &str| Value::String(format!("{x} {unit}").trim().to_string());
    match v {
        Value::Integer(i) => Some(match m {
            Zero => Value::Integer(0),
            Negate => Value::Integer(i.checked_neg()?),
            Nan => Value::Float(f64::NAN),
            Inf => Value::Float(f64::INFINITY),
            Huge => Value::Float(1e300),
            Tiny => Value::Float(1e-300),
            WrongUnit => Value::String(format!("{i} furlong")),
            WrongType => Value::String("abc".into()),
            _ => return None,
        }),
        Value::Float(x) => Some(match m {
            Zero => Value::Float(0.0),
            Negate => Value::Float(-x),
            Nan => Value::Float(f64::NAN),
            Inf => Value::Float(f64::INFINITY),
            Huge => Value::Float(1e300),
            Tiny => Value::Float(1e-300),
            WrongUnit => Value::String(format!("{x} furlong")),
            WrongType => Value::String("abc".into()),
            _ => return None,
        }),
        Value::String(s) => match number_with_unit(s) {
            Some((x, unit)) => Some(match m {
                Zero => unit_str("0", &unit),
                Negate => unit_str(&format!("{}", -x), &unit),
                Nan => unit_str("nan", &unit),
                Inf => unit_str("inf", &unit),
                Huge => unit_str("1e300", &unit),
                Tiny => unit_str("1e-300", &unit),
                WrongUnit => unit_str(&format!("{x}"), if unit == "kg" { "Hz" } else { "kg" }),
                WrongType => Value::Boolean(true),
                _ => return None,
            }),
            // a name, a type tag, a material, a reference: an unknown one
            None => match m {
                WrongUnit => Some(Value::String("zz-unknown".into())),
                WrongType => Some(Value::Integer(7)),
                _ => None,
            },
        },
        Value::Boolean(_) => match m {
            WrongType => Some(Value::String("yes".into())),
            _ => None,
        },
        Value::Array(a) => match m {
            WrongType => Some(Value::String("abc".into())),
            Duplicate if !a.is_empty() => {
                let mut b = a.clone();
                b.push(a[a.len() - 1].clone());
                Some(Value::Array(b))
            }
            _ => None,
        },
        Value::Table(t) => match m {
            UnknownKey => {
                let mut t = t.clone();
                t.insert("zz_unknown".into(), Value::Integer(1));
                Some(Value::Table(t))
            }
            _ => None,
        },
        Value::Datetime(_) => None,
    }
}

fn node_mut<'a>(root: &'a mut Value, path: &[Seg]) -> Option<&'a mut Value> {
    let mut v = root;
    for p in path {
        v = match (p, v) {
            (Seg::Key(k), Value::Table(t)) => t.get_mut(k)?,
            (Seg::Index(i), Value::Array(a)) => a.get_mut(*i)?,
            _ => return None,
        };
    }
    Some(v)
}

/// The mutated document, or None where the mutation does not apply.
fn apply(root: &Value, path: &[Seg], m: Mutation) -> Option<Value> {
    let mut doc = root.clone();
    if m == Mutation::Delete {
        let (last, parent) = path.split_last()?;
        let parent = node_mut(&mut doc, parent)?;
        match (last, parent) {
            (Seg::Key(k), Value::Table(t)) => {
                t.remove(k)?;
            }
            (Seg::Index(i), Value::Array(a)) => {
                a.remove(*i);
            }
            _ => return None,
        }
        return Some(doc);
    }
    let node = node_mut(&mut doc, path)?;
    *node = mutate_value(node, m)?;
    Some(doc)
}

fn all_cases() -> Vec<(Case, Value)> {
    let mut out = vec![];
    for (kind, file) in files() {
        let text = std::fs::read_to_string(&file).unwrap();
        let root: Value = toml::from_str(&text).unwrap();
        let mut ns = vec![];
        nodes(&root, &mut vec![], &mut ns);
        for (path, v) in ns {
            for m in ALL {
                if mutate_value(&v, m).is_some() || (m == Mutation::Delete && !path.is_empty()) {
                    out.push((
                        Case {
                            kind,
                            file: file.clone(),
                            path: path.clone(),
                            mutation: m,
                        },
                        root.clone(),
                    ));
                }
            }
        }
    }
    out
}

/// splitmix64
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
}

/// Every number of a result, to be checked finite.
type Numbers = Vec<(String, f64)>;

/// Parse and analyse one document of `kind`, relative files read next to
/// `file`. The work is bounded by the analysis limits: modes to 100 Hz,
/// noise at three frequencies, the loop file's own grid. A field file is
/// checked whole ([`FieldFile::check`]: every study point's inputs and mesh
/// size) and then solved with each study list cut to its first entry, and
/// an actuator's `[capacitance.field]` with its first three gaps (a table
/// needs three), since every
/// field solve takes about a second in the debug test profile.
fn run(kind: Kind, file: &Path, text: &str) -> Result<Numbers, String> {
    let mut n: Numbers = vec![];
    match kind {
        Kind::Assembly => {
            let asm = load_model(text).map_err(|e| e.to_string())?.assembly;
            for m in asm.modes(100.0).map_err(|e| e.to_string())? {
                n.push((format!("mode {} frequency_hz", m.index), m.frequency_hz));
                n.push((format!("mode {} energy", m.index), m.energy_fraction));
                for (k, x) in [("loss", m.loss_angle), ("q", m.q), ("dilution", m.dilution)] {
                    if let Some(x) = x {
                        n.push((format!("mode {} {k}", m.index), x));
                    }
                }
            }
            if asm.readout().is_some() {
                let noise = asm
                    .thermal_noise_total(&[1.0, 10.0, 100.0])
                    .map_err(|e| e.to_string())?;
                n.extend(noise.into_iter().map(|x| ("noise".to_string(), x)));
            }
        }
        Kind::Pin => {
            let r = gwsus::model::pin::PinFile::from_toml(text)
                .and_then(|f| f.to_model())
                .map_err(|e| e.to_string())?
                .design
                .solve()
                .map_err(|e| e.to_string())?;
            for (k, v) in r.contact_forces_n.iter().zip(&r.contact_areas_m2) {
                n.push(("contact force_n".into(), *k));
                n.push(("contact area_m2".into(), *v));
            }
            for (k, v) in [
                ("element_tension_n", r.element_tension_n),
                ("max_bending_stress_pa", r.max_bending_stress_pa),
                ("end_deflection_m", r.end_deflection_m()),
                ("load_deflection_m", r.load_deflection_m),
                ("element_stress_factor", r.element_stress_factor),
            ] {
                n.push((k.into(), v));
            }
            n.extend(
                r.element_stress_pa
                    .map(|x| ("element_stress_pa".to_string(), x)),
            );
            n.extend(
                r.element_safety_factor
                    .map(|x| ("element_safety_factor".to_string(), x)),
            );
        }
        Kind::Chain => {
            let chain = ChainFile::parse(text)
                .and_then(|f| f.build())
                .map_err(|e| e.to_string())?;
            let r = chain
                .response(&[1.0, 10.0, 100.0])
                .map_err(|e| e.to_string())?;
            for (k, v) in [("h_tf", &r.h_tf), ("v_tf", &r.v_tf)] {
                n.extend(
                    v.iter()
                        .flat_map(|c| [(k.to_string(), c.re), (k.to_string(), c.im)]),
                );
            }
            n.extend(r.noise.iter().map(|&x| ("noise".to_string(), x)));
        }
        Kind::Element => {
            let p = ElementFile::parse(text)
                .and_then(|f| f.problem(&MaterialDb::embedded()))
                .map_err(|e| e.to_string())?;
            let modes = p
                .modes(&ModeOptions {
                    f_max_hz: 200.0,
                    ..Default::default()
                })
                .map_err(|e| e.to_string())?;
            for m in modes.modes {
                n.push((format!("mode {} frequency_hz", m.index), m.frequency_hz));
                n.push((format!("mode {} loss", m.index), m.loss_angle));
                n.push((format!("mode {} dilution", m.index), m.dilution));
            }
        }
        Kind::Field => {
            let mut f = FieldFile::parse(text).map_err(|e| e.to_string())?;
            f.check().map_err(|e| e.to_string())?;
            if let Some(st) = &mut f.study {
                if let Some(v) = st.box_sizes.as_mut() {
                    v.truncate(1);
                }
                if let Some(v) = st.distances.as_mut() {
                    v.truncate(1);
                }
                if let Some(w) = &mut st.width_sweep {
                    w.widths.truncate(1);
                    w.distances.truncate(1);
                }
            }
            let r = f
                .evaluate("fuzz", &|_| ())
                .map_err(|e| e.to_string())?
                .report;
            n.extend(report_numbers(&r));
        }
        Kind::Esd => {
            let mut f = EsdFile::parse(text).map_err(|e| e.to_string())?;
            if let gwsus::model::esd::CapacitanceSpec::Field { gaps, .. } = &mut f.capacitance {
                gaps.truncate(3);
            }
            let field_text = match f.field_file() {
                Some(rel) => Some(
                    std::fs::read_to_string(file.parent().unwrap().join(rel))
                        .map_err(|e| format!("capacitance.field.file: {e}"))?,
                ),
                None => None,
            };
            let r = f
                .evaluate("fuzz", field_text.as_deref(), &|_| ())
                .map_err(|e| e.to_string())?;
            n.extend(report_numbers(&r));
        }
        Kind::Damping => {
            use gwsus::study::damping::DampingSystem;
            let spec = gwsus::model::damping::parse(text).map_err(|e| e.to_string())?;
            let model = std::fs::read_to_string(file.parent().unwrap().join(&spec.model))
                .map_err(|e| format!("model: {e}"))?;
            let asm = load_model(&model).map_err(|e| e.to_string())?.assembly;
            let r = DampingSystem::from_assembly(&asm, &spec)
                .and_then(|s| s.analyse(&spec))
                .map_err(|e| e.to_string())?;
            n.extend(report_numbers(&r));
        }
        Kind::MirrorStop => {
            let r = gwsus::model::simulate::SimulationFile::from_toml(text)
                .and_then(|f| f.run(Default::default()))
                .map_err(|e| e.to_string())?;
            let tr = &r.trajectory;
            for (k, v) in [
                ("travel_m", tr.travel_m),
                ("peak_force_n", tr.peak_force_n),
                ("peak_force_time_s", tr.peak_force_time_s),
                ("dt_s", r.dt_s),
                ("t_end_s", r.t_end_s),
            ] {
                n.push((k.into(), v));
            }
            n.extend(tr.stop_time_s.map(|t| ("stop_time_s".to_string(), t)));
            for (k, v) in [
                ("position_m", &tr.x_m),
                ("velocity_m_s", &tr.v_m_s),
                ("force_n", &tr.force_n),
            ] {
                n.extend(v.iter().map(|&x| (k.to_string(), x)));
            }
        }
        Kind::Loop => {
            let dir = file.parent().unwrap().to_path_buf();
            let read = move |rel: &str| {
                std::fs::read_to_string(dir.join(rel)).map_err(|e| {
                    gwsus::control::ControlError::Data {
                        what: format!("{rel}: {e}"),
                    }
                })
            };
            let spec = LoopSpec::from_toml(text).map_err(|e| e.to_string())?;
            let r = spec.run(&read).map_err(|e| e.to_string())?;
            for (k, v) in [("plant", &r.plant), ("open_loop", &r.open_loop)] {
                n.extend(
                    v.iter()
                        .flat_map(|c| [(k.to_string(), c.re), (k.to_string(), c.im)]),
                );
            }
            for c in &r.analysis.crossings {
                n.push(("ugf_hz".into(), c.ugf_hz));
                n.push(("phase_margin_deg".into(), c.phase_margin_deg));
            }
            for x in &r.noises {
                let name = format!("noise {}", x.name);
                for v in [&x.open_asd, &x.closed_asd, &x.open_rms, &x.closed_rms] {
                    n.extend(v.iter().map(|&y| (name.clone(), y)));
                }
                n.push((name.clone(), x.rms_closed));
                n.push((name.clone(), x.rms_velocity_closed));
            }
        }
    }
    Ok(n)
}

/// Every number of a serialised result by its key path. TOML, unlike
/// JSON, keeps NaN and infinities as numbers and leaves out `None`, so a
/// non-finite float cannot hide as an absent value.
fn report_numbers(r: &impl serde::Serialize) -> Numbers {
    fn walk(v: &Value, key: &str, out: &mut Numbers) {
        match v {
            Value::Float(x) => out.push((key.to_string(), *x)),
            Value::Integer(i) => out.push((key.to_string(), *i as f64)),
            Value::Array(a) => a.iter().for_each(|x| walk(x, key, out)),
            Value::Table(t) => t
                .iter()
                .for_each(|(k, x)| walk(x, &format!("{key}.{k}"), out)),
            _ => {}
        }
    }
    let mut out = vec![];
    match Value::try_from(r) {
        Ok(v) => walk(&v, "", &mut out),
        Err(e) => out.push((format!("report does not serialise: {e}"), f64::NAN)),
    }
    out
}

/// Does the error name the field: a key of the path, the name of a table
/// entry on the path, or the TOML reader's line.
fn names_a_field(msg: &str, root: &Value, path: &[Seg]) -> bool {
    if msg.contains("line ") || msg.contains("zz_unknown") {
        return true;
    }
    let mut v = root;
    for p in path {
        match (p, v) {
            (Seg::Key(k), Value::Table(t)) => {
                if msg.contains(k.as_str()) {
                    return true;
                }
                if let Some(Value::String(name)) = t.get("name") {
                    if msg.contains(name.as_str()) {
                        return true;
                    }
                }
                match t.get(k) {
                    Some(x) => v = x,
                    None => return false,
                }
            }
            (Seg::Index(i), Value::Array(a)) => match a.get(*i) {
                Some(x) => v = x,
                None => return false,
            },
            _ => return false,
        }
    }
    if let Value::Table(t) = v {
        if let Some(Value::String(name)) = t.get("name") {
            return msg.contains(name.as_str());
        }
    }
    false
}

#[derive(Debug)]
enum Outcome {
    Finite,
    CleanError,
    Panic(String),
    Hang,
    NonFinite(String),
    Unnamed(String),
}

fn run_case(case: &Case, root: &Value, budget: Duration) -> Option<Outcome> {
    let doc = apply(root, &case.path, case.mutation)?;
    let text = toml::to_string(&doc).ok()?;
    let (tx, rx) = mpsc::channel();
    let (kind, file, t2) = (case.kind, case.file.clone(), text.clone());
    std::thread::spawn(move || {
        let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| run(kind, &file, &t2)));
        let _ = tx.send(r);
    });
    Some(match rx.recv_timeout(budget) {
        Err(_) => Outcome::Hang,
        Ok(Err(p)) => Outcome::Panic(
            p.downcast_ref::<String>()
                .cloned()
                .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default(),
        ),
        Ok(Ok(Ok(nums))) => match nums.iter().find(|(_, x)| !x.is_finite()) {
            Some((k, x)) => Outcome::NonFinite(format!("{k} = {x}")),
            None => Outcome::Finite,
        },
        Ok(Ok(Err(msg))) => {
            if names_a_field(&msg, root, &case.path) {
                Outcome::CleanError
            } else {
                Outcome::Unnamed(msg)
            }
        }
    })
}

#[test]
fn mutated_example_files_end_in_a_finite_result_or_a_named_error() {
    let only = std::env::var("GWSUS_FUZZ_ONLY").unwrap_or_default();
    let cases: Vec<_> = all_cases()
        .into_iter()
        .filter(|(c, _)| c.file.to_string_lossy().contains(&only))
        .collect();
    let total = cases.len();
    let want = std::env::var("GWSUS_FUZZ_CASES").unwrap_or_else(|_| "300".into());
    let seed: u64 = std::env::var("GWSUS_FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(20261220);
    let budget = Duration::from_secs_f64(
        std::env::var("GWSUS_FUZZ_BUDGET_S")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(20.0),
    );
    let mut idx: Vec<usize> = (0..total).collect();
    let n = if want == "all" {
        total
    } else {
        want.parse::<usize>()
            .expect("GWSUS_FUZZ_CASES: a count or all")
            .min(total)
    };
    let mut rng = Rng(seed);
    for i in 0..n {
        let j = i + (rng.next() % (total - i) as u64) as usize;
        idx.swap(i, j);
    }
    let start = Instant::now();
    let (mut finite, mut clean, mut skipped) = (0usize, 0usize, 0usize);
    let mut bad: Vec<String> = vec![];
    let (mut panics, mut hangs, mut nonfinite, mut unnamed) = (0, 0, 0, 0);
    let mut slowest = (Duration::ZERO, String::new());
    for &i in &idx[..n] {
        let (case, root) = &cases[i];
        let what = format!(
            "{} {} {:?}",
            case.file
                .strip_prefix(examples())
                .unwrap_or(&case.file)
                .display(),
            path_text(&case.path),
            case.mutation
        );
        let t0 = Instant::now();
        let Some(o) = run_case(case, root, budget) else {
            skipped += 1;
            continue;
        };
        let dt = t0.elapsed();
        if dt > slowest.0 {
            slowest = (dt, what.clone());
        }
        match o {
            Outcome::Finite => finite += 1,
            Outcome::CleanError => clean += 1,
            Outcome::Panic(m) => {
                panics += 1;
                bad.push(format!("PANIC {what}: {m}"));
            }
            Outcome::Hang => {
                hangs += 1;
                bad.push(format!("OVER BUDGET ({budget:?}) {what}"));
            }
            Outcome::NonFinite(m) => {
                nonfinite += 1;
                bad.push(format!("NON-FINITE {what}: {m}"));
            }
            Outcome::Unnamed(m) => {
                unnamed += 1;
                bad.push(format!("UNNAMED ERROR {what}: {m}"));
            }
        }
    }
    eprintln!(
        "fuzz_models: seed {seed}, {n} of {total} cases in {:.1} s: {finite} finite results, {clean} clean errors, {skipped} not applicable; {panics} panics, {hangs} over budget, {nonfinite} non-finite, {unnamed} unnamed errors; slowest {:.2} s ({})",
        start.elapsed().as_secs_f64(),
        slowest.0.as_secs_f64(),
        slowest.1
    );
    for b in &bad {
        eprintln!("  {b}");
    }
    assert!(bad.is_empty(), "{} failing cases (listed above)", bad.len());
}

// ---- regressions the harness found, each kept as a named case ----

#[test]
fn the_deliberately_bad_field_example_is_refused_naming_the_gap() {
    let text = std::fs::read_to_string(examples().join("electrostatic/bad_touching.toml")).unwrap();
    let e = FieldFile::parse(&text)
        .unwrap()
        .check()
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("test_mass.distance") && e.contains("touches"),
        "{e}"
    );
}

/// `filter[1].a` as path segments.
fn parse_path(s: &str) -> Vec<Seg> {
    let mut v = vec![];
    for part in s.split('.') {
        let mut it = part.split('[');
        let key = it.next().unwrap();
        if !key.is_empty() {
            v.push(Seg::Key(key.to_string()));
        }
        for idx in it {
            v.push(Seg::Index(idx.trim_end_matches(']').parse().unwrap()));
        }
    }
    v
}

/// One case by file, path and mutation: it must end in a finite result or
/// an error naming a field, within the budget; returns the outcome.
fn regression(kind: Kind, file: &str, path: &str, mutation: Mutation) -> Outcome {
    let file = examples().join(file);
    let root: Value = toml::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
    let case = Case {
        kind,
        file,
        path: parse_path(path),
        mutation,
    };
    let o = run_case(&case, &root, Duration::from_secs(20)).expect("the mutation applies");
    assert!(
        matches!(o, Outcome::Finite | Outcome::CleanError),
        "{path} {mutation:?}: {o:?}"
    );
    o
}

#[test]
fn regression_lead_lag_ratio_of_1e_minus_300_is_an_error_not_a_hang() {
    regression(
        Kind::Loop,
        "control/yaw.toml",
        "filter[1].a",
        Mutation::Tiny,
    );
}

#[test]
fn regression_a_nan_or_huge_gain_filter_is_an_error_not_a_hang() {
    regression(
        Kind::Loop,
        "control/yaw.toml",
        "filter[0].value",
        Mutation::Nan,
    );
    regression(
        Kind::Loop,
        "control/yaw.toml",
        "filter[0].value",
        Mutation::Huge,
    );
    regression(
        Kind::Loop,
        "control/initial_lock_emphasis.toml",
        "filter[0].value",
        Mutation::Nan,
    );
}

#[test]
fn regression_absurd_plant_and_shaping_poles_name_the_field() {
    for (file, path, m) in [
        (
            "control/local_horizontal.toml",
            "plant.poles_rad_s[2][0]",
            Mutation::Tiny,
        ),
        (
            "control/local_horizontal.toml",
            "plant.poles_rad_s[4][0]",
            Mutation::Huge,
        ),
        (
            "control/local_horizontal.toml",
            "plant.poles_rad_s[5][1]",
            Mutation::Inf,
        ),
        (
            "control/local_horizontal.toml",
            "plant.poles_rad_s[5][0]",
            Mutation::Zero,
        ),
        (
            "control/aigo-suspension-loop.toml",
            "noise[1].shaping.poles_rad_s[6][0]",
            Mutation::Huge,
        ),
        (
            "control/initial_lock.toml",
            "noise[0].shaping.poles_rad_s[8][0]",
            Mutation::Nan,
        ),
    ] {
        regression(Kind::Loop, file, path, m);
    }
}

#[test]
fn regression_an_unknown_asd_file_names_the_noise_and_the_value() {
    regression(
        Kind::Loop,
        "control/local_horizontal.toml",
        "noise[0].asd",
        Mutation::WrongUnit,
    );
}

#[test]
fn regression_geometry_errors_name_the_bodies_at_the_ends() {
    // a deleted element leaves the test mass free: the error names the
    // tables that hold it; a moved body names the body at each end
    regression(
        Kind::Assembly,
        "assembly/quad-like.toml",
        "element[3]",
        Mutation::Delete,
    );
    regression(
        Kind::Assembly,
        "assembly/aigo-chain.toml",
        "body[0].position[2]",
        Mutation::Negate,
    );
    regression(
        Kind::Assembly,
        "assembly/aigo-chain.toml",
        "body[0].position[2]",
        Mutation::Zero,
    );
}

#[test]
fn regression_a_huge_plant_dc_gain_is_an_error_not_a_hang() {
    for file in [
        "control/yaw.toml",
        "control/initial_lock.toml",
        "control/initial_lock_emphasis.toml",
    ] {
        regression(Kind::Loop, file, "plant.dc_gain", Mutation::Huge);
    }
}

#[test]
fn regression_an_improper_open_loop_names_the_filter_chain() {
    // deleting the low-pass leaves more zeros than poles
    regression(
        Kind::Loop,
        "control/initial_lock.toml",
        "filter[1]",
        Mutation::Delete,
    );
    regression(
        Kind::Loop,
        "control/initial_lock_emphasis.toml",
        "filter[1]",
        Mutation::Delete,
    );
}

/// The harness's baseline and the model-file contract: every example, as
/// it is, parses, runs and gives finite numbers (a mutation is only a
/// finding against a file that works).
#[test]
fn every_example_file_runs_to_a_finite_result() {
    for (kind, file) in files() {
        let text = std::fs::read_to_string(&file).unwrap();
        let nums = run(kind, &file, &text).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        // (an element whose first mode lies above the harness's 200 Hz has
        // no numbers; every other kind has some)
        assert!(
            kind == Kind::Element || !nums.is_empty(),
            "{}: no numbers",
            file.display()
        );
        if let Some((k, x)) = nums.iter().find(|(_, x)| !x.is_finite()) {
            panic!("{}: {k} = {x}", file.display());
        }
    }
}

#[test]
fn regression_chain_gravity_coupling_and_temperature_name_the_field() {
    // gravity 0 or negative gave NaN, a coupling of 1e300 an infinite
    // noise; a missing temperature blamed the material
    for (path, m) in [
        ("chain.gravity", Mutation::Zero),
        ("chain.gravity", Mutation::Negate),
        ("chain.vh_coupling", Mutation::Huge),
        ("chain.temperature", Mutation::Delete),
    ] {
        regression(Kind::Chain, "assembly/quad-1d.toml", path, m);
    }
}

/// Found by the harness: a zero or negative hole depth was blamed on
/// `pin.inserted_length` (which defaults to it) instead of `hole.depth`.
#[test]
fn regression_pin_hole_depth_is_named() {
    for m in [Mutation::Zero, Mutation::Negate] {
        regression(Kind::Pin, "pin/aigo_niobium_hook.toml", "hole.depth", m);
    }
}

/// Found by the harness: a set point of inf or NaN was refused as
/// `setpoint` (no table), and a loop gain of 1e300 ran for minutes.
#[test]
fn regression_damping_set_points_and_huge_gains_are_named() {
    for (path, m) in [
        ("time.setpoint_p", Mutation::Inf),
        ("time.setpoint_y", Mutation::Nan),
        ("loop.L.kp", Mutation::Huge),
        ("loop.P.kd", Mutation::Huge),
    ] {
        let o = regression(Kind::Damping, "electrostatic/aigo_damping.toml", path, m);
        assert!(matches!(o, Outcome::CleanError), "{path}: {o:?}");
    }
}

/// Found by the harness: a plant Q of 1e-300 or a quadrant gain of 1e300
/// gave "i w - A singular" with no field named.
#[test]
fn regression_damping_plant_q_and_quadrant_gains_are_named() {
    for (path, m) in [
        ("plant.q", Mutation::Tiny),
        ("quadrants.sensor_gain[0]", Mutation::Huge),
        ("quadrants.actuator_gain[3]", Mutation::Huge),
    ] {
        let o = regression(Kind::Damping, "electrostatic/aigo_damping.toml", path, m);
        assert!(matches!(o, Outcome::CleanError), "{path}: {o:?}");
    }
}

/// Found by the harness: a relative permittivity of 1e-300 reached the
/// solver (a non-positive pivot, no field named, and a 20 s width sweep).
#[test]
fn regression_field_permittivity_below_one_is_named() {
    for file in [
        "electrostatic/thesis_comb.toml",
        "electrostatic/width_sweep.toml",
    ] {
        let o = regression(Kind::Field, file, "substrate.eps_r", Mutation::Tiny);
        assert!(matches!(o, Outcome::CleanError), "{file}: {o:?}");
    }
    let o = regression(
        Kind::Field,
        "electrostatic/thesis_comb.toml",
        "test_mass.eps_r",
        Mutation::Zero,
    );
    assert!(matches!(o, Outcome::CleanError), "{o:?}");
}
