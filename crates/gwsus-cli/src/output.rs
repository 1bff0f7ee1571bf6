//! Every file and every JSON document the CLI writes goes through here
//! (docs/reliability.md, "Output safety").
//!
//! [`OutDir`] collects a command's files as temporary files inside the
//! output folder and renames them into place only when the whole set has
//! been written ([`OutDir::commit`]), so a failure half-way leaves the
//! previous results untouched. It refuses file names with a path separator
//! or `..`, refuses to write through a symbolic link (an existing link at a
//! file's place is an error, never followed and never replaced), removes
//! the stale files of an earlier run of the same command (from a manifest
//! it keeps in the folder, and files matching the command's own pattern)
//! and says on stderr what it replaced or removed.
//!
//! [`json_pretty`] and [`json_compact`] serialise with a check that every
//! number is finite, naming the key path of the first that is not, instead
//! of serde_json's silent `null`.

use anyhow::{bail, Context, Result};
use serde::ser::{self, Serialize};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

/// Names starting with this are the writer's own (temporary files,
/// manifests) and are refused as output names.
const OWN_PREFIX: &str = ".gwsus-";

static COUNTER: AtomicUsize = AtomicUsize::new(0);

/// Check an output file name: one path component, no `..`.
pub fn check_name(name: &str) -> Result<()> {
    let bad = name.is_empty()
        || name.contains(['/', '\\', '\0'])
        || name.contains("..")
        || name == "."
        || name.starts_with(OWN_PREFIX)
        || name.len() > 255;
    if bad {
        bail!(
            "refusing to write an output file named {name:?}: a name must be one file name \
             without '/', '\\' or '..' (and not start with {OWN_PREFIX:?}); \
             check the names in the input file"
        );
    }
    Ok(())
}

/// An error if `path` is a symbolic link (dangling or not) or a folder.
fn check_target(path: &Path) -> Result<()> {
    if let Ok(m) = std::fs::symlink_metadata(path) {
        if m.file_type().is_symlink() {
            bail!(
                "refusing to write {}: it is a symbolic link, and gwsus never writes through \
                 links; remove it (or choose another output folder)",
                path.display()
            );
        }
        if m.is_dir() {
            bail!("cannot write {}: it is a folder", path.display());
        }
    }
    Ok(())
}

struct Pending {
    name: String,
    tmp: PathBuf,
}

/// The output folder of one command run: files are written to temporaries
/// and renamed into place by [`OutDir::commit`].
pub struct OutDir {
    dir: PathBuf,
    manifest: Option<String>,
    patterns: Vec<(String, String)>,
    pending: Vec<Pending>,
}

