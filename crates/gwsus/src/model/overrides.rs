//! `--set PATH=VALUE`: override a value of any TOML model file (assembly
//! models, element files, loop files, electrostatic geometries, the
//! chapter-2 suspension) without editing it.
//!
//! PATH walks tables by key. In an array of tables (`element`, `body`,
//! `spring`, `material`, `section`, `stage` ...) a segment selects the entry
//! whose `name` matches, or the entry at a 1-based index; an array with one
//! entry is walked through. If a key is not found where the path says, the
//! rest of the path is searched for below it, and must be found exactly
//! once: `element.ribbon.thickness` finds
//! `element[name = "ribbon"].section[1].ribbon.thickness`. A path that is
//! nowhere in the file is added at its literal place when everything but its
//! last key exists (a default left out of the file, `model.elements`); the
//! file's own schema then rejects a misspelt key by name.
//!
//! VALUE is a TOML value (`4.2`, `"50 um"`, `[1, 0, 0]`, `true`); anything
//! that does not parse as one is taken as a string (`50 um`, `exact`).

/// A `--set` that cannot be applied.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("--set {path}: {reason}")]
pub struct OverrideError {
    /// The PATH as given (or the whole argument if it has no `=`).
    pub path: String,
    /// What is wrong.
    pub reason: String,
}

fn err(path: &str, reason: impl Into<String>) -> OverrideError {
    OverrideError {
        path: path.to_string(),
        reason: reason.into(),
    }
}

/// Split a `PATH=VALUE` argument (spaces around either are trimmed).
pub fn parse_set(arg: &str) -> Result<(String, String), OverrideError> {
    let (k, v) = arg.split_once('=').ok_or_else(|| {
        err(
            arg,
            "expected PATH=VALUE, e.g. element.ribbon.thickness=\"50 um\"",
        )
    })?;
    let k = k.trim();
    let segs = path_segments(k).ok_or_else(|| {
        err(
            arg,
            "the path is empty, has an empty segment or an unclosed `[`; \
             write it as errors print it (section[1].ribbon.thickness) or with dots (section.1.ribbon.thickness)",
        )
    })?;
    Ok((segs.join("."), v.trim().to_string()))
}

/// The segments of a PATH, as errors print it (`element.w.section[2].fibre`)
/// or with dots only (`element.w.section.2.fibre`): `a[b]` is `a.b`.
/// `None` for an empty path, an empty segment or unbalanced brackets.
pub fn path_segments(path: &str) -> Option<Vec<String>> {
    let mut segs = Vec::new();
    for part in path.split('.') {
        let (head, mut rest) = match part.find('[') {
            Some(i) => (&part[..i], &part[i..]),
            None => (part, ""),
        };
        if head.is_empty() || head.contains(']') {
            return None;
        }
        segs.push(head.trim().to_string());
        while !rest.is_empty() {
            let inner = rest.strip_prefix('[')?;
            let close = inner.find(']')?;
            let idx = inner[..close].trim().trim_matches('"');
            if idx.is_empty() {
                return None;
            }
            segs.push(idx.to_string());
            rest = &inner[close + 1..];
        }
    }
    if segs.iter().any(|s| s.is_empty()) {
        return None;
    }
    Some(segs)
}

/// Split every `PATH=VALUE` argument.
pub fn parse_sets(args: &[String]) -> Result<Vec<(String, String)>, OverrideError> {
    args.iter().map(|a| parse_set(a)).collect()
}

/// The TOML value of a `--set` VALUE: a TOML value if it parses as one,
/// else the bare text as a string.
pub fn parse_value(value: &str) -> toml::Value {
    format!("v = {value}")
        .parse::<toml::Table>()
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| toml::Value::String(value.trim().trim_matches('"').to_string()))
}

/// Apply `(PATH, VALUE)` overrides to TOML text and return the new text.
/// Errors name the path; a text that is not TOML is an error naming the
/// parse failure (with `path` empty).
pub fn apply(text: &str, sets: &[(String, String)]) -> Result<String, OverrideError> {
    if sets.is_empty() {
        return Ok(text.to_string());
    }
    let mut root = toml::Value::Table(
        text.parse::<toml::Table>()
            .map_err(|e| err("", format!("the file is not valid TOML: {e}")))?,
    );
    let values: Vec<(String, toml::Value)> = sets
        .iter()
        .map(|(p, v)| (p.clone(), parse_value(v)))
        .collect();
    apply_values(&mut root, &values)?;
    toml::to_string(&root).map_err(|e| err("", e.to_string()))
}

/// [`apply`] on a parsed file with values that are already TOML values:
/// the same rules without the text round trip (a study builds many
/// variants of one file). PATHs are dotted (`a.b.1.c`, as [`parse_set`]
/// returns them).
pub fn apply_values(
    root: &mut toml::Value,
    sets: &[(String, toml::Value)],
) -> Result<(), OverrideError> {
    for (path, v) in sets {
        let segs: Vec<&str> = path.split('.').collect();
        if !set_path(root, &segs, v).map_err(|r| err(path, r))? && !insert_literal(root, &segs, v) {
            return Err(err(path, "no such field in the file"));
        }
    }
    Ok(())
}

