//! Study tests against independent values (closed forms, direct runs,
//! dense scans).

use super::optimize::minimize_box;
use super::*;
use crate::constants::{G_N, K_B};
use crate::model::element::ElementFile;
use crate::modes::ModeOptions;
use std::f64::consts::PI;

/// Fig. 4.7's fused-silica ribbon, clamped at both ends.
const RIBBON: &str = r#"
[element]
name = "fs-ribbon"
load = "7.5 kg"
n_elements = 4
preset = "ribbon"
material = "fused-silica"
length = "300 mm"
thickness = "100 um"
width = "5.5 mm"
thin_along = "x"
"#;

/// A niobium ribbon carrying a 7.5 kg body (examples/elements).
const ON_MASS: &str = include_str!("../../../../examples/elements/pendulum-with-test-mass.toml");

fn rel(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}

/// The element problem of `text` with `--set` overrides, the CLI's way
/// (text rewrite, then parse).
fn direct(text: &str, sets: &[(&str, &str)]) -> crate::element::ElementProblem {
    let s: Vec<(String, String)> = sets
        .iter()
        .map(|(a, b)| (a.to_string(), b.to_string()))
        .collect();
    let t = crate::model::overrides::apply(text, &s).unwrap();
    ElementFile::parse(&t)
        .unwrap()
        .problem(&crate::material::MaterialDb::embedded())
        .unwrap()
}

#[test]
fn sweep_points_equal_single_runs() {
    let sw = Sweep::builder(RIBBON)
        .vary("element.thickness", "100 um, 120 um")
        .vary("element.width", "5 mm:6 mm:2")
        .metric("freq:violin-x-2")
        .metric("dilution:pendulum-x")
        .metric("loss_angle:violin-x-1")
        .build()
        .unwrap();
    assert_eq!(sw.len(), 4);
    let pts = sw.run_all();
    // product grid: the first parameter varies slowest
    let expect = [
        ("100 um", "5 mm"),
        ("100 um", "6 mm"),
        ("120 um", "5 mm"),
        ("120 um", "6 mm"),
    ];
    for (p, (t, w)) in pts.iter().zip(expect) {
        assert!(p.errors.is_empty(), "{:?}", p.errors);
        let q = direct(
            RIBBON,
            &[
                ("element.thickness", &format!("\"{t}\"")),
                ("element.width", &format!("\"{w}\"")),
            ],
        );
        let m = q.modes(&ModeOptions::default()).unwrap();
        let vx: Vec<_> = m.of(crate::modes::ModeMotion::Bending, crate::modes::Axis::X);
        let d = q
            .pendulum_dilution(crate::element::Group::BendX, Some(0.0), Some(0.0))
            .unwrap()
            .dilution;
        // the same model through two routes (a TOML value vs rewritten
        // text): the same numbers to rounding
        assert!(rel(p.metrics[0].unwrap(), vx[1].frequency_hz) < 1e-12);
        assert!(rel(p.metrics[1].unwrap(), d) < 1e-12);
        assert!(rel(p.metrics[2].unwrap(), vx[0].loss_angle) < 1e-12);
    }
}

