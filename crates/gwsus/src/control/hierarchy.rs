//! Hierarchical control (thesis secs. 5.4.2-5.4.3): one loop filter `H`
//! split into paths to several actuators (IP, CM, TM), each through its
//! mechanical transfer function relative to the test-mass actuator.
//!
//! With paths `T_k = F_k M_k` (filter times the mechanical ratio
//! `x_TM/F_k divided by x_TM/F_TM`), the loop is `L = G_TM H sum T_k`;
//! when `sum T_k = 1` the margins are those of `G_TM H` (thesis fig. 5.28).
//! [`HierarchicalSplit::departure`] measures how far the sum is from 1.

use super::zpk::Zpk;
use super::{ControlError, C64};

/// One actuation path.
#[derive(Clone, Debug)]
pub struct SplitPath {
    /// Name ("IP", "CM", "TM").
    pub name: String,
    /// The path filter (LP, BP or HP, including sensing and actuation).
    pub filter: Zpk,
    /// Mechanical ratio `(x_TM / F_stage) / (x_TM / F_TM)`; 1 for the TM.
    pub mechanics: Zpk,
}

/// A hierarchical split.
#[derive(Clone, Debug)]
pub struct HierarchicalSplit {
    /// The paths.
    pub paths: Vec<SplitPath>,
}

/// Departure of the combined split from unity at one frequency.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Departure {
    /// Frequency, Hz (JSON `frequency_hz`).
    #[serde(rename = "frequency_hz")]
    pub freq_hz: f64,
    /// |sum T_k|.
    pub gain: f64,
    /// arg(sum T_k), degrees.
    pub phase_deg: f64,
}

impl HierarchicalSplit {
    /// `sum_k T_k(i 2 pi f)` on a grid in Hz.
    pub fn combined_hz(&self, freq_hz: &[f64]) -> Vec<C64> {
        let mut acc = vec![C64::new(0.0, 0.0); freq_hz.len()];
        for p in &self.paths {
            let t = p.filter.series(&p.mechanics);
            for (a, v) in acc.iter_mut().zip(t.response_hz(freq_hz)) {
                *a += v;
            }
        }
        acc
    }

    /// Gain and phase of the combination vs frequency.
    pub fn departure(&self, freq_hz: &[f64]) -> Vec<Departure> {
        freq_hz
            .iter()
            .zip(self.combined_hz(freq_hz))
            .map(|(&f, v)| Departure {
                freq_hz: f,
                gain: v.norm(),
                phase_deg: v.arg().to_degrees(),
            })
            .collect()
    }

    /// The combined split as one rational function (zeros from a
    /// state-space pencil).
    pub fn combined(&self) -> Result<Zpk, ControlError> {
        let mut it = self.paths.iter().map(|p| p.filter.series(&p.mechanics));
        let first = it.next().ok_or_else(|| ControlError::Data {
            what: "a hierarchical split needs at least one path".into(),
        })?;
        it.try_fold(first, |acc, t| acc.parallel(&t))
    }

    /// Per-path drive: the force spectrum of path k is
    /// `|F_k H e|` for an error-signal spectrum `e`.
    pub fn path_drives_hz(
        &self,
        h: &Zpk,
        freq_hz: &[f64],
        error_asd: &[f64],
    ) -> Result<Vec<Vec<f64>>, ControlError> {
        if freq_hz.len() != error_asd.len() {
            return Err(ControlError::GridMismatch {
                what: format!(
                    "{} frequencies vs {} error-spectrum values",
                    freq_hz.len(),
                    error_asd.len()
                ),
            });
        }
        let hr = h.response_hz(freq_hz);
        Ok(self
            .paths
            .iter()
            .map(|p| {
                p.filter
                    .response_hz(freq_hz)
                    .iter()
                    .zip(&hr)
                    .zip(error_asd)
                    .map(|((f, hh), e)| (f * hh).norm() * e)
                    .collect()
            })
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::filters::{butterworth_lowpass, complementary_split, lowpass_poles};
    use crate::control::margins::analyse_rational;

    #[test]
    fn exact_complementary_split_keeps_margins() {
        // Mechanics 1 on every path (actuators on the same body): the sum is
        // exactly 1 and the margins of G H are unchanged.
        let [lp, bp, hp] = complementary_split(
            &butterworth_lowpass(2, 0.3).unwrap(),
            &butterworth_lowpass(2, 5.0).unwrap(),
        )
        .unwrap();
        let one = Zpk::gain(1.0);
        let split = HierarchicalSplit {
            paths: vec![
                SplitPath {
                    name: "IP".into(),
                    filter: lp,
                    mechanics: one.clone(),
                },
                SplitPath {
                    name: "CM".into(),
                    filter: bp,
                    mechanics: one.clone(),
                },
                SplitPath {
                    name: "TM".into(),
                    filter: hp,
                    mechanics: one,
                },
            ],
        };
        let f = crate::control::logspace_hz(1e-3, 1e3, 50).unwrap();
        for d in split.departure(&f) {
            assert!(
                (d.gain - 1.0).abs() < 1e-10 && d.phase_deg.abs() < 1e-8,
                "{d:?}"
            );
        }
        let gh = Zpk::new(vec![], vec![C64::new(0.0, 0.0), C64::new(0.0, 0.0)], 100.0)
            .unwrap()
            .series(&Zpk::new(vec![C64::new(-3.0, 0.0)], vec![C64::new(-60.0, 0.0)], 20.0).unwrap())
            .series(&lowpass_poles(200.0, 2).unwrap());
        let base = analyse_rational(&gh).unwrap();
        let with = analyse_rational(&gh.series(&split.combined().unwrap())).unwrap();
        assert_eq!(base.crossings.len(), with.crossings.len());
        for (a, b) in base.crossings.iter().zip(&with.crossings) {
            assert!((a.ugf_hz - b.ugf_hz).abs() < 1e-6 * a.ugf_hz);
            assert!((a.phase_margin_deg - b.phase_margin_deg).abs() < 1e-4);
        }
    }
}