/// `--set PATH=VALUE` arguments applied to the text of a file of schema
/// `T`: [`parse_sets`], then [`apply`]; where the result no longer reads as
/// a `T` but the file itself did, the error is [`blame`]'s, naming the
/// `--set` that broke it (not a line of the rewritten text).
pub fn apply_checked<T: serde::de::DeserializeOwned>(
    text: &str,
    sets: &[String],
) -> Result<String, OverrideError> {
    let pairs = parse_sets(sets)?;
    let out = apply(text, &pairs)?;
    if !pairs.is_empty() && toml::from_str::<T>(&out).is_err() {
        if let Some(e) = blame::<T>(text, &pairs) {
            return Err(e);
        }
    }
    Ok(out)
}

/// Which `--set` makes `text` stop deserialising as a `T`: the first one
/// that breaks it, as an error naming that `--set` and the schema's
/// complaint without a position in the rewritten text (which the user never
/// saw). `None` if the text itself does not deserialise (its own error,
/// with its own line, is then the one to report) or if every set is fine.
pub fn blame<T: serde::de::DeserializeOwned>(
    text: &str,
    sets: &[(String, String)],
) -> Option<OverrideError> {
    toml::from_str::<T>(text).ok()?;
    for k in 1..=sets.len() {
        let t = apply(text, &sets[..k]).ok()?;
        if let Err(e) = toml::from_str::<T>(&t) {
            let (path, value) = &sets[k - 1];
            return Some(err(
                &format!("{path}={value}"),
                format!("{} (after this override)", e.message()),
            ));
        }
    }
    None
}

/// The value a `--set PATH` would replace in a parsed file (the same rules
/// as [`apply_values`]: by name or 1-based index in arrays of tables, a
/// unique search below a missing key). `Ok(None)` if the path is nowhere
/// in the file; an error if it is ambiguous.
pub fn get_value<'a>(
    root: &'a toml::Value,
    path: &str,
) -> Result<Option<&'a toml::Value>, OverrideError> {
    let segs: Vec<&str> = path.split('.').collect();
    get_path(root, &segs).map_err(|r| err(path, r))
}

fn get_path<'a>(node: &'a toml::Value, segs: &[&str]) -> Result<Option<&'a toml::Value>, String> {
    let Some((first, rest)) = segs.split_first() else {
        return Ok(Some(node));
    };
    match node {
        toml::Value::Table(t) => {
            if let Some(c) = t.get(*first) {
                return get_path(c, rest);
            }
            let mut hit = None;
            for child in t.values() {
                if matches!(child, toml::Value::Table(_) | toml::Value::Array(_)) {
                    if let Some(v) = get_path(child, segs)? {
                        if hit.is_some() {
                            return Err("ambiguous: give the full path".into());
                        }
                        hit = Some(v);
                    }
                }
            }
            Ok(hit)
        }
        toml::Value::Array(a) => match array_index(a, first) {
            Some(i) => get_path(&a[i], rest),
            None if a.len() == 1 => get_path(&a[0], segs),
            None => Ok(None),
        },
        _ => Ok(None),
    }
}

/// Find `segs` at or below `node` and set it; Ok(false) if absent, Err if
/// the path is ambiguous.
fn set_path(node: &mut toml::Value, segs: &[&str], v: &toml::Value) -> Result<bool, String> {
    let Some((first, rest)) = segs.split_first() else {
        *node = v.clone();
        return Ok(true);
    };
    match node {
        toml::Value::Table(t) => {
            if t.contains_key(*first) {
                if rest.is_empty() {
                    t.insert(first.to_string(), v.clone());
                    return Ok(true);
                }
                return set_path(t.get_mut(*first).expect("present"), rest, v);
            }
            // search below for the path, uniquely
            let mut hits = 0;
            let keys: Vec<String> = t.keys().cloned().collect();
            for k in keys {
                let child = t.get_mut(&k).expect("present");
                if matches!(child, toml::Value::Table(_) | toml::Value::Array(_)) {
                    let mut trial = child.clone();
                    if set_path(&mut trial, segs, v)? {
                        hits += 1;
                        *child = trial;
                    }
                }
            }
            if hits > 1 {
                return Err("ambiguous: give the full path".into());
            }
            Ok(hits == 1)
        }
        toml::Value::Array(a) => match array_index(a, first) {
            Some(i) => set_path(&mut a[i], rest, v),
            // an array with one entry (a single section) is walked through
            None if a.len() == 1 => set_path(&mut a[0], segs, v),
            None => Ok(false),
        },
        _ => Ok(false),
    }
}

/// The entry of an array of tables named `seg`, or at 1-based index `seg`.
fn array_index(a: &[toml::Value], seg: &str) -> Option<usize> {
    a.iter()
        .position(|e| e.get("name").and_then(|n| n.as_str()) == Some(seg))
        .or_else(|| {
            seg.parse::<usize>()
                .ok()
                .filter(|i| *i >= 1 && *i <= a.len())
                .map(|i| i - 1)
        })
}

