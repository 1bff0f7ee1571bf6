//! Tolerance Monte Carlo: random perturbations of model values, the
//! metrics of each sample, their statistics and their rank correlation with
//! each perturbation.
//!
//! Distributions (the numbers take units; with `%` on each number the
//! perturbation is relative: value = nominal (1 + delta / 100), otherwise
//! absolute: value = nominal + delta):
//! - `normal(MEAN, SD)`
//! - `uniform(LO, HI)`
//! - `truncnormal(MEAN, SD, LO, HI)`: the normal restricted to [LO, HI]
//!   (rejection sampling).
//!
//! Sample `s` draws from a ChaCha8 generator seeded with the study seed on
//! stream `s`, parameters in the order given: a sample's values depend on
//! (seed, s) only, never on the number of threads or on the other samples.

use super::expr::Expr;
use super::spec::Value;
use super::sweep::{evaluate_point, run_points, shard_indices, PointResult};
use super::{canonical_path, spec_err, Constraint, Core, Metric, Model, StudyError};
use rand_chacha::rand_core::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

/// A distribution of a perturbation.
#[derive(Clone, Debug, PartialEq)]
pub enum Distribution {
    /// Normal with mean and standard deviation.
    Normal {
        /// mean
        mean: f64,
        /// standard deviation
        sd: f64,
    },
    /// Uniform on [lo, hi].
    Uniform {
        /// lower end
        lo: f64,
        /// upper end
        hi: f64,
    },
    /// Normal restricted to [lo, hi].
    TruncNormal {
        /// mean
        mean: f64,
        /// standard deviation
        sd: f64,
        /// lower end
        lo: f64,
        /// upper end
        hi: f64,
    },
}

/// A perturbation of one model value.
#[derive(Clone, Debug, PartialEq)]
pub struct Perturbation {
    /// Canonical path.
    pub path: String,
    /// As written.
    pub text: String,
    /// The distribution of delta.
    pub dist: Distribution,
    /// Relative (`%`) or absolute.
    pub relative: bool,
    /// The nominal value, SI.
    pub nominal: f64,
}