impl OutDir {
    /// Open (creating it if needed) `dir` as the output folder of
    /// `command`; the stale files of that command's last run there are
    /// removed at [`OutDir::commit`].
    pub fn create(dir: &Path, command: &str) -> Result<Self> {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("cannot create output folder {}", dir.display()))?;
        Ok(OutDir {
            dir: dir.to_path_buf(),
            manifest: Some(format!("{OWN_PREFIX}{command}.manifest")),
            patterns: Vec::new(),
            pending: Vec::new(),
        })
    }

    /// Also remove, at commit, files of the folder named `PREFIX*SUFFIX`
    /// with only digits in between (`mode-001.csv`) that this run did not
    /// write: the command's own numbered outputs from an earlier run.
    pub fn stale_numbered(mut self, prefix: &str, suffix: &str) -> Self {
        self.patterns.push((prefix.to_string(), suffix.to_string()));
        self
    }

    /// Write one file at `path` (the user's choice of name, e.g. `noise
    /// --plot FILE`) with `f`, which is given a temporary path in the same
    /// folder to write (plot back-ends open the file themselves); the file
    /// is then renamed into place, created or replaced whole. A link at
    /// `path` is refused as in a folder.
    pub fn write_file_with(path: &Path, f: impl FnOnce(&Path) -> Result<()>) -> Result<()> {
        let mut out = Self::single(path)?;
        let name = file_name(path)?;
        let tmp = out.path(&name)?;
        f(&tmp)?;
        out.commit().map(|_| ())
    }

    fn single(path: &Path) -> Result<Self> {
        let dir = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        if !dir.is_dir() {
            bail!(
                "cannot write {}: the folder {} does not exist",
                path.display(),
                dir.display()
            );
        }
        Ok(OutDir {
            dir,
            manifest: None,
            patterns: Vec::new(),
            pending: Vec::new(),
        })
    }

    /// The output folder.
    #[allow(dead_code)] // part of the writer's API; used by the tests below
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Where `name` will be once committed.
    pub fn final_path(&self, name: &str) -> PathBuf {
        self.dir.join(name)
    }

    /// The final paths of every file written so far, in order.
    pub fn files(&self) -> Vec<PathBuf> {
        self.pending
            .iter()
            .map(|p| self.dir.join(&p.name))
            .collect()
    }

    /// A fresh temporary path in the folder to write `name` to (any
    /// writer may open it); it becomes `DIR/name` at commit. The name is
    /// checked, and an existing link at `DIR/name` is an error now.
    pub fn path(&mut self, name: &str) -> Result<PathBuf> {
        check_name(name)?;
        check_target(&self.final_path(name))?;
        if self.pending.iter().any(|p| p.name == name) {
            bail!("internal: {name} written twice in one run");
        }
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let tmp = self
            .dir
            .join(format!("{OWN_PREFIX}tmp-{}-{n}-{name}", std::process::id()));
        // create_new: never opens an existing file or follows a link.
        std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&tmp)
            .with_context(|| format!("cannot create {}", tmp.display()))?;
        self.pending.push(Pending {
            name: name.to_string(),
            tmp: tmp.clone(),
        });
        Ok(tmp)
    }

    /// Write `data` as `name`; returns the final path.
    pub fn write(&mut self, name: &str, data: impl AsRef<[u8]>) -> Result<PathBuf> {
        let tmp = self.path(name)?;
        std::fs::write(&tmp, data).with_context(|| {
            format!(
                "cannot write {} (as {})",
                self.final_path(name).display(),
                tmp.display()
            )
        })?;
        Ok(self.final_path(name))
    }

    /// Rename every file into place, remove the stale files of the last run
    /// of the command, record this run's files, and say on stderr what was
    /// replaced or removed. Returns the final paths.
    pub fn commit(&mut self) -> Result<Vec<PathBuf>> {
        // Links may have appeared while the command ran: check all first.
        for p in &self.pending {
            check_target(&self.final_path(&p.name))?;
        }
        let mut replaced = Vec::new();
        for p in &self.pending {
            let dest = self.final_path(&p.name);
            if std::fs::symlink_metadata(&dest).is_ok() {
                replaced.push(p.name.clone());
            }
            // rename replaces the entry itself, never a link's target
            std::fs::rename(&p.tmp, &dest)
                .with_context(|| format!("cannot move {} into place", dest.display()))?;
        }
        let written: BTreeSet<String> = self.pending.iter().map(|p| p.name.clone()).collect();
        let files = self.files();
        self.pending.clear();
        let mut removed = Vec::new();
        if let Some(manifest) = &self.manifest {
            let mpath = self.dir.join(manifest);
            let mut candidates: BTreeSet<String> = std::fs::read_to_string(&mpath)
                .map(|t| t.lines().map(str::to_string).collect())
                .unwrap_or_default();
            if !self.patterns.is_empty() {
                if let Ok(rd) = std::fs::read_dir(&self.dir) {
                    for e in rd.flatten() {
                        let name = e.file_name().to_string_lossy().into_owned();
                        let numbered = self.patterns.iter().any(|(pre, suf)| {
                            name.len() > pre.len() + suf.len()
                                && name.starts_with(pre.as_str())
                                && name.ends_with(suf.as_str())
                                && name[pre.len()..name.len() - suf.len()]
                                    .chars()
                                    .all(|c| c.is_ascii_digit())
                        });
                        if numbered {
                            candidates.insert(name);
                        }
                    }
                }
            }
            for name in candidates.difference(&written) {
                if check_name(name).is_err() {
                    continue;
                }
                let p = self.dir.join(name);
                // only regular files; a link is removed itself, never its target
                match std::fs::symlink_metadata(&p) {
                    Ok(m) if m.is_file() || m.file_type().is_symlink() => {
                        std::fs::remove_file(&p)
                            .with_context(|| format!("cannot remove stale {}", p.display()))?;
                        removed.push(name.clone());
                    }
                    _ => {}
                }
            }
            let mut text = String::new();
            for n in &written {
                text.push_str(n);
                text.push('\n');
            }
            let tmp = self.dir.join(format!(
                "{OWN_PREFIX}tmp-{}-{}-manifest",
                std::process::id(),
                COUNTER.fetch_add(1, Ordering::Relaxed)
            ));
            std::fs::write(&tmp, text)
                .and_then(|_| std::fs::rename(&tmp, &mpath))
                .with_context(|| format!("cannot write {}", mpath.display()))?;
        }
        if !replaced.is_empty() {
            eprintln!(
                "note: replaced {} file(s) of an earlier run in {}: {}",
                replaced.len(),
                self.dir.display(),
                replaced.join(", ")
            );
        }
        if !removed.is_empty() {
            eprintln!(
                "note: removed {} stale file(s) of an earlier run from {}: {}",
                removed.len(),
                self.dir.display(),
                removed.join(", ")
            );
        }
        Ok(files)
    }
}