#[test]
fn derived_parameters_are_honoured_and_zip_grids_pair_values() {
    let text = r#"
[element]
name = "bar-flexure"
load = "7.5 kg"
[[element.section]]
length = "2 mm"
material = "niobium"
ribbon = { thickness = "100 um", width = "6 mm" }
[[element.section]]
length = "296 mm"
material = "niobium"
bar = { x = "1 mm", y = "6 mm" }
[[element.section]]
length = "2 mm"
material = "niobium"
ribbon = { thickness = "100 um", width = "6 mm" }
"#;
    let sw = Sweep::builder(text)
        .vary("element.section[1].length", "1 mm, 3 mm")
        .vary("element.section[2].bar.x", "0.5 mm, 2 mm")
        .grid(Grid::Zip)
        .derive("element.section[3].length", "section[1].length")
        .derive(
            "element.section.2.length",
            "300 mm - 2 * element.section.1.length",
        )
        .metric("freq:violin-x-1")
        .build()
        .unwrap();
    assert_eq!(sw.len(), 2);
    let p = sw.point(1).unwrap();
    let get = |k: &str| p.iter().find(|(q, _)| q == k).unwrap().1.as_f64().unwrap();
    assert_eq!(get("element.section.1.length"), 3e-3);
    assert_eq!(get("element.section.3.length"), 3e-3);
    assert_eq!(get("element.section.2.bar.x"), 2e-3);
    assert!((get("element.section.2.length") - 0.294).abs() < 1e-15);
    let Built::Element(b) = sw.core().model.build(&p).unwrap() else {
        panic!("an element")
    };
    assert!((b.element.total_length() - 0.3).abs() < 1e-15);
    assert_eq!(b.element.sections[2].length, 3e-3);
    // unknown names and bad zips are errors naming them
    let e = Sweep::builder(text)
        .vary("element.section[1].length", "1 mm")
        .derive("element.section[3].length", "nowhere * 2")
        .metric("freq:violin-x-1")
        .build()
        .unwrap_err()
        .to_string();
    assert!(e.contains("nowhere"), "{e}");
    let e = Sweep::builder(text)
        .vary("element.section[1].length", "1 mm, 2 mm")
        .vary("element.section[2].bar.x", "1 mm")
        .grid(Grid::Zip)
        .metric("freq:violin-x-1")
        .build()
        .unwrap_err()
        .to_string();
    assert!(e.contains("one length"), "{e}");
}

#[test]
fn first_violin_frequency_matches_the_string_formula_with_bending_correction() {
    // clamped-clamped beam under tension, f_n = n/(2L) sqrt(T/mu)
    // [1 + 2 D + (4 + n^2 pi^2 / 2) D^2], D = sqrt(EI/T)/L (Gonzalez &
    // Saulson 1994); the neglected term is O(n^2 pi^2 D^3): 1e-7 for n = 1,
    // 1e-6 for n = 3 (D = 2.2e-3), hence the tolerances 1e-6 and 1e-5
    let sw = Sweep::builder(RIBBON)
        .vary("element.thickness", "100 um")
        .metric("freq:violin-x-1")
        .metric("freq:violin-x-3")
        .metric("dilution:pendulum-x")
        .build()
        .unwrap();
    let p = &sw.run_all()[0];
    let db = crate::material::MaterialDb::embedded();
    let m = db.get("fused-silica").unwrap();
    let (t, w, l) = (100e-6, 5.5e-3, 0.3);
    let tension = 7.5 * G_N;
    let mu = m.density_kg_m3 * t * w;
    let ei = m.youngs_modulus_pa * w * t.powi(3) / 12.0;
    let d = (ei / tension).sqrt() / l;
    for (k, n, tol) in [(0usize, 1.0f64, 1e-6), (1, 3.0, 1e-5)] {
        let f = n / (2.0 * l)
            * (tension / mu).sqrt()
            * (1.0 + 2.0 * d + (4.0 + n * n * PI * PI / 2.0) * d * d);
        assert!(
            rel(p.metrics[k].unwrap(), f) < tol,
            "n = {n}: {} vs {f}",
            p.metrics[k].unwrap()
        );
    }
    // pendulum dilution of the static shape clamped at both ends:
    // sqrt(EI/T)/L to first order; exactly, with a = L/(2 lambda),
    // E_el / E_t from X' = A (1 - cosh u / cosh a)
    let lam = (ei / tension).sqrt();
    let a = l / (2.0 * lam);
    let ch2 = a.cosh().powi(2);
    let e_el = ((2.0 * a).sinh() / 2.0 - a) / ch2;
    let e_t = 2.0 * a - 4.0 * a.tanh() + ((2.0 * a).sinh() / 2.0 + a) / ch2;
    let exact = e_el / (e_el + e_t);
    let got = p.metrics[2].unwrap();
    assert!(rel(got, exact) < 1e-8, "{got} vs {exact}");
    assert!(rel(got, lam / l) < 3.0 * lam / l, "{got} vs {}", lam / l);
}