/// A standard normal deviate (Box-Muller on two uniforms in (0, 1]).
fn std_normal(rng: &mut ChaCha8Rng) -> f64 {
    let u = |r: &mut ChaCha8Rng| ((r.next_u64() >> 11) as f64 + 1.0) / (1u64 << 53) as f64;
    let (u1, u2) = (u(rng), u(rng));
    (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
}

fn uniform01(rng: &mut ChaCha8Rng) -> f64 {
    (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64
}

impl Distribution {
    /// Parse `normal(0, 0.1 mm)`, `uniform(-1 mm, 1 mm)`,
    /// `truncnormal(0, 1%, -2%, 2%)`: the distribution and whether it is
    /// relative.
    pub fn parse(what: &str, text: &str) -> Result<(Distribution, bool), StudyError> {
        let t = text.trim();
        let err = |r: &str| spec_err(what, r.to_string());
        let open = t.find('(').ok_or_else(|| {
            err("write normal(MEAN, SD), uniform(LO, HI) or truncnormal(MEAN, SD, LO, HI)")
        })?;
        if !t.ends_with(')') {
            return Err(err("missing `)`"));
        }
        let name = t[..open].trim();
        let args: Vec<&str> = t[open + 1..t.len() - 1].split(',').map(str::trim).collect();
        let pct: Vec<bool> = args.iter().map(|a| a.ends_with('%')).collect();
        let relative = pct.iter().any(|p| *p);
        if relative && !pct.iter().all(|p| *p) {
            return Err(err(
                "put `%` on every number (relative) or on none (absolute)",
            ));
        }
        let nums = args
            .iter()
            .map(|a| {
                let a = a.trim_end_matches('%');
                crate::units::parse_quantity(a)
                    .map(|q| q.0)
                    .map_err(|e| spec_err(what, format!("{a:?}: {e}")))
            })
            .collect::<Result<Vec<f64>, _>>()?;
        let d = match (name, nums.as_slice()) {
            ("normal", [m, s]) if *s >= 0.0 => Distribution::Normal { mean: *m, sd: *s },
            ("uniform", [a, b]) if a <= b => Distribution::Uniform { lo: *a, hi: *b },
            ("truncnormal", [m, s, a, b]) if *s >= 0.0 && a <= b => {
                if *s == 0.0 && !(a <= m && m <= b) {
                    return Err(err("a zero-width truncated normal needs LO <= MEAN <= HI"));
                }
                Distribution::TruncNormal {
                    mean: *m,
                    sd: *s,
                    lo: *a,
                    hi: *b,
                }
            }
            ("normal" | "uniform" | "truncnormal", _) => {
                return Err(err(
                    "normal(MEAN, SD >= 0), uniform(LO, HI) with LO <= HI, truncnormal(MEAN, SD, LO, HI)",
                ))
            }
            _ => return Err(err("distributions are normal, uniform and truncnormal")),
        };
        Ok((d, relative))
    }

    /// One draw.
    pub fn sample(&self, rng: &mut ChaCha8Rng) -> Result<f64, String> {
        Ok(match *self {
            Distribution::Normal { mean, sd } => mean + sd * std_normal(rng),
            Distribution::Uniform { lo, hi } => lo + (hi - lo) * uniform01(rng),
            Distribution::TruncNormal { mean, sd, lo, hi } => {
                if sd == 0.0 {
                    return Ok(mean);
                }
                for _ in 0..100_000 {
                    let x = mean + sd * std_normal(rng);
                    if (lo..=hi).contains(&x) {
                        return Ok(x);
                    }
                }
                return Err(format!(
                    "truncnormal: [{lo}, {hi}] holds almost none of normal({mean}, {sd}); widen it"
                ));
            }
        })
    }
}

/// Statistics of one metric over the samples where it is defined.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Statistics {
    /// The metric.
    pub metric: String,
    /// Samples with a value.
    pub count: usize,
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation (n - 1; 0 for one sample).
    pub std: f64,
    /// Smallest value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
    /// Percentiles (5, 25, 50, 75, 95) by linear interpolation between
    /// order statistics.
    pub percentiles: Vec<(f64, f64)>,
    /// Histogram: 20 equal bins from min to max, (lower edge, upper edge,
    /// count).
    pub histogram: Vec<(f64, f64, usize)>,
    /// Spearman rank correlation with each perturbed parameter, in the
    /// order of the perturbations (`None` where a side is constant).
    pub spearman: Vec<(String, Option<f64>)>,
}

/// Ranks (1-based, ties averaged).
fn ranks(v: &[f64]) -> Vec<f64> {
    let mut idx: Vec<usize> = (0..v.len()).collect();
    idx.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
    let mut r = vec![0.0; v.len()];
    let mut i = 0;
    while i < idx.len() {
        let mut j = i;
        while j + 1 < idx.len() && v[idx[j + 1]] == v[idx[i]] {
            j += 1;
        }
        let avg = (i + j) as f64 / 2.0 + 1.0;
        for &k in &idx[i..=j] {
            r[k] = avg;
        }
        i = j + 1;
    }
    r
}

/// Spearman's rank correlation (Pearson on tie-averaged ranks); `None`
/// for fewer than two points or a constant side.
pub fn spearman(x: &[f64], y: &[f64]) -> Option<f64> {
    if x.len() != y.len() || x.len() < 2 {
        return None;
    }
    let (rx, ry) = (ranks(x), ranks(y));
    let n = rx.len() as f64;
    let (mx, my) = (rx.iter().sum::<f64>() / n, ry.iter().sum::<f64>() / n);
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in rx.iter().zip(&ry) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx) * (a - mx);
        syy += (b - my) * (b - my);
    }
    if sxx == 0.0 || syy == 0.0 {
        return None;
    }
    Some(sxy / (sxx * syy).sqrt())
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    let h = (sorted.len() - 1) as f64 * p / 100.0;
    let (i, t) = (h.floor() as usize, h - h.floor());
    if i + 1 < sorted.len() {
        sorted[i] + t * (sorted[i + 1] - sorted[i])
    } else {
        sorted[i]
    }
}