impl Drop for OutDir {
    /// An uncommitted run leaves nothing behind: its temporaries go.
    fn drop(&mut self) {
        for p in &self.pending {
            let _ = std::fs::remove_file(&p.tmp);
        }
    }
}

fn file_name(path: &Path) -> Result<String> {
    path.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .with_context(|| format!("{} is not a file name", path.display()))
}

// ---- JSON with a finite check ----

/// JSON, pretty-printed; an error naming the key path of the first number
/// that is not finite (serde_json would write `null`).
pub fn json_pretty<T: Serialize + ?Sized>(v: &T) -> Result<String> {
    check_finite(v)?;
    Ok(serde_json::to_string_pretty(v)?)
}

/// JSON, pretty-printed with the keys of every object in alphabetical
/// order (through `serde_json::Value`), after the same finite check as
/// [`json_pretty`]: the form of the commands whose documents were built as
/// `serde_json` maps (`filter`, `loop`, `sweep`, `montecarlo`, `optimize`).
pub fn json_pretty_sorted<T: Serialize + ?Sized>(v: &T) -> Result<String> {
    check_finite(v)?;
    Ok(serde_json::to_string_pretty(&serde_json::to_value(v)?)?)
}

/// JSON on one line, with the same check as [`json_pretty`].
pub fn json_compact<T: Serialize + ?Sized>(v: &T) -> Result<String> {
    check_finite(v)?;
    Ok(serde_json::to_string(v)?)
}

/// An error naming the first non-finite number in `v` by its key path
/// (`response[3].mag`).
pub fn check_finite<T: Serialize + ?Sized>(v: &T) -> Result<()> {
    check_finite_at(None, v)
}

fn check_finite_at<T: Serialize + ?Sized>(key: Option<&str>, v: &T) -> Result<()> {
    // the walk is the library's (gwsus::report::finite), shared with the
    // Python bindings, which refuse the same results with the same message
    gwsus::report::finite::check_finite_at(key, v).map_err(anyhow::Error::msg)
}

/// A number for JSON that may legitimately be infinite (a DC gain with a
/// pole at the origin, -inf dB at an exact zero): serialised as the number
/// if finite, else as the string `"inf"` or `"-inf"` (docs/reliability.md).
/// A NaN is serialised as a float, so the finite check still reports it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NumberOrInf(pub f64);

impl Serialize for NumberOrInf {
    fn serialize<S: ser::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        if self.0 == f64::INFINITY {
            s.serialize_str("inf")
        } else if self.0 == f64::NEG_INFINITY {
            s.serialize_str("-inf")
        } else {
            s.serialize_f64(self.0)
        }
    }
}

/// A number, or the string `"inf"` or `"-inf"` (see [`NumberOrInf`]'s
/// `Serialize`).
impl schemars::JsonSchema for NumberOrInf {
    fn schema_name() -> std::borrow::Cow<'static, str> {
        "NumberOrInf".into()
    }
    fn json_schema(_: &mut schemars::SchemaGenerator) -> schemars::Schema {
        schemars::json_schema!({
            "description": "a number, or \"inf\" / \"-inf\" where the value is infinite",
            "anyOf": [{ "type": "number" }, { "enum": ["inf", "-inf"] }]
        })
    }
}

