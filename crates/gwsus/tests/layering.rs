//! The layers of ARCHITECTURE.md, checked on the source (issue 11): units,
//! material, section -> element -> assembly (with modes) -> views (noise,
//! isolation, control, electrostatic) -> model (files) -> CLI and Python.
//!
//! Only non-test code counts: a file's text from its first `#[cfg(test)]`
//! on, and files named `tests.rs` or `*_tests.rs`, may use anything.

use std::path::{Path, PathBuf};

fn src() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

/// (path relative to src, non-test text) of every `.rs` file below `dir`.
fn sources(dir: &str) -> Vec<(String, String)> {
    fn walk(p: &Path, out: &mut Vec<PathBuf>) {
        if p.is_dir() {
            for e in std::fs::read_dir(p).unwrap().flatten() {
                walk(&e.path(), out);
            }
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p.to_path_buf());
        }
    }
    let root = src();
    let mut files = Vec::new();
    let base = root.join(dir);
    if base.is_dir() {
        walk(&base, &mut files);
    }
    let single = root.join(format!("{dir}.rs"));
    if single.is_file() {
        files.push(single);
    }
    files.sort();
    files
        .into_iter()
        .filter(|p| {
            let n = p.file_name().unwrap().to_string_lossy();
            n != "tests.rs" && !n.ends_with("_tests.rs")
        })
        .map(|p| {
            let text = std::fs::read_to_string(&p).unwrap();
            let code = match text.find("#[cfg(test)]") {
                Some(i) => text[..i].to_string(),
                None => text,
            };
            (p.strip_prefix(&root).unwrap().display().to_string(), code)
        })
        .collect()
}

fn uses(code: &str, module: &str) -> bool {
    code.lines()
        .filter(|l| !l.trim_start().starts_with("//"))
        .any(|l| {
            l.contains(&format!("crate::{module}::")) || l.contains(&format!("crate::{module};"))
        })
}

#[test]
fn control_takes_its_plant_as_data_not_from_assemblies_or_chains() {
    let bad: Vec<String> = sources("control")
        .into_iter()
        .filter(|(_, c)| uses(c, "assembly") || uses(c, "isolation") || uses(c, "model"))
        .map(|(p, _)| p)
        .collect();
    assert!(
        bad.is_empty(),
        "control imports assembly, isolation or model in {bad:?}; hand it an LTI or a sampled response (the model layer builds plants)"
    );
}

/// Electrostatics is a physics module (fields, actuators, sensors): the
/// local-damping study, which closes loops on an assembly's lumped model,
/// is in the studies layer (`study::damping`, issue 11 item 3).
#[test]
fn electrostatics_sits_below_assemblies_and_control() {
    let bad: Vec<String> = sources("electrostatic")
        .into_iter()
        .filter(|(_, c)| {
            ["assembly", "control", "isolation", "study", "report"]
                .iter()
                .any(|m| uses(c, m))
        })
        .map(|(p, _)| p)
        .collect();
    assert!(
        bad.is_empty(),
        "electrostatic imports a higher layer in {bad:?}"
    );
    assert!(
        sources("study")
            .iter()
            .any(|(p, c)| p.ends_with("damping.rs") && uses(c, "electrostatic")),
        "study::damping not found"
    );
}

#[test]
fn isolation_reports_its_own_errors() {
    // issue 11 item 3: an isolation chain's errors are its own type
    // (`isolation::IsolationError`), not the control module's
    let bad: Vec<String> = sources("isolation")
        .into_iter()
        .filter(|(p, c)| {
            !p.ends_with("error.rs")
                && c.lines()
                    .filter(|l| !l.trim_start().starts_with("//"))
                    .any(|l| l.contains("ControlError"))
        })
        .map(|(p, _)| p)
        .collect();
    assert!(
        bad.is_empty(),
        "isolation returns ControlError in {bad:?}; use isolation::IsolationError"
    );
}

/// The small-matrix module is the bottom layer (issue 11 item 4): every
/// view may use it, it uses none of them.
#[test]
fn linalg_is_the_bottom_layer() {
    let lower = sources("linalg");
    assert!(lower.len() >= 3, "linalg has {} files", lower.len());
    let bad: Vec<String> = lower
        .into_iter()
        .filter(|(_, c)| {
            [
                "element",
                "assembly",
                "control",
                "isolation",
                "electrostatic",
                "noise",
                "model",
                "study",
                "report",
            ]
            .iter()
            .any(|m| uses(c, m))
        })
        .map(|(p, _)| p)
        .collect();
    assert!(bad.is_empty(), "linalg imports a higher layer in {bad:?}");
    // and the assembly's small solvers live there, not in assembly/
    assert!(!std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/src/assembly/linalg.rs"
    ))
    .exists());
}