/// Add the last key of `segs` where the rest of the path exists literally.
fn insert_literal(node: &mut toml::Value, segs: &[&str], v: &toml::Value) -> bool {
    let Some((last, parents)) = segs.split_last() else {
        return false;
    };
    let mut cur = node;
    for s in parents {
        cur = match cur {
            toml::Value::Table(t) => match t.get_mut(*s) {
                Some(c) => c,
                None => return false,
            },
            toml::Value::Array(a) => match array_index(a, s) {
                Some(i) => &mut a[i],
                None => return false,
            },
            _ => return false,
        };
    }
    match cur {
        toml::Value::Table(t) => {
            t.insert(last.to_string(), v.clone());
            true
        }
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = r#"
[model]
name = "m"
[[element]]
name = "ribbon"
section = [ { length = "300 mm", ribbon = { thickness = "25 um", width = "3 mm" } } ]
[[element]]
name = "fibre"
section = [ { length = "1 m", fibre = { radius = "200 um" } }, { length = "2 m", fibre = { radius = "300 um" } } ]
"#;

    fn get(text: &str, f: impl Fn(&toml::Table) -> Option<toml::Value>) -> toml::Value {
        f(&text.parse::<toml::Table>().unwrap()).unwrap()
    }

    #[test]
    fn paths_by_name_index_and_search() {
        let sets = [
            ("element.ribbon.thickness".into(), "\"50 um\"".into()),
            (
                "element.fibre.section.2.fibre.radius".into(),
                "400 um".into(),
            ),
            ("model.elements".into(), "massless".into()),
        ];
        let t = apply(TEXT, &sets).unwrap();
        let thick = get(&t, |d| {
            d["element"].as_array()?[0]["section"].as_array()?[0]["ribbon"]
                .get("thickness")
                .cloned()
        });
        assert_eq!(thick.as_str(), Some("50 um"));
        let r = get(&t, |d| {
            d["element"].as_array()?[1]["section"].as_array()?[1]["fibre"]
                .get("radius")
                .cloned()
        });
        assert_eq!(r.as_str(), Some("400 um"));
        // the untouched first fibre section keeps its value
        let r1 = get(&t, |d| {
            d["element"].as_array()?[1]["section"].as_array()?[0]["fibre"]
                .get("radius")
                .cloned()
        });
        assert_eq!(r1.as_str(), Some("200 um"));
        let e = get(&t, |d| d["model"].get("elements").cloned());
        assert_eq!(e.as_str(), Some("massless"));
    }

    #[test]
    fn bad_sets_are_errors_naming_the_path() {
        let two = "[plant]\ngain = 1\n[controller]\ngain = 2\n";
        let e = apply(two, &[("gain".into(), "3".into())]).unwrap_err();
        assert!(e.to_string().contains("ambiguous"), "{e}");
        assert!(apply(two, &[("controller.gain".into(), "3".into())])
            .unwrap()
            .contains("gain = 3"));
        let e = apply(TEXT, &[("nowhere.x".into(), "1".into())]).unwrap_err();
        assert_eq!(e.path, "nowhere.x");
        assert!(parse_set("novalue").is_err());
        assert!(parse_set("a..b=1").is_err());
        assert_eq!(
            parse_set(" a.b = \"3 mm\" ").unwrap(),
            ("a.b".into(), "\"3 mm\"".into())
        );
        assert!(apply("not = toml = ", &[("a".into(), "1".into())]).is_err());
    }

    #[test]
    fn bracket_paths_are_dotted_paths() {
        assert_eq!(
            parse_set("element.fibre.section[2].fibre.radius=\"1 mm\"").unwrap(),
            parse_set("element.fibre.section.2.fibre.radius=\"1 mm\"").unwrap()
        );
        assert_eq!(
            path_segments("element[fibre].section[2]").unwrap(),
            ["element", "fibre", "section", "2"]
        );
        let a = apply(
            TEXT,
            &[parse_set("element.fibre.section[2].fibre.radius=\"1 mm\"").unwrap()],
        )
        .unwrap();
        let t: toml::Table = a.parse().unwrap();
        let r = &t["element"][1]["section"][1]["fibre"]["radius"];
        assert_eq!(r.as_str(), Some("1 mm"));
        for bad in ["a[", "a[]", "a]b", "[1]", "a..b", "a[1]x"] {
            assert!(parse_set(&format!("{bad}=1")).is_err(), "{bad}");
        }
    }

    #[test]
    fn values_are_toml_or_strings() {
        assert_eq!(parse_value("4.2").as_float(), Some(4.2));
        assert_eq!(
            parse_value("[1, 0, 0]").as_array().map(|a| a.len()),
            Some(3)
        );
        assert_eq!(parse_value("25 um").as_str(), Some("25 um"));
        assert_eq!(parse_value("exact").as_str(), Some("exact"));
    }
}
