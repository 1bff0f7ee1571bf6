//! The typed builder of an electrode layout (issue 11 item 2): what a
//! `gwsus field` file's `[electrodes]`, `[substrate]`, `[test_mass]`,
//! `[box]` and `voltage` describe, from SI values, validated. Frame as in
//! the thesis's fig. A.3: x normal to the electrodes (towards the test
//! mass), y across the comb.
//!
//! ```
//! use gwsus::electrostatic::geometry::{CombSpec, Electrodes, ElectrodeProblem, Substrate, TestMass};
//! use gwsus::units::Length;
//!
//! // thesis app. A: 8 electrodes 3 mm wide with 3 mm gaps, 80 mm long,
//! // on 1 mm of FR4, a sapphire test mass 1 mm away, 100 V
//! let mm = |v: f64| Length::new(v * 1e-3);
//! let comb = CombSpec { count: 8, width: mm(3.0), gap: mm(3.0), length: mm(80.0), thickness: mm(0.0) };
//! let p = ElectrodeProblem::builder(Electrodes::Comb(comb))
//!     .voltage_v(100.0)
//!     .substrate(Substrate { thickness: mm(1.0), eps_r: 4.5 })
//!     .test_mass(TestMass { distance: mm(1.0), thickness: None, width: None, eps_r: Some(9.4), conductor: false })
//!     .build()
//!     .unwrap();
//! // the comb is 8 a + 7 b = 45 mm wide; the default box is 20 widths
//! assert!((p.actuator_width() - 45e-3).abs() < 1e-15);
//! assert_eq!(p.box_.size, 20.0);
//! ```

use super::geometry::{BoxSpec, ElectrodeProblem, Electrodes, Substrate, TestMass};
use super::Result;
use crate::units::Voltage;

/// Builder of an [`ElectrodeProblem`] ([`ElectrodeProblem::builder`]):
/// the electrodes, then the voltage (V, required), an optional substrate
/// and test mass, and the outer box (default [`BoxSpec::default`]: 20
/// actuator widths, Neumann).
#[derive(Debug, Clone)]
pub struct ElectrodeProblemBuilder {
    electrodes: Electrodes,
    voltage_v: Option<f64>,
    substrate: Option<Substrate>,
    test_mass: Option<TestMass>,
    box_: BoxSpec,
}

impl ElectrodeProblem {
    /// A builder for the problem of these electrodes.
    pub fn builder(electrodes: Electrodes) -> ElectrodeProblemBuilder {
        ElectrodeProblemBuilder {
            electrodes,
            voltage_v: None,
            substrate: None,
            test_mass: None,
            box_: BoxSpec::default(),
        }
    }
}

impl ElectrodeProblemBuilder {
    /// Potential difference between the two electrode sets, V.
    pub fn voltage_v(mut self, v: f64) -> Self {
        self.voltage_v = Some(v);
        self
    }

    /// The substrate (PCB) under the electrodes.
    pub fn substrate(mut self, s: Substrate) -> Self {
        self.substrate = Some(s);
        self
    }

    /// The test mass facing the electrodes.
    pub fn test_mass(mut self, t: TestMass) -> Self {
        self.test_mass = Some(t);
        self
    }

    /// The outer box (size in actuator widths; grounded or Neumann).
    pub fn box_spec(mut self, b: BoxSpec) -> Self {
        self.box_ = b;
        self
    }

    /// The validated problem ([`ElectrodeProblem::validate`]: every
    /// dimension positive and finite, a non-zero voltage, a test mass
    /// inside the box, ...); an error names the field as a file would.
    pub fn build(self) -> Result<ElectrodeProblem> {
        let Some(v) = self.voltage_v else {
            return Err(super::invalid(
                "voltage",
                "none",
                "missing: give the voltage between the electrode sets (voltage_v)",
            ));
        };
        let p = ElectrodeProblem {
            voltage: Voltage::new(v),
            electrodes: self.electrodes,
            substrate: self.substrate,
            test_mass: self.test_mass,
            box_: self.box_,
        };
        p.validate()?;
        Ok(p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::electrostatic::geometry::CombSpec;
    use crate::model::field::FieldFile;
    use crate::units::Length;

    #[test]
    fn the_builder_gives_the_files_problem_and_names_bad_fields() {
        let file = FieldFile::parse(include_str!(
            "../../../../examples/electrostatic/thesis_comb.toml"
        ))
        .unwrap()
        .problem();
        let mm = |v: f64| Length::new(v * 1e-3);
        let comb = CombSpec {
            count: 8,
            width: mm(3.0),
            gap: mm(3.0),
            length: mm(80.0),
            thickness: mm(0.0),
        };
        let built = ElectrodeProblem::builder(Electrodes::Comb(comb))
            .voltage_v(100.0)
            .substrate(Substrate {
                thickness: mm(1.0),
                eps_r: 4.5,
            })
            .test_mass(TestMass {
                distance: mm(1.0),
                thickness: None,
                width: None,
                eps_r: Some(9.4),
                conductor: false,
            })
            .box_spec(BoxSpec {
                size: 20.0,
                grounded: false,
            })
            .build()
            .unwrap();
        assert_eq!(built, file);
        // no voltage, a negative gap: errors naming the field
        let e = ElectrodeProblem::builder(Electrodes::Comb(comb))
            .build()
            .unwrap_err();
        assert!(e.to_string().contains("voltage"), "{e}");
        let bad = CombSpec {
            gap: mm(-1.0),
            ..comb
        };
        let e = ElectrodeProblem::builder(Electrodes::Comb(bad))
            .voltage_v(100.0)
            .build()
            .unwrap_err();
        assert!(e.to_string().contains("gap"), "{e}");
    }
}
