//! The typed builder of an element problem (issue 11 item 2): what an
//! element file (`gwsus modes FILE`, docs/elements.md) describes, from SI
//! values and typed sections, without text. The file loader
//! ([`crate::model::element`]) goes through it.
//!
//! ```
//! use gwsus::element::{presets, ElementProblem, EndCondition};
//! use gwsus::material::MaterialDb;
//! use gwsus::modes::ModeOptions;
//!
//! // thesis Table 3.2: a 0.40 m fused-silica fibre of 236 um radius
//! // carrying 7.4 kg, clamped at both ends
//! let db = MaterialDb::embedded();
//! let silica = db.get("fused-silica").unwrap();
//! let p = ElementProblem::builder("fibre")
//!     .sections(presets::fibre(silica, 0.40, 236e-6))
//!     .load_kg(7.4)
//!     .top(EndCondition::clamped())
//!     .bottom(EndCondition::clamped())
//!     .build()
//!     .unwrap();
//! let modes = p.modes(&ModeOptions { f_max_hz: 600.0, ..Default::default() }).unwrap();
//! // the first violin mode sits just above the string's (1 / 2L) sqrt(T / mu),
//! // raised by the bending stiffness at the clamps by about 2 lambda / L
//! let mu = silica.density_kg_m3 * std::f64::consts::PI * 236e-6_f64.powi(2);
//! let string = (7.4 * gwsus::constants::G_N / mu).sqrt() / (2.0 * 0.40);
//! let violin = modes.modes.iter().find(|m| m.frequency_hz > 100.0).unwrap();
//! assert!(violin.frequency_hz > string && violin.frequency_hz < 1.02 * string);
//! ```

use super::{Element, ElementError, ElementProblem, EndCondition, Section};
use crate::constants::G_N;
use crate::material::loss::LossOptions;
use crate::section::Profile;

/// Builder of an [`ElementProblem`] ([`ElementProblem::builder`]): the
/// element's sections (top first), its tension (or the load it carries),
/// the end conditions (clamped by default) and the loss options.
#[derive(Clone, Debug)]
pub struct ElementProblemBuilder {
    name: String,
    sections: Vec<Section>,
    tension_n: Option<f64>,
    load_kg: Option<f64>,
    top: EndCondition,
    bottom: EndCondition,
    poisson: bool,
    loss: LossOptions,
    allow_thin: bool,
    nonlinear_thermoelastic: bool,
}

impl ElementProblem {
    /// A builder for a problem on the element `name`.
    pub fn builder(name: impl Into<String>) -> ElementProblemBuilder {
        ElementProblemBuilder {
            name: name.into(),
            sections: Vec::new(),
            tension_n: None,
            load_kg: None,
            top: EndCondition::clamped(),
            bottom: EndCondition::clamped(),
            poisson: false,
            loss: LossOptions::default(),
            allow_thin: false,
            nonlinear_thermoelastic: false,
        }
    }
}

impl ElementProblemBuilder {
    /// Add one section (below the ones added before).
    pub fn section(mut self, s: Section) -> Self {
        self.sections.push(s);
        self
    }

    /// Add sections (e.g. a [`super::presets`] element), top first.
    pub fn sections(mut self, s: impl IntoIterator<Item = Section>) -> Self {
        self.sections.extend(s);
        self
    }

    /// Static tension, N (give this or [`Self::load_kg`]).
    pub fn tension_n(mut self, t: f64) -> Self {
        self.tension_n = Some(t);
        self
    }

    /// The mass the element carries, kg: tension `m g` with
    /// [`crate::constants::G_N`] (give this or [`Self::tension_n`]).
    pub fn load_kg(mut self, m: f64) -> Self {
        self.load_kg = Some(m);
        self
    }

    /// The top end's condition (default clamped).
    pub fn top(mut self, e: EndCondition) -> Self {
        self.top = e;
        self
    }

    /// The bottom end's condition (default clamped).
    pub fn bottom(mut self, e: EndCondition) -> Self {
        self.bottom = e;
        self
    }

    /// Take the sections' dimensions as unloaded and correct them, and the
    /// density, for the axial strain under the tension ([`poisson_correct`],
    /// thesis sec. 3.3). Default off.
    pub fn poisson(mut self, on: bool) -> Self {
        self.poisson = on;
        self
    }

    /// Number of identical elements sharing the load (thesis eq. 2.7's
    /// aspect-ratio factor; default 1).
    pub fn n_elements(mut self, n: usize) -> Self {
        self.loss.n_elements = n;
        self
    }

    /// Temperature of the thermoelastic strength, K (default: the
    /// materials' own). The sections' materials should be taken at the
    /// same temperature (`MaterialDb::get_at`).
    pub fn temperature_k(mut self, t: f64) -> Self {
        self.loss.temperature_k = Some(t);
        self
    }

    /// Accept sections thinner than their material's surface-loss depth
    /// ([`Element::with_thin_sections`]). Default off.
    pub fn allow_thin_sections(mut self, on: bool) -> Self {
        self.allow_thin = on;
        self
    }

    /// The tension-dependent thermoelastic loss of Cagnoli and Willems
    /// 2002 (default off).
    pub fn nonlinear_thermoelastic(mut self, on: bool) -> Self {
        self.nonlinear_thermoelastic = on;
        self
    }

