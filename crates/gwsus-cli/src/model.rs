//! The chapter-2 model file (one mass on N identical uniform elements):
//! its schema and checks are the library's
//! [`gwsus::model::suspension`]; here it is read from a path or the
//! embedded default, and the material database's warnings are printed.

use anyhow::{Context, Result};
pub use gwsus::model::suspension::SuspensionModel as Model;
use std::path::Path;

/// The embedded default model (the AIGO test mass of thesis ch. 6).
pub const AIGO_TOML: &str = include_str!("../models/aigo.toml");

/// The embedded AIGO model, with `--set` overrides (see [`from_toml`]).
pub fn embedded(sets: &[String]) -> Result<Model> {
    from_toml(AIGO_TOML, "embedded AIGO model", sets)
}

/// Read a model file and apply `--set` overrides.
pub fn from_path(path: &Path, sets: &[String]) -> Result<Model> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read model file {}", path.display()))?;
    from_toml(&text, &path.display().to_string(), sets)
}

/// [`Model::from_toml`], printing the material database's warnings
/// (`warning: model file SOURCE: ...`) as it reads.
pub fn from_toml(text: &str, source: &str, sets: &[String]) -> Result<Model> {
    let m = Model::from_toml(text, source, sets)?;
    // `m.source` names the text with its overrides, as the messages do
    crate::output::print_warnings(&format!("model file {}", m.source), &m.material_warnings);
    Ok(m)
}

#[cfg(test)]
mod tests {
    use super::*;
    use gwsus::section::Profile;

    #[test]
    fn embedded_model_resolves() {
        let m = embedded(&[]).unwrap();
        assert_eq!(m.suspension.n_elements, 4);
        assert_eq!(m.suspension.material.name, "niobium");
        assert!((m.test_mass_kg.unwrap() - 4.24).abs() < 0.01);
        assert!(m.warnings.is_empty());
    }

    #[test]
    fn example_file_is_the_embedded_model() {
        assert_eq!(include_str!("../../../examples/aigo.toml"), AIGO_TOML);
    }

    #[test]
    fn set_overrides() {
        let m = from_toml(
            AIGO_TOML,
            "aigo",
            &[
                "suspension.length=\"250 mm\"".into(),
                "suspension.profile.ribbon.thickness=50um".into(),
                "suspension.n_elements=3".into(),
            ],
        )
        .unwrap();
        assert!((m.suspension.length_m - 0.25).abs() < 1e-15);
        assert_eq!(m.suspension.n_elements, 3);
        assert!(
            matches!(m.suspension.profile, Profile::Rectangle { thickness, .. } if (thickness - 50e-6).abs() < 1e-15)
        );
        let e = from_toml(AIGO_TOML, "aigo", &["suspension.lenght=3".into()]).unwrap_err();
        assert!(format!("{e:#}").contains("lenght"), "{e:#}");
        assert!(from_toml(AIGO_TOML, "aigo", &["oops".into()]).is_err());
    }

    #[test]
    fn errors_name_file_field_and_value() {
        let bad = AIGO_TOML.replace("length = \"300 mm\"", "length = \"4 kg\"");
        let e = format!("{:#}", from_toml(&bad, "x.toml", &[]).unwrap_err());
        assert!(
            e.contains("x.toml") && e.contains("length") && e.contains("4 kg"),
            "{e}"
        );
        let bad = AIGO_TOML.replace("material = \"niobium\"", "material = \"unobtainium\"");
        let e = format!("{:#}", from_toml(&bad, "x.toml", &[]).unwrap_err());
        assert!(
            e.contains("suspension.material") && e.contains("unobtainium"),
            "{e}"
        );
        let bad = AIGO_TOML.replace("thickness = \"25 um\"", "thickness = \"-25 um\"");
        let e = format!("{:#}", from_toml(&bad, "x.toml", &[]).unwrap_err());
        assert!(e.contains("thickness") && e.contains("positive"), "{e}");
        let bad = AIGO_TOML.replace("n_elements = 4", "n_elements = 4\nlenght = 3");
        let e = format!("{:#}", from_toml(&bad, "x.toml", &[]).unwrap_err());
        assert!(e.contains("lenght"), "{e}");
    }
}