/// Statistics of each metric of `points` (see [`Statistics`]);
/// `params` the perturbed paths in order.
pub fn statistics(
    metrics: &[Metric],
    params: &[String],
    points: &[PointResult],
) -> Vec<Statistics> {
    metrics
        .iter()
        .enumerate()
        .map(|(k, m)| {
            let rows: Vec<&PointResult> =
                points.iter().filter(|p| p.metrics[k].is_some()).collect();
            let v: Vec<f64> = rows.iter().filter_map(|p| p.metrics[k]).collect();
            let n = v.len();
            let mut sorted = v.clone();
            sorted.sort_by(f64::total_cmp);
            let mean = if n > 0 {
                v.iter().sum::<f64>() / n as f64
            } else {
                f64::NAN
            };
            let std = if n > 1 {
                (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
            } else if n == 1 {
                0.0
            } else {
                f64::NAN
            };
            let (min, max) = if n > 0 {
                (sorted[0], sorted[n - 1])
            } else {
                (f64::NAN, f64::NAN)
            };
            let percentiles = if n > 0 {
                [5.0, 25.0, 50.0, 75.0, 95.0]
                    .iter()
                    .map(|&p| (p, percentile(&sorted, p)))
                    .collect()
            } else {
                Vec::new()
            };
            let bins = 20;
            let histogram = if n > 0 {
                let w = (max - min) / bins as f64;
                let mut c = vec![0usize; bins];
                for x in &v {
                    let b = if w > 0.0 {
                        (((x - min) / w) as usize).min(bins - 1)
                    } else {
                        0
                    };
                    c[b] += 1;
                }
                (0..bins)
                    .map(|b| (min + w * b as f64, min + w * (b + 1) as f64, c[b]))
                    .collect()
            } else {
                Vec::new()
            };
            let spearman = params
                .iter()
                .map(|p| {
                    let x: Vec<f64> = rows
                        .iter()
                        .map(|r| {
                            r.params
                                .iter()
                                .find(|(q, _)| q == p)
                                .and_then(|(_, v)| v.as_f64())
                                .unwrap_or(f64::NAN)
                        })
                        .collect();
                    (p.clone(), spearman(&x, &v))
                })
                .collect();
            Statistics {
                metric: m.name.clone(),
                count: n,
                mean,
                std,
                min,
                max,
                percentiles,
                histogram,
                spearman,
            }
        })
        .collect()
}

/// A tolerance Monte Carlo (build it with [`MonteCarlo::builder`]).
#[derive(Clone, Debug)]
pub struct MonteCarlo {
    core: Core,
    perturbations: Vec<Perturbation>,
    derived: Vec<(String, Expr, String)>,
    samples: usize,
    seed: u64,
}

/// Builder of a [`MonteCarlo`].
#[derive(Clone, Debug)]
pub struct MonteCarloBuilder {
    text: String,
    perturb: Vec<(String, String)>,
    derived: Vec<(String, String)>,
    metrics: Vec<String>,
    constraints: Vec<String>,
    samples: usize,
    seed: u64,
    fmax_hz: f64,
}

impl MonteCarlo {
    /// A Monte Carlo on model `text`.
    pub fn builder(text: &str) -> MonteCarloBuilder {
        MonteCarloBuilder {
            text: text.to_string(),
            perturb: Vec::new(),
            derived: Vec::new(),
            metrics: Vec::new(),
            constraints: Vec::new(),
            samples: 100,
            seed: 0,
            fmax_hz: 5000.0,
        }
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.samples
    }

    /// Whether there is no sample.
    pub fn is_empty(&self) -> bool {
        self.samples == 0
    }

    /// The seed.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The shared study data.
    pub fn core(&self) -> &Core {
        &self.core
    }

    /// The perturbations.
    pub fn perturbations(&self) -> &[Perturbation] {
        &self.perturbations
    }

    /// The perturbed paths, then the derived ones.
    pub fn param_names(&self) -> Vec<String> {
        self.perturbations
            .iter()
            .map(|p| p.path.clone())
            .chain(self.derived.iter().map(|d| d.0.clone()))
            .collect()
    }

    /// The parameter values of sample `s`.
    pub fn sample(&self, s: usize) -> Result<Vec<(String, Value)>, StudyError> {
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        rng.set_stream(s as u64);
        let mut out: Vec<(String, Value)> = self
            .perturbations
            .iter()
            .map(|p| {
                let d = p
                    .dist
                    .sample(&mut rng)
                    .map_err(|r| spec_err(format!("--perturb {}={}", p.path, p.text), r))?;
                let v = if p.relative {
                    p.nominal * (1.0 + d / 100.0)
                } else {
                    p.nominal + d
                };
                Ok((p.path.clone(), Value::Number(v)))
            })
            .collect::<Result<_, StudyError>>()?;
        for (p, e, t) in &self.derived {
            let v = e
                .eval(&|n| {
                    super::sweep::lookup(&out, n)
                        .or_else(|| self.core.model.nominal(n).ok().flatten())
                })
                .map_err(|r| spec_err(format!("--derive {p}={t}"), r))?;
            out.push((p.clone(), Value::Number(v)));
        }
        Ok(out)
    }

    /// Evaluate sample `s`.
    pub fn evaluate(&self, s: usize) -> PointResult {
        evaluate_point(&self.core, s, self.sample(s))
    }

    /// Evaluate the samples `indices` in parallel (results in that order),
    /// `on_done` called as each finishes.
    pub fn run(
        &self,
        indices: &[usize],
        on_done: &(dyn Fn(&PointResult) + Sync),
    ) -> Vec<PointResult> {
        run_points(indices, &|i| self.evaluate(i), on_done)
    }

    /// Every sample, in order.
    pub fn run_all(&self) -> Vec<PointResult> {
        let idx: Vec<usize> = (0..self.samples).collect();
        self.run(&idx, &|_| {})
    }

    /// The indices of shard `k` of `n`.
    pub fn shard(&self, k: usize, n: usize) -> Result<Vec<usize>, StudyError> {
        shard_indices(self.samples, k, n)
    }

    /// Statistics of the metrics over `points`.
    pub fn statistics(&self, points: &[PointResult]) -> Vec<Statistics> {
        statistics(&self.core.metrics, &self.param_names(), points)
    }
}

impl MonteCarloBuilder {
    /// Perturb `path` by a distribution (`normal(0, 0.1 mm)`).
    pub fn perturb(mut self, path: &str, dist: &str) -> Self {
        self.perturb.push((path.to_string(), dist.to_string()));
        self
    }
    /// Set `path` in every sample to an expression of the perturbed values
    /// and the file's values (a path not perturbed reads the file): keep a
    /// ribbon's length equal to its attachments' distance.
    pub fn derive(mut self, path: &str, expr: &str) -> Self {
        self.derived.push((path.to_string(), expr.to_string()));
        self
    }
    /// Add a metric.
    pub fn metric(mut self, name: &str) -> Self {
        self.metrics.push(name.to_string());
        self
    }
    /// Add a constraint.
    pub fn constraint(mut self, text: &str) -> Self {
        self.constraints.push(text.to_string());
        self
    }
    /// Number of samples (default 100).
    pub fn samples(mut self, n: usize) -> Self {
        self.samples = n;
        self
    }
    /// Seed (default 0).
    pub fn seed(mut self, s: u64) -> Self {
        self.seed = s;
        self
    }
    /// Mode-search limit, Hz (default 5 kHz).
    pub fn fmax_hz(mut self, f: f64) -> Self {
        self.fmax_hz = f;
        self
    }

    /// Check everything and build.
    pub fn build(self) -> Result<MonteCarlo, StudyError> {
        let model = Model::parse(&self.text)?;
        let mut perturbations = Vec::new();
        for (p, t) in &self.perturb {
            let what = format!("--perturb {p}={t}");
            let path = canonical_path(p)?;
            if perturbations.iter().any(|q: &Perturbation| q.path == path) {
                return Err(spec_err(what, "given twice"));
            }
            let (dist, relative) = Distribution::parse(&what, t)?;
            let nominal = model.nominal(&path)?.ok_or_else(|| {
                spec_err(
                    &what,
                    "the model has no number at this path (a perturbation changes a value the file gives)",
                )
            })?;
            perturbations.push(Perturbation {
                path,
                text: t.clone(),
                dist,
                relative,
                nominal,
            });
        }
        if self.metrics.is_empty() {
            return Err(spec_err("--metric", "give at least one metric"));
        }
        if self.samples == 0 {
            return Err(spec_err("--samples", "give at least one sample"));
        }
        let metrics = self
            .metrics
            .iter()
            .map(|m| Metric::parse(m))
            .collect::<Result<Vec<_>, _>>()?;
        let constraints = self
            .constraints
            .iter()
            .map(|c| Constraint::parse(c))
            .collect::<Result<Vec<_>, _>>()?;
        let mut derived = Vec::new();
        for (p, t) in &self.derived {
            derived.push((canonical_path(p)?, Expr::parse(t)?, t.clone()));
        }
        let core = Core::new(model, metrics, constraints, self.fmax_hz, None)?;
        let mc = MonteCarlo {
            core,
            perturbations,
            derived,
            samples: self.samples,
            seed: self.seed,
        };
        mc.sample(0)?;
        Ok(mc)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spearman_of_monotone_and_ties() {
        let x = [1.0, 2.0, 3.0, 4.0];
        assert_eq!(spearman(&x, &[10.0, 20.0, 30.0, 40.0]), Some(1.0));
        assert_eq!(spearman(&x, &[4.0, 3.0, 2.0, 1.0]), Some(-1.0));
        // monotone but not linear: still 1
        assert_eq!(spearman(&x, &[1.0, 8.0, 27.0, 64.0]), Some(1.0));
        assert_eq!(spearman(&x, &[1.0, 1.0, 1.0, 1.0]), None);
        assert_eq!(ranks(&[3.0, 1.0, 3.0]), vec![2.5, 1.0, 2.5]);
    }

    #[test]
    fn distributions_parse_and_sample() {
        let (d, rel) = Distribution::parse("p", "normal(0, 0.1 mm)").unwrap();
        assert!(!rel);
        assert_eq!(
            d,
            Distribution::Normal {
                mean: 0.0,
                sd: 1e-4
            }
        );
        let (_, rel) = Distribution::parse("p", "uniform(-1%, 1%)").unwrap();
        assert!(rel);
        for bad in [
            "normal(0)",
            "normal(0, -1)",
            "uniform(1, 0)",
            "gauss(0, 1)",
            "normal(0, 1%)",
            "normal 0 1",
        ] {
            assert!(Distribution::parse("p", bad).is_err(), "{bad}");
        }
        // moments of 20000 draws: mean within 4 sigma/sqrt(n), sd within 3 %
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let n = 20_000;
        let d = Distribution::Normal { mean: 1.0, sd: 2.0 };
        let v: Vec<f64> = (0..n).map(|_| d.sample(&mut rng).unwrap()).collect();
        let m = v.iter().sum::<f64>() / n as f64;
        let s = (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt();
        assert!((m - 1.0).abs() < 4.0 * 2.0 / (n as f64).sqrt(), "{m}");
        assert!((s / 2.0 - 1.0).abs() < 0.03, "{s}");
        let t = Distribution::TruncNormal {
            mean: 0.0,
            sd: 1.0,
            lo: -0.5,
            hi: 0.2,
        };
        assert!((0..1000).all(|_| {
            let x = t.sample(&mut rng).unwrap();
            (-0.5..=0.2).contains(&x)
        }));
        let u = Distribution::Uniform { lo: 2.0, hi: 3.0 };
        assert!((0..1000).all(|_| (2.0..3.0).contains(&u.sample(&mut rng).unwrap())));
    }
}