#[test]
fn violin_peak_is_the_single_mode_lorentzian_and_the_minimum_a_dense_scan() {
    let sw = Sweep::builder(ON_MASS)
        .vary("element.load", "7.5 kg")
        .metric("violin_peak:1")
        .metric("freq:violin-x-1")
        .metric("noise_min")
        .metric("noise_min_freq")
        .metric("freq:pendulum-x")
        .metric("violin_peak_max")
        .metric("violin_count_x:2 kHz")
        .build()
        .unwrap();
    let p = &sw.run_all()[0];
    assert!(p.errors.is_empty(), "{:?}", p.errors);
    let Built::Element(q) = sw.core().model.build(&p.params).unwrap() else {
        panic!()
    };
    let modes = q.modes(&ModeOptions::default()).unwrap();
    let vx = modes.of(crate::modes::ModeMotion::Bending, crate::modes::Axis::X);
    // the pendulum: the mode nearest sqrt(g/L)/(2 pi) (the body's rocking
    // mode lies below it); the first violin mode is the next one up
    let fp = (G_N / 0.3).sqrt() / (2.0 * PI);
    let ip = (0..vx.len())
        .min_by(|&a, &b| {
            (vx[a].frequency_hz - fp)
                .abs()
                .total_cmp(&(vx[b].frequency_hz - fp).abs())
        })
        .unwrap();
    assert!(rel(vx[ip].frequency_hz, fp) < 0.01);
    let v = vx[ip + 1];
    assert!(rel(p.metrics[1].unwrap(), v.frequency_hz) < 1e-14);
    assert!(rel(p.metrics[4].unwrap(), vx[ip].frequency_hz) < 1e-14);
    // eq. 3.9 at w = w_n with one mode: S = 4 k_B T psi^2 / (phi w_n^3);
    // the other modes add O(phi) relative at the peak (phi ~ 1e-5 here)
    let wn = 2.0 * PI * v.frequency_hz;
    let lorentz = (4.0 * K_B * q.temperature_k() * v.end_amplitude_sq[1]
        / (v.loss_angle * wn.powi(3)))
    .sqrt();
    let got = p.metrics[0].unwrap();
    assert!(rel(got, lorentz) < 1e-3, "{got} vs {lorentz}");
    assert!(p.metrics[5].unwrap() >= got);
    // the count below 2 kHz against the mode list
    let n = vx[ip + 1..]
        .iter()
        .filter(|m| m.frequency_hz < 2000.0)
        .count();
    assert_eq!(p.metrics[6].unwrap(), n as f64);
    // noise minimum against a dense direct scan of the same ASD
    let (lo, hi) = (vx[ip].frequency_hz, v.frequency_hz);
    let fs: Vec<f64> = (1..4000)
        .map(|k| (lo.ln() + (hi.ln() - lo.ln()) * k as f64 / 4000.0).exp())
        .collect();
    let asd: Vec<f64> = q
        .thermal_noise_exact(
            crate::element::noise::End::Bottom,
            crate::modes::Axis::X,
            &fs,
        )
        .unwrap()
        .iter()
        .map(|s| s.sqrt())
        .collect();
    let (k, best) =
        asd.iter().enumerate().fold(
            (0, f64::INFINITY),
            |b, (i, &x)| if x < b.1 { (i, x) } else { b },
        );
    let (vmin, fmin) = (p.metrics[2].unwrap(), p.metrics[3].unwrap());
    assert!(
        vmin <= best * (1.0 + 1e-12),
        "{vmin} above the scan's {best}"
    );
    // the scan's grid step bounds the frequency error; the value error is
    // second order in it
    let step = (hi.ln() - lo.ln()) / 4000.0;
    assert!((fmin.ln() - fs[k].ln()).abs() < step, "{fmin} vs {}", fs[k]);
    assert!(rel(vmin, best) < 1e-4, "{vmin} vs {best}");
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let sw = Sweep::builder(ON_MASS)
        .vary("element.section.1.ribbon.thickness", "80 um:120 um:5")
        .metric("freq:violin-x-1")
        .metric("noise:100 Hz")
        .build()
        .unwrap();
    let run = |n: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
            .install(|| sw.run_all())
    };
    assert_eq!(run(1), run(2));
    let mc = MonteCarlo::builder(ON_MASS)
        .perturb("element.section.1.ribbon.thickness", "normal(0, 2 um)")
        .perturb("element.section.1.length", "uniform(-1%, 1%)")
        .metric("freq:violin-x-1")
        .samples(6)
        .seed(42)
        .build()
        .unwrap();
    let run = |n: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
            .install(|| mc.run_all())
    };
    let (a, b) = (run(1), run(2));
    assert_eq!(a, b);
    // a sample depends on (seed, index) only: sample 4 alone is sample 4
    assert_eq!(mc.evaluate(4), a[4]);
    // another seed, other samples
    let mc2 = MonteCarlo::builder(ON_MASS)
        .perturb("element.section.1.ribbon.thickness", "normal(0, 2 um)")
        .metric("freq:violin-x-1")
        .samples(2)
        .seed(43)
        .build()
        .unwrap();
    assert_ne!(mc2.sample(0).unwrap()[0], a[0].params[0]);
}