/// Print the library's warnings (implausible material values, ...) on
/// stderr, one `warning: SOURCE: ...` line each. The library returns them
/// and never prints.
pub fn print_warnings(source: &str, warnings: &[String]) {
    for w in warnings {
        eprintln!("warning: {source}: {w}");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(serde::Serialize, schemars::JsonSchema)]
    struct Row {
        f: f64,
        v: Vec<f64>,
    }

    #[test]
    fn json_names_the_first_non_finite_number() {
        let ok = Row {
            f: 1.0,
            v: vec![2.0],
        };
        assert!(json_pretty(&ok).unwrap().contains("\"f\": 1.0"));
        let bad = vec![
            ok,
            Row {
                f: 2.0,
                v: vec![1.0, f64::NAN],
            },
        ];
        let e = json_pretty(&bad).unwrap_err().to_string();
        assert!(e.contains("[1].v[1]") && e.contains("NaN"), "{e}");
        // serde_json's own Value turns a non-finite float into null at
        // construction, so the check has to run on the typed values (the
        // commands' output structs)
        let m = serde_json::json!({"outer": {"x": f64::INFINITY}});
        assert!(json_compact(&m).is_ok());
        #[derive(serde::Serialize)]
        struct Outer {
            a: f64,
            outer: Row,
        }
        let e = json_pretty(&Outer {
            a: 1.0,
            outer: Row {
                f: f64::INFINITY,
                v: vec![],
            },
        })
        .unwrap_err()
        .to_string();
        assert!(e.contains("at outer.f") && e.contains("inf"), "{e}");
        let mut map = std::collections::BTreeMap::new();
        map.insert("gain", f64::NEG_INFINITY);
        let e = json_compact(&map).unwrap_err().to_string();
        assert!(e.contains("at gain") && e.contains("-inf"), "{e}");
        let v = |x: f64| serde_json::to_value(NumberOrInf(x)).unwrap();
        assert_eq!(v(f64::INFINITY), serde_json::json!("inf"));
        assert_eq!(v(-f64::INFINITY), serde_json::json!("-inf"));
        assert_eq!(v(2.5), serde_json::json!(2.5));
        assert!(check_finite(&NumberOrInf(f64::INFINITY)).is_ok());
        let mut g = std::collections::BTreeMap::new();
        g.insert("g", NumberOrInf(f64::NAN));
        let e = json_pretty(&g).unwrap_err().to_string();
        assert!(e.contains("NaN") && e.contains("at g"), "{e}");
    }

    #[test]
    fn names_with_separators_or_dots_are_refused() {
        for bad in [
            "",
            ".",
            "..",
            "a/b",
            "x/../../../escaped.svg",
            "a\\b",
            "..hidden",
            ".gwsus-x",
        ] {
            assert!(check_name(bad).is_err(), "{bad:?}");
        }
        for good in ["noise.csv", "mode-001.csv", "noise_x.svg", ".hidden"] {
            assert!(check_name(good).is_ok(), "{good:?}");
        }
    }

    #[test]
    fn a_failed_run_leaves_the_previous_set() {
        let dir = std::env::temp_dir().join(format!("gwsus-output-test-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let mut out = OutDir::create(&dir, "t").unwrap();
        out.write("a.csv", "old a").unwrap();
        out.write("b.csv", "old b").unwrap();
        assert_eq!(out.commit().unwrap().len(), 2);
        {
            let mut out = OutDir::create(&dir, "t").unwrap();
            out.write("a.csv", "new a").unwrap();
            // dropped without commit: a failure half-way
        }
        assert_eq!(std::fs::read_to_string(dir.join("a.csv")).unwrap(), "old a");
        let mut out = OutDir::create(&dir, "t").unwrap();
        out.write("a.csv", "new a").unwrap();
        out.commit().unwrap();
        // b.csv was not written this time: stale, removed via the manifest
        assert!(!dir.join("b.csv").exists());
        assert_eq!(std::fs::read_to_string(dir.join("a.csv")).unwrap(), "new a");
        let left: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.contains("tmp"))
            .collect();
        assert!(left.is_empty(), "temporaries left: {left:?}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

/// A model's source for people: the file (or `embedded AIGO model`) and
/// its `--set` overrides, `FILE with --set A=1 B=2`.
pub fn source_with_sets(source: &str, set: &[String]) -> String {
    if set.is_empty() {
        source.to_string()
    } else {
        format!("{source} with --set {}", set.join(" "))
    }
}

/// A command's JSON document with the one `model` object first
/// (docs/conventions.md, "JSON"): for the documents that are library
/// types (`field`, `esd`), whose own keys follow it.
#[derive(serde::Serialize, schemars::JsonSchema)]
pub struct WithModel<'a, T: serde::Serialize + schemars::JsonSchema> {
    /// The model file, its kind and its `--set` overrides.
    pub model: gwsus::model::ModelRef,
    /// The command's own keys.
    #[serde(flatten)]
    pub doc: &'a T,
}