#[test]
fn physics_modules_do_not_import_the_model_layer() {
    let mut bad = Vec::new();
    for m in [
        "units",
        "material",
        "section",
        "element",
        "dynamics",
        "assembly",
        "modes",
        "noise",
        "isolation",
        "control",
        "electrostatic",
        "freq",
        "linalg",
    ] {
        for (p, c) in sources(m) {
            if uses(&c, "model") {
                bad.push(p);
            }
        }
    }
    assert!(bad.is_empty(), "physics code imports crate::model: {bad:?}");
}

/// File schemas belong in `model/`. `element` and `control` have none left;
/// the others still hold some (issue 11): their counts may only go down.
#[test]
fn file_schemas_leave_the_physics_modules_and_do_not_come_back() {
    let count = |m: &str| -> usize {
        sources(m)
            .iter()
            .map(|(_, c)| {
                c.matches("derive(")
                    .zip(c.split("derive(").skip(1))
                    .filter(|(_, rest)| {
                        rest.split(')').next().unwrap_or("").contains("Deserialize")
                    })
                    .count()
            })
            .sum()
    };
    for (m, most) in [
        ("element", 0),
        ("control", 0),
        ("assembly", 0),
        // the chain, stage and blade schemas are in model/chain.rs,
        // model/isolation.rs and model/assembly.rs
        ("isolation", 0),
        // the damping, field and mesh schemas are in model/damping.rs and
        // model/field.rs (issue 11 item 1)
        ("electrostatic", 0),
        ("material", 7),
        ("noise", 6),
    ] {
        let n = count(m);
        assert!(
            n <= most,
            "{m} derives Deserialize {n} times (at most {most}): file schemas go in src/model/"
        );
    }
    // the unit deserialisers are the model layer's too (model/de.rs)
    for (p, c) in sources("units") {
        assert!(
            !c.contains("impl<'de") && !c.contains("Deserializer"),
            "{p} deserialises: the unit deserialisers go in src/model/de.rs"
        );
    }
    assert!(sources("model")
        .iter()
        .any(|(_, c)| c.contains("Deserialize<'de> for Quantity")));
    // the model layer does hold schemas: the count above is not vacuous
    assert!(
        count("model") >= 30,
        "model/ holds {} schemas",
        count("model")
    );
}

/// Physics takes typed values (issue 11 item 1): no TOML reading outside
/// tests in the physics modules the issue names.
#[test]
fn physics_modules_read_no_toml() {
    let mut bad = Vec::new();
    for m in [
        "element",
        "assembly",
        "control",
        "isolation",
        "electrostatic",
    ] {
        for (p, c) in sources(m) {
            if c.lines()
                .filter(|l| !l.trim_start().starts_with("//"))
                .any(|l| l.contains("toml::"))
            {
                bad.push(p);
            }
        }
    }
    assert!(bad.is_empty(), "physics code reads TOML: {bad:?}");
}

/// An `Assembly` is changed only through its builder (issue 11 item 2): its
/// fields are private, read through accessors (`bodies()`, `members()`,
/// `readout()`, ...); studies of other spots take a readout as an argument.
#[test]
fn assembly_fields_are_private() {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/src/assembly/mod.rs"))
        .unwrap();
    let start = text
        .find("pub struct Assembly {")
        .expect("struct Assembly in assembly/mod.rs");
    let body = &text[start..start + text[start..].find("\n}").unwrap()];
    let public: Vec<&str> = body
        .lines()
        .skip(1)
        .filter(|l| l.trim_start().starts_with("pub "))
        .collect();
    assert!(public.is_empty(), "public fields of Assembly: {public:?}");
    assert!(body.lines().count() > 8, "struct Assembly not found whole");
}

/// One home for modes (issue 11 item 4): the element searches and the
/// assembly's (exact Wittrick-Williams and lumped eigenmodes) are in
/// `src/modes*`; `assembly/` builds D(w) and the lumped K, M but searches
/// no modes itself.
#[test]
fn mode_searches_live_in_the_modes_module() {
    let in_assembly: Vec<String> = sources("assembly")
        .into_iter()
        .filter(|(p, c)| {
            !p.contains("tests")
                && (c.contains("pub fn modes(") || c.contains("fn isolate_and_refine("))
        })
        .map(|(p, _)| p)
        .collect();
    assert!(
        in_assembly.is_empty(),
        "mode searches in assembly/: {in_assembly:?}"
    );
    let modes: String = sources("modes").into_iter().map(|(_, c)| c).collect();
    assert!(
        modes.matches("pub fn modes(").count() >= 2 && modes.contains("fn isolate_and_refine("),
        "the assembly's exact and lumped searches are not in modes/"
    );
}