#[test]
fn zero_width_monte_carlo_has_zero_spread() {
    let mc = MonteCarlo::builder(ON_MASS)
        .perturb("element.section.1.ribbon.thickness", "normal(0, 0 um)")
        .perturb("element.section.1.length", "truncnormal(0, 0, -1 mm, 1 mm)")
        .metric("freq:violin-x-1")
        .metric("dilution:pendulum-x")
        .samples(4)
        .seed(1)
        .build()
        .unwrap();
    let pts = mc.run_all();
    let st = mc.statistics(&pts);
    for s in &st {
        assert_eq!(s.count, 4);
        assert_eq!(s.std, 0.0, "{}", s.metric);
        assert_eq!(s.min, s.max);
        assert!(s.spearman.iter().all(|x| x.1.is_none()));
    }
    // the nominal value, written back as an SI number
    assert_eq!(pts[0].params[0].1, Value::Number(100e-6));
}

#[test]
fn a_symmetric_assembly_has_no_length_to_yaw_coupling() {
    let text = format!(
        "{}\n",
        crate::model::assembly::AIGO_TOML
            .replace("[model]\n", "[model]\nelements = \"massless\"\n")
    );
    let sw = Sweep::builder(&text)
        .vary("body.tm.mass", "4.2 kg")
        .metric("tf:tm.L:tm.L:10Hz")
        .metric("tf:tm.L:tm.Y:10Hz")
        .metric("tf:tm.L:tm.R:10Hz")
        .metric("safety_factor")
        .metric("freq:pitch")
        .build()
        .unwrap();
    let p = &sw.run_all()[0];
    assert!(p.errors.is_empty(), "{:?}", p.errors);
    let ll = p.metrics[0].unwrap();
    // mirror symmetry in y: L drives neither yaw nor roll (exact zeros up
    // to rounding of the symmetric sums)
    assert!(p.metrics[1].unwrap() <= 1e-12 * ll, "{:?}", p.metrics);
    assert!(p.metrics[2].unwrap() <= 1e-12 * ll, "{:?}", p.metrics);
    // niobium at 4.2 kg on four 25 um x 3 mm ribbons: stress 137 MPa
    let sf = p.metrics[3].unwrap();
    let stress = 4.2 * G_N / 4.0 / (25e-6 * 3e-3);
    let nb = crate::material::MaterialDb::embedded();
    let nb = nb.get("niobium").unwrap();
    assert!(rel(sf, nb.breaking_strength_pa / stress) < 1e-9);
}