    /// The validated problem: sections valid ([`Element::new`]), one of
    /// tension and load, finite and non-negative, and tension where neither
    /// end holds the element in place.
    pub fn build(self) -> Result<ElementProblem, ElementError> {
        let tension = match (self.load_kg, self.tension_n) {
            (Some(_), Some(_)) => {
                return Err(ElementError::File(
                    "element: give `load` or `tension`, not both".into(),
                ))
            }
            (Some(l), None) => l * G_N,
            (None, Some(t)) => t,
            (None, None) => {
                return Err(ElementError::File(
                    "element.tension: missing (give tension = \"72.6 N\" or load = \"7.4 kg\")"
                        .into(),
                ))
            }
        };
        let mut sections = self.sections;
        if self.poisson {
            poisson_correct(&mut sections, tension);
        }
        let mut el = Element::with_thin_sections(self.name, sections, self.loss, self.allow_thin)?;
        el.nonlinear_thermoelastic = self.nonlinear_thermoelastic;
        if tension == 0.0 && !self.top.fixed_translation && !self.bottom.fixed_translation {
            return Err(ElementError::Invalid {
                element: el.name.clone(),
                field: "tension".into(),
                value: 0.0,
                reason: "N: an element free at both ends needs tension (or springs); give tension or load".into(),
            });
        }
        ElementProblem::new(el, tension, self.top, self.bottom)
    }
}

/// Poisson correction of loaded dimensions (thesis sec. 3.3): the given
/// dimensions are unloaded, the given lengths loaded; under the axial strain
/// eps = F_T / (E A) the lateral dimensions shrink by (1 - nu eps) and the
/// volume density becomes rho / ((1 + eps)(1 - nu eps)^2), so that the mass
/// per loaded length is rho A_0 / (1 + eps).
pub fn poisson_correct(sections: &mut [Section], tension: f64) {
    for s in sections {
        let eps = tension / (s.material.youngs_modulus_pa * s.profile.area());
        let f = 1.0 - s.material.poisson_ratio * eps;
        s.profile = match s.profile {
            Profile::Round { radius } => Profile::Round { radius: radius * f },
            Profile::Rectangle { thickness, width } => Profile::Rectangle {
                thickness: thickness * f,
                width: width * f,
            },
            Profile::Tube { outer_radius, wall } => Profile::Tube {
                outer_radius: outer_radius * f,
                wall: wall * f,
            },
        };
        s.material.density_kg_m3 /= (1.0 + eps) * f * f;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::element::presets;
    use crate::material::MaterialDb;
    use crate::model::element::ElementFile;
    use crate::modes::ModeOptions;

    fn freqs(p: &ElementProblem) -> Vec<f64> {
        p.modes(&ModeOptions::default()).unwrap().frequencies()
    }

    fn file(text: &str) -> ElementProblem {
        ElementFile::parse(text)
            .unwrap()
            .problem(&MaterialDb::embedded())
            .unwrap()
    }

    fn same(a: &[f64], b: &[f64]) {
        assert_eq!(a.len(), b.len());
        for (x, y) in a.iter().zip(b) {
            assert!((x / y - 1.0).abs() < 1e-12, "{x} vs {y}");
        }
    }

    #[test]
    fn builder_problems_are_the_files_problems() {
        let db = MaterialDb::embedded();
        // thesis Table 3.2
        let silica = db.get("fused-silica").unwrap();
        let built = ElementProblem::builder("table-3.2-fibre")
            .sections(presets::fibre(silica, 0.40, 236e-6))
            .load_kg(7.4)
            .build()
            .unwrap();
        let from_file = file(include_str!(
            "../../../../examples/elements/table-3.2-fused-silica-fibre.toml"
        ));
        same(&freqs(&built), &freqs(&from_file));
        assert!(freqs(&built).len() > 10);
        // with Poisson correction and a tension in N: the same as the
        // corrected sections given directly
        let corrected = ElementProblem::builder("c")
            .sections(presets::fibre(silica, 0.40, 236e-6))
            .tension_n(7.4 * G_N)
            .poisson(true)
            .build()
            .unwrap();
        let mut s = presets::fibre(silica, 0.40, 236e-6);
        poisson_correct(&mut s, 7.4 * G_N);
        let by_hand = ElementProblem::builder("c")
            .sections(s)
            .tension_n(7.4 * G_N)
            .build()
            .unwrap();
        same(&freqs(&corrected), &freqs(&by_hand));
        // the correction thins the fibre by nu eps: the modes move
        assert!((freqs(&corrected)[3] / freqs(&built)[3] - 1.0).abs() > 1e-6);
    }

    #[test]
    fn builder_errors_name_the_field() {
        let db = MaterialDb::embedded();
        let silica = db.get("fused-silica").unwrap();
        let fibre = || presets::fibre(silica, 0.40, 236e-6);
        let e = ElementProblem::builder("f")
            .sections(fibre())
            .build()
            .unwrap_err();
        assert!(e.to_string().contains("tension"), "{e}");
        let e = ElementProblem::builder("f")
            .sections(fibre())
            .tension_n(1.0)
            .load_kg(1.0)
            .build()
            .unwrap_err();
        assert!(e.to_string().contains("not both"), "{e}");
        let e = ElementProblem::builder("f")
            .sections(fibre())
            .tension_n(-3.0)
            .build()
            .unwrap_err();
        assert!(e.to_string().contains("tension"), "{e}");
        let e = ElementProblem::builder("f")
            .tension_n(1.0)
            .build()
            .unwrap_err();
        assert!(e.to_string().contains("section"), "{e}");
        let free = EndCondition::body(0.0, 0.0, 0.0, 0.0);
        let e = ElementProblem::builder("f")
            .sections(fibre())
            .tension_n(0.0)
            .top(free)
            .bottom(free)
            .build()
            .unwrap_err();
        assert!(e.to_string().contains("free at both ends"), "{e}");
    }
}