#[test]
fn optimiser_finds_analytic_optima() {
    // 1-D (Brent): (x - 0.3)^2 on [0, 1]
    let (x, _) = minimize_box(
        &|x: &[f64]| (x[0] - 0.3).powi(2) + 1.0,
        &[(0.0, 1.0)],
        1e-10,
        200,
    )
    .unwrap();
    assert!((x[0] - 0.3).abs() < 1e-6, "{x:?}");
    // 2-D (Nelder-Mead): Rosenbrock, optimum (1, 1), inside the box
    let rb = |x: &[f64]| (1.0 - x[0]).powi(2) + 100.0 * (x[1] - x[0] * x[0]).powi(2);
    let (x, v) = minimize_box(&rb, &[(-2.0, 2.0), (-1.0, 3.0)], 1e-10, 5000).unwrap();
    assert!(
        (x[0] - 1.0).abs() < 1e-6 && (x[1] - 1.0).abs() < 1e-6,
        "{x:?} {v}"
    );
    // an optimum on the boundary: x + y on [1, 2]^2
    let (x, _) = minimize_box(
        &|x: &[f64]| x[0] + x[1],
        &[(1.0, 2.0), (1.0, 2.0)],
        1e-10,
        2000,
    )
    .unwrap();
    assert!(
        (x[0] - 1.0).abs() < 1e-6 && (x[1] - 1.0).abs() < 1e-6,
        "{x:?}"
    );
}

#[test]
fn optimiser_cancels_the_thermoelastic_loss_of_a_fibre() {
    // a uniform fused-silica fibre with the stress-dependent
    // thermoelastic loss: it vanishes where alpha = sigma dlnE/dT / E,
    // sigma = T / (pi r^2) (Cagnoli & Willems 2002): r0 in closed form
    let text = r#"
[element]
name = "fs-fibre"
load = "10 kg"
nonlinear_thermoelastic = true
[[element.section]]
length = "600 mm"
material = "fused-silica"
fibre = { radius = "300 um" }
"#;
    let db = crate::material::MaterialDb::embedded();
    let m = db.get("fused-silica").unwrap();
    let sigma0 = m.thermal_expansion_per_k * m.youngs_modulus_pa / m.dlne_dt_per_k;
    let r0 = (10.0 * G_N / (PI * sigma0)).sqrt();
    let opt = Optimize::builder(text)
        .vary("element.section.1.fibre.radius", "150 um:600 um")
        .minimize("loss_angle_te:violin-x-1")
        .build()
        .unwrap();
    let r = opt.run().unwrap();
    let got = r.best.params[0].1.as_f64().unwrap();
    assert!(rel(got, r0) < 1e-6, "{got} vs {r0}");
    assert!(
        r.best.metrics[0].unwrap() < 1e-9 * r.history[0].metrics[0].unwrap().max(1e-30) + 1e-20
    );
    // against a bisection on the sign of the slope of the same metric
    let te = |x: f64| {
        let p = vec![(
            "element.section.1.fibre.radius".to_string(),
            Value::Number(x),
        )];
        opt.core().evaluate(0, p).metrics[0].unwrap()
    };
    let (mut a, mut b) = (150e-6, 600e-6);
    for _ in 0..60 {
        let c = 0.5 * (a + b);
        let h = c * 1e-7;
        if te(c + h) > te(c - h) {
            b = c
        } else {
            a = c
        }
    }
    assert!(
        rel(got, 0.5 * (a + b)) < 1e-6,
        "{got} vs bisection {}",
        0.5 * (a + b)
    );
}

#[test]
fn bad_inputs_are_errors_naming_them() {
    let b = || Sweep::builder(RIBBON).vary("element.thickness", "100 um");
    for (m, frag) in [
        ("freq:wobble", "unknown mode"),
        ("nothing", "unknown metric"),
        ("noise:-3", "positive"),
        ("tf:a:b", "tf:DRIVE:PROBE:F"),
        ("violin_peak:0", "mode number"),
    ] {
        let e = b().metric(m).build().unwrap_err().to_string();
        assert!(e.contains(frag), "{m}: {e}");
    }
    let e = b()
        .metric("freq:violin-x-1")
        .constraint("safety_factor=2")
        .build()
        .unwrap_err()
        .to_string();
    assert!(e.contains("METRIC>=X"), "{e}");
    // a path not in the file: the point's error names it
    let sw = Sweep::builder(RIBBON)
        .vary("element.nowhere.x", "1")
        .metric("freq:violin-x-1")
        .build()
        .unwrap();
    let p = &sw.run_all()[0];
    assert!(p.metrics[0].is_none());
    assert!(p.errors[0].contains("nowhere"), "{:?}", p.errors);
    // a metric that does not apply to element problems
    let sw = b()
        .metric("freq:pitch")
        .metric("safety_factor")
        .constraint("safety_factor>=2")
        .build()
        .unwrap();
    let p = &sw.run_all()[0];
    assert!(
        p.metrics[0].is_none() && p.errors[0].contains("assemblies"),
        "{:?}",
        p.errors
    );
    // fused silica, 18 MPa... 7.5 kg on 100 um x 5.5 mm: 134 MPa against
    // the database's strength; feasibility follows the constraint
    let sf = p.metrics[1].unwrap();
    assert_eq!(p.feasible, sf >= 2.0);
}

/// The static L -> yaw coupling of a rigid body on vertical strings, by
/// hand: the 6x6 stiffness of the linear statics (tensions from the load
/// sharing of the axial springs `E A / L_i`, geometry as drawn), then the
/// compliance to a force along x at the centre of mass, `theta_z / x`.
/// Each string at body point `r` (from the centre of mass) with tension
/// `T` and length `L` adds `J^T K J`, with `K = k_a e_z e_z^T + (T / L)
/// (I - e_z e_z^T)` and `J = [I, -[r]x]`, and the second-order term of the
/// rotated attachment, `sym(g r^T) - (g . r) I` with `g = -T e_z`.
fn string_suspension_yaw_per_l(points: &[[f64; 3]], lengths: &[f64], ea: f64, weight: f64) -> f64 {
    // load sharing: s_i = a + b y_i + c x_i, T_i = k_i s_i; sum T = W,
    // sum T y = sum T x = 0 (moments about x and y)
    let k: Vec<f64> = lengths.iter().map(|l| ea / l).collect();
    let mut a = [[0.0; 3]; 3];
    for (r, &ki) in points.iter().zip(&k) {
        let v = [1.0, r[1], r[0]];
        for i in 0..3 {
            for j in 0..3 {
                a[i][j] += ki * v[i] * v[j];
            }
        }
    }
    let abc = solve_dense(
        a.iter().map(|r| r.to_vec()).collect(),
        vec![weight, 0.0, 0.0],
    );
    let mut kk = vec![vec![0.0; 6]; 6];
    for ((r, &ki), &l) in points.iter().zip(&k).zip(lengths) {
        let t = ki * (abc[0] + abc[1] * r[1] + abc[2] * r[0]);
        // J = [I, -[r]x]: rows are the attachment's x, y, z
        let cross = [[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]];
        let mut j = [[0.0; 6]; 3];
        for i in 0..3 {
            j[i][i] = 1.0;
            for c in 0..3 {
                j[i][3 + c] = -cross[i][c];
            }
        }
        let kd = [t / l, t / l, ki];
        for p in 0..6 {
            for q in 0..6 {
                kk[p][q] += (0..3).map(|i| j[i][p] * kd[i] * j[i][q]).sum::<f64>();
            }
        }
        let g = [0.0, 0.0, -t];
        let gr: f64 = (0..3).map(|i| g[i] * r[i]).sum();
        for p in 0..3 {
            for q in 0..3 {
                kk[3 + p][3 + q] +=
                    0.5 * (g[p] * r[q] + r[p] * g[q]) - if p == q { gr } else { 0.0 };
            }
        }
    }
    let c = solve_dense(kk, vec![1.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    (c[5] / c[0]).abs()
}

/// `a x = b` for a small dense system (the crate's one small solver).
fn solve_dense(a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Vec<f64> {
    let n = b.len();
    let mut flat: Vec<f64> = a.into_iter().flatten().collect();
    assert!(
        crate::linalg::solve_dense(&mut flat, n, &mut b, 1),
        "singular"
    );
    b
}

#[test]
fn one_longer_ribbon_couples_length_to_yaw_as_the_hand_statics_give() {
    let text = include_str!("../../../../examples/assembly/aigo-four-ribbons.toml");
    let mc = |dz: &str| {
        MonteCarlo::builder(text)
            .perturb(
                "element[ribbon-1].top.at[3]",
                &format!("uniform({dz}, {dz})"),
            )
            .derive(
                "element[ribbon-1].section[1].length",
                "element[ribbon-1].top.at[3] - element[ribbon-1].bottom.at[3]",
            )
            // 1 mHz: quasi-static, (f / f_pendulum)^2 ~ 1e-6
            .metric("tf:tm.L:tm.L:0.001Hz")
            .metric("tf:tm.L:tm.Y:0.001Hz")
            .metric("tf:tm.L:tm.P:0.001Hz")
            .samples(1)
            .build()
            .unwrap()
            .run_all()
            .remove(0)
    };
    let sym = mc("0 mm");
    let asym = mc("1 mm");
    assert!(
        sym.errors.is_empty() && asym.errors.is_empty(),
        "{:?} {:?}",
        sym.errors,
        asym.errors
    );
    let v = |p: &PointResult, k: usize| p.metrics[k].unwrap();
    // the symmetric model: no L-Y coupling
    assert!(v(&sym, 1) <= 1e-12 * v(&sym, 0), "{:?}", sym.metrics);
    // one ribbon 1 mm longer (its top 1 mm higher): softer axially, so the
    // load shifts off it and its diagonal partner; with less tension over a
    // longer length its pendulum stiffness T/L drops, the stiffness centre
    // moves off the centre of mass and a force along L turns the mass in yaw
    assert_eq!(asym.params[1].1, Value::Number(0.301));
    let nb = crate::material::MaterialDb::embedded()
        .get_at("niobium", 300.0)
        .unwrap()
        .youngs_modulus_pa;
    let ea = nb * 25e-6 * 3e-3;
    let pts = [
        [5e-3, 75e-3, 0.0],
        [-5e-3, 75e-3, 0.0],
        [5e-3, -75e-3, 0.0],
        [-5e-3, -75e-3, 0.0],
    ];
    let hand = string_suspension_yaw_per_l(&pts, &[0.301, 0.3, 0.3, 0.3], ea, 4.2 * G_N);
    let model = v(&asym, 1) / v(&asym, 0);
    // 1 %: the hand model leaves out the ribbons' bending (lambda =
    // sqrt(EI/T) is 0.2 mm across the 25 um thickness, 0.1 % of the
    // length; 24 mm across the 3 mm width, which enters yaw only through
    // the 5 mm lever) and their torsion (1e-5 of the yaw stiffness)
    assert!(
        rel(model, hand) < 0.01,
        "yaw/L {model:.6e} rad/m vs hand statics {hand:.6e} rad/m"
    );
    // L-P: strings alone give none here (every attachment is at the
    // centre-of-mass height); the ribbons' bending does, in the symmetric
    // model too. A tensioned ribbon clamped at both ends and offset by x
    // puts a moment T lambda x / L on its clamp (lambda = sqrt(E I / T)
    // across the thickness, to first order in lambda / L), against the
    // pitch stiffness of the axial springs, sum E A / L x_i^2. 5 %: the
    // first-order end moment and the pitch stiffness without bending.
    let t = 4.2 * G_N / 4.0;
    let lambda = (nb * 3e-3 * 25e-6f64.powi(3) / 12.0 / t).sqrt();
    let k_pitch = 4.0 * ea / 0.3 * 5e-3f64.powi(2);
    let hand_p = 4.0 * t * lambda / 0.3 / k_pitch;
    let model_p = v(&sym, 2) / v(&sym, 0);
    assert!(
        rel(model_p, hand_p) < 0.05,
        "pitch/L {model_p:.6e} rad/m vs the clamp moments {hand_p:.6e} rad/m"
    );
    eprintln!("yaw/L {model:.6e} vs {hand:.6e}; pitch/L {model_p:.6e} vs {hand_p:.6e}");
}
