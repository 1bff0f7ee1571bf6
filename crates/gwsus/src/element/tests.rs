//! Closed-form checks of the element dynamics and the mode search.

use super::*;
use crate::constants::G_N;
use crate::material::MaterialDb;
use crate::modes::{Axis, ModeMotion, ModeOptions};
use approx::assert_relative_eq;
use std::f64::consts::PI;

pub(crate) fn mat(name: &str) -> Material {
    MaterialDb::embedded().get(name).unwrap().clone()
}

fn fibre_problem(
    m: &Material,
    l: f64,
    r: f64,
    t: f64,
    top: EndCondition,
    bottom: EndCondition,
) -> ElementProblem {
    let el = Element::new("f", presets::fibre(m, l, r), LossOptions::default()).unwrap();
    ElementProblem::new(el, t, top, bottom).unwrap()
}

fn freqs(p: &ElementProblem, fmax: f64, motion: ModeMotion, dir: Axis) -> Vec<f64> {
    let opts = ModeOptions {
        f_max_hz: fmax,
        motions: Some(vec![motion]),
        ..Default::default()
    };
    let m = p.modes(&opts).unwrap();
    m.of(motion, dir).iter().map(|m| m.frequency_hz).collect()
}

#[test]
fn clamped_clamped_beam_without_tension() {
    let m = mat("steel-c85");
    let (l, r) = (0.5, 1e-3);
    let p = fibre_problem(
        &m,
        l,
        r,
        0.0,
        EndCondition::clamped(),
        EndCondition::clamped(),
    );
    let pr = p.element.props()[0];
    let c = (pr.e * pr.i_a / pr.rho_l).sqrt() / (l * l) / (2.0 * PI);
    let bl = [
        4.730_040_744_862_704,
        7.853_204_624_095_838,
        10.995_607_838_001_67,
    ];
    let f = freqs(&p, c * 130.0, ModeMotion::Bending, Axis::X);
    assert_eq!(f.len(), 3, "{f:?}");
    for (fi, b) in f.iter().zip(bl) {
        assert_relative_eq!(*fi, b * b * c, max_relative = 1e-9);
    }
}

#[test]
fn pinned_pinned_beam() {
    let m = mat("steel-c85");
    let (l, r) = (0.5, 1e-3);
    let p = fibre_problem(
        &m,
        l,
        r,
        0.0,
        EndCondition::pinned(),
        EndCondition::pinned(),
    );
    let pr = p.element.props()[0];
    let c = (pr.e * pr.i_a / pr.rho_l).sqrt() / (l * l) / (2.0 * PI);
    let f = freqs(&p, c * PI * PI * 17.0, ModeMotion::Bending, Axis::Y);
    assert_eq!(f.len(), 4, "{f:?}");
    for (n, fi) in f.iter().enumerate() {
        let b = (n + 1) as f64 * PI;
        assert_relative_eq!(*fi, b * b * c, max_relative = 1e-9);
    }
}

#[test]
fn taut_string_with_first_order_bending_correction() {
    let m = mat("fused-silica");
    let (l, r, t) = (0.4, 236e-6, 7.4 * G_N);
    let p = fibre_problem(
        &m,
        l,
        r,
        t,
        EndCondition::clamped(),
        EndCondition::clamped(),
    );
    let pr = p.element.props()[0];
    let fs = 1.0 / (2.0 * l) * (t / pr.rho_l).sqrt();
    let lam = (pr.e * pr.i_a / t).sqrt();
    let f = freqs(&p, 5000.0, ModeMotion::Bending, Axis::X);
    assert_eq!(f.len(), 9);
    for (n, fi) in f.iter().enumerate() {
        let nn = (n + 1) as f64;
        let rel = fi / (nn * fs) - 1.0;
        // f_n = n f_string (1 + 2 lambda/L + (4 + n^2 pi^2 / 2)(lambda/L)^2 + ...)
        let x = lam / l;
        assert!(
            (rel - 2.0 * x).abs() < (4.0 + nn * nn * PI * PI / 2.0) * x * x * 1.2,
            "n={nn} rel={rel} 2x={}",
            2.0 * x
        );
    }
    // an almost perfectly flexible string: E reduced a millionfold
    let mut soft = m.clone();
    soft.youngs_modulus_pa *= 1e-8;
    let p = fibre_problem(
        &soft,
        l,
        r,
        t,
        EndCondition::clamped(),
        EndCondition::clamped(),
    );
    let f = freqs(&p, 2000.0, ModeMotion::Bending, Axis::Y);
    let lam = (soft.youngs_modulus_pa * pr.i_a / t).sqrt();
    for (n, fi) in f.iter().enumerate() {
        assert_relative_eq!(
            *fi,
            (n + 1) as f64 * fs * (1.0 + 2.0 * lam / l),
            max_relative = 1e-7
        );
    }
}

#[test]
fn axial_and_torsional_rods() {
    let m = mat("niobium");
    let (l, r, t) = (0.3, 0.5e-3, 50.0);
    let p = fibre_problem(
        &m,
        l,
        r,
        t,
        EndCondition::clamped(),
        EndCondition::clamped(),
    );
    let pr = p.element.props()[0];
    let ca = (pr.e / pr.rho).sqrt();
    let fa = freqs(&p, 30_000.0, ModeMotion::Axial, Axis::Z);
    assert_eq!(fa.len(), 5, "{fa:?}");
    for (n, f) in fa.iter().enumerate() {
        assert_relative_eq!(*f, (n + 1) as f64 * ca / (2.0 * l), max_relative = 1e-9);
    }
    let ct = ((pr.g * pr.j_t + t * pr.i_p / pr.area) / (pr.rho * pr.i_p)).sqrt();
    let ft = freqs(&p, 20_000.0, ModeMotion::Torsion, Axis::Z);
    assert!(!ft.is_empty());
    for (n, f) in ft.iter().enumerate() {
        assert_relative_eq!(*f, (n + 1) as f64 * ct / (2.0 * l), max_relative = 1e-9);
    }
    // clamped-free rod: (2n - 1) c / 4L
    let p = fibre_problem(
        &m,
        l,
        r,
        t,
        EndCondition::clamped(),
        EndCondition::body(0.0, 0.0, 0.0, 0.0),
    );
    let fa = freqs(&p, 20_000.0, ModeMotion::Axial, Axis::Z);
    for (n, f) in fa.iter().enumerate() {
        assert_relative_eq!(*f, (2 * n + 1) as f64 * ca / (4.0 * l), max_relative = 1e-9);
    }
}

#[test]
fn free_end_mass_on_a_string_is_a_pendulum() {
    let mut m = mat("fused-silica");
    m.density_kg_m3 *= 1e-4; // a very light wire
    let (l, r, mass) = (0.6, 100e-6, 4.0);
    let p = fibre_problem(
        &m,
        l,
        r,
        mass * G_N,
        EndCondition::clamped(),
        EndCondition::body(mass, 0.0, 0.0, 0.0),
    );
    let f = freqs(&p, 10.0, ModeMotion::Bending, Axis::X);
    assert_eq!(f.len(), 1, "{f:?}");
    let lam = (p.element.props()[0].e * p.element.props()[0].i_a / (mass * G_N)).sqrt();
    // bending stiffens the pendulum by the clamp (about lambda / 2L)
    assert_relative_eq!(
        f[0],
        (G_N / l).sqrt() / (2.0 * PI),
        max_relative = 2.0 * lam / l + 1e-5
    );
}

#[test]
fn splitting_a_section_changes_nothing() {
    let m = mat("niobium");
    let one = presets::ribbon(&m, 0.3, 100e-6, 6e-3, 0.0);
    let mut three = Vec::new();
    for len in [0.05, 0.15, 0.1] {
        let mut s = one[0].clone();
        s.length = len;
        three.push(s);
    }
    let t = 7.5 * G_N;
    let mk = |s: Vec<Section>| {
        ElementProblem::new(
            Element::new("r", s, LossOptions::default()).unwrap(),
            t,
            EndCondition::clamped(),
            EndCondition::body(7.5, 0.01, 0.0, 0.0),
        )
        .unwrap()
    };
    let (a, b) = (mk(one), mk(three));
    let fa = a.frequencies(3000.0, None).unwrap();
    let fb = b.frequencies(3000.0, None).unwrap();
    assert_eq!(fa.len(), fb.len());
    for (x, y) in fa.iter().zip(&fb) {
        assert_eq!(x.1, y.1);
        assert_relative_eq!(x.0, y.0, max_relative = 1e-9);
    }
    // and the end stiffness of the element is the same
    let w = 2.0 * PI * 123.4;
    let da = a
        .element
        .end_dynamic_stiffness(w, t, LossSelect::ALL)
        .unwrap();
    let db = b
        .element
        .end_dynamic_stiffness(w, t, LossSelect::ALL)
        .unwrap();
    for r in 0..12 {
        for c in 0..12 {
            let s = da[r][r].norm().max(da[c][c].norm()).sqrt()
                * db[r][r].norm().max(db[c][c].norm()).sqrt();
            assert!(
                (da[r][c] - db[r][c]).norm() <= 1e-9 * s.max(1e-300),
                "{r} {c}: {} vs {}",
                da[r][c],
                db[r][c]
            );
        }
    }
}

fn tm_problem(angle: f64) -> ElementProblem {
    let m = mat("niobium");
    let mut s = presets::orthogonal_ribbon(&m, 0.3, 0.01, 100e-6, 6e-3);
    s[1].angle = angle;
    let el = Element::new(
        "o",
        s,
        LossOptions {
            n_elements: 4,
            ..Default::default()
        },
    )
    .unwrap();
    ElementProblem::new(
        el,
        7.5 * G_N,
        EndCondition::clamped(),
        EndCondition::body(7.5, 0.02, 10.0, 0.5),
    )
    .unwrap()
}

#[test]
fn energy_identity_orthogonality_and_dilution() {
    for angle in [PI / 2.0, 0.5] {
        let p = tm_problem(angle);
        let opts = ModeOptions {
            f_max_hz: 1500.0,
            ..Default::default()
        };
        let ms = p.modes(&opts).unwrap();
        assert!(ms.modes.len() > 8);
        for m in &ms.modes {
            let w = 2.0 * PI * m.frequency_hz;
            let e = &m.energies;
            assert_relative_eq!(e.kinetic_norm, 1.0, max_relative = 1e-9);
            // Rayleigh: 2 (E_el + E_tens + E_spring) = w^2 for a mass-normalised mode
            assert_relative_eq!(
                2.0 * (e.elastic + e.tension + e.spring),
                w * w,
                max_relative = 1e-9
            );
            assert!((0.0..=1.0).contains(&m.dilution), "{}", m.dilution);
            assert!(m.loss_angle > 0.0 && m.q.unwrap() > 0.0);
            assert!(m.end_amplitude_sq[0] == 0.0 && m.end_amplitude_sq[1].is_finite());
        }
        for g in p.element.groups() {
            let pieces = ms.pieces_of(g).unwrap();
            let wg = 2.0 * PI * opts.f_max_hz;
            let of: Vec<_> = ms.modes.iter().filter(|m| m.group == g).collect();
            for (i, a) in of.iter().enumerate() {
                for b in of.iter().skip(i + 1) {
                    let ip = p.mass_inner(
                        g,
                        pieces,
                        wg,
                        (2.0 * PI * a.frequency_hz, &a.nodal),
                        (2.0 * PI * b.frequency_hz, &b.nodal),
                    );
                    assert!(
                        ip.abs() < 1e-9,
                        "{g:?} {} {}: {ip}",
                        a.frequency_hz,
                        b.frequency_hz
                    );
                }
            }
        }
    }
}

#[test]
fn end_stiffness_reproduces_the_problem_count() {
    // The assembly's view: J = J0(element clamped) + s(D_bottom + body).
    for angle in [PI / 2.0, 0.5] {
        let p = tm_problem(angle);
        let el = &p.element;
        let b = p.bottom;
        for f in [0.3, 3.0, 150.0, 450.0, 1234.5, 2999.0] {
            let w = 2.0 * PI * f;
            let mut n_problem = 0;
            for g in el.groups() {
                n_problem += p.count_modes_below(g, w).unwrap();
            }
            let d = el
                .end_dynamic_stiffness(w, p.tension, LossSelect::NONE)
                .unwrap();
            let mut a = vec![0.0; 36];
            for r in 0..6 {
                for c in 0..6 {
                    a[r * 6 + c] = d[6 + r][6 + c].re;
                }
                a[r * 6 + r] += if r < 3 {
                    b.spring - b.mass * w * w
                } else {
                    b.rotational_spring - b.inertia * w * w
                };
            }
            let s = sym_inertia(&mut a, 6).neg;
            let j0 = el.clamped_modes_below(w, p.tension).unwrap();
            assert_eq!(n_problem, j0 + s, "angle {angle} f {f}");
        }
    }
}

#[test]
fn end_stiffness_signs_and_symmetry() {
    // Untensioned: rigid translations and rigid rotations cost nothing.
    let m = mat("niobium");
    let el = Element::new(
        "r",
        presets::ribbon(&m, 0.3, 100e-6, 6e-3, 0.4),
        LossOptions::default(),
    )
    .unwrap();
    let d = el
        .end_dynamic_stiffness(0.0, 0.0, LossSelect::NONE)
        .unwrap();
    let l = 0.3;
    let th = 1e-3;
    // rotation about y by th: top (height L) moves ux = th L; both ends ry = th
    let mut u = [0.0; 12];
    u[0] = th * l;
    u[4] = th;
    u[10] = th;
    // rotation about x: top moves uy = -th L; rx = th
    let mut v = [0.0; 12];
    v[1] = -th * l;
    v[3] = th;
    v[9] = th;
    let scale = d[4][4].re * th;
    for r in 0..12 {
        let fu: f64 = (0..12).map(|c| d[r][c].re * u[c]).sum();
        let fv: f64 = (0..12).map(|c| d[r][c].re * v[c]).sum();
        assert!(
            fu.abs() < 1e-9 * scale && fv.abs() < 1e-9 * scale,
            "{r}: {fu} {fv}"
        );
        for c in 0..12 {
            assert_eq!(d[r][c], d[c][r]);
        }
    }
    // tension adds the string stiffness T/L to lateral translation
    let t = 50.0;
    let dt = el.end_dynamic_stiffness(0.0, t, LossSelect::NONE).unwrap();
    let pr = el.props()[0];
    let kx = dt[0][0].re - d[0][0].re;
    assert!((kx / (t / l) - 1.0).abs() < 0.05, "{kx}");
    // axial: E A / L
    assert_relative_eq!(d[2][2].re, pr.e * pr.area / l, max_relative = 1e-12);
    // loss makes the imaginary part positive on the diagonal
    let dl = el
        .end_dynamic_stiffness(2.0 * PI * 10.0, t, LossSelect::ALL)
        .unwrap();
    for r in 0..12 {
        assert!(dl[r][r].im > 0.0, "{r}: {}", dl[r][r]);
    }
}

#[test]
fn bad_input_is_an_error_or_empty() {
    let m = mat("fused-silica");
    // zero-length section
    assert!(Element::new("z", presets::fibre(&m, 0.0, 1e-4), LossOptions::default()).is_err());
    // thinner than the dissipation depth
    let e = Element::new(
        "t",
        presets::ribbon(&m, 0.3, 20e-6, 3e-3, 0.0),
        LossOptions::default(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("thickness"), "{e}");
    // f_max below the first mode: empty, valid
    let p = fibre_problem(
        &m,
        0.4,
        236e-6,
        72.6,
        EndCondition::clamped(),
        EndCondition::clamped(),
    );
    let r = p
        .modes(&ModeOptions {
            f_max_hz: 100.0,
            ..Default::default()
        })
        .unwrap();
    assert!(r.modes.iter().all(|m| m.motion != ModeMotion::Bending));
    assert!(p
        .modes(&ModeOptions {
            f_max_hz: -1.0,
            ..Default::default()
        })
        .is_err());
    assert!(p
        .modes(&ModeOptions {
            f_max_hz: f64::NAN,
            ..Default::default()
        })
        .is_err());
    // zero tension with clamped ends: a beam, fine
    let p = fibre_problem(
        &m,
        0.4,
        236e-6,
        0.0,
        EndCondition::clamped(),
        EndCondition::clamped(),
    );
    let r = p
        .modes(&ModeOptions {
            f_max_hz: 100.0,
            ..Default::default()
        })
        .unwrap();
    assert!(r
        .modes
        .iter()
        .all(|m| m.frequency_hz.is_finite() && m.dilution.is_finite()));
    // negative tension
    assert!(ElementProblem::new(
        p.element.clone(),
        -1.0,
        EndCondition::clamped(),
        EndCondition::clamped()
    )
    .is_err());
}

#[test]
fn modal_and_exact_thermal_noise() {
    use crate::element::noise::End;
    let m = mat("fused-silica");
    let opts = ModeOptions {
        f_max_hz: 40_000.0,
        motions: Some(vec![ModeMotion::Bending]),
        ..Default::default()
    };
    // Without tension the loss is proportional to the stiffness (modal
    // damping is diagonal) and eq. 3.9 is exact away from overlaps.
    let p = fibre_problem(
        &m,
        0.4,
        236e-6,
        0.0,
        EndCondition::clamped(),
        EndCondition::body(7.4, 0.03, 0.0, 0.0),
    );
    let modes = p.modes(&opts).unwrap();
    let f = [3.0, 30.0, 300.0, 800.0, 1400.0, 2500.0];
    let exact = p.thermal_noise_exact(End::Bottom, Axis::X, &f).unwrap();
    let modal = p.thermal_noise_modal(&modes, End::Bottom, Axis::X, &f);
    for ((fi, e), mo) in f.iter().zip(&exact).zip(&modal) {
        assert!(
            (mo / e - 1.0).abs() < 1e-4,
            "{fi} Hz: modal {mo:e} exact {e:e}"
        );
    }
    // Under tension the bending loss sits at the clamps and couples the
    // modes (off-diagonal modal damping, neglected by eq. 3.9): the two
    // agree on the resonances, where one mode dominates.
    let p = fibre_problem(
        &m,
        0.4,
        236e-6,
        7.4 * G_N,
        EndCondition::clamped(),
        EndCondition::body(7.4, 0.03, 0.0, 0.0),
    );
    let modes = p.modes(&opts).unwrap();
    for md in modes.of(ModeMotion::Bending, Axis::X).iter().take(6) {
        let f = [md.frequency_hz];
        let e = p.thermal_noise_exact(End::Bottom, Axis::X, &f).unwrap()[0];
        let mo = p.thermal_noise_modal(&modes, End::Bottom, Axis::X, &f)[0];
        assert!(e.is_finite() && e > 0.0);
        assert!(
            (mo / e - 1.0).abs() < 0.02,
            "{} Hz: modal {mo:e} exact {e:e}",
            f[0]
        );
        let off = p
            .thermal_noise_exact(End::Bottom, Axis::X, &[f[0] * 1.05])
            .unwrap()[0];
        assert!(e > 1e3 * off, "{e:e} {off:e}");
    }
}

/// Flexure length at which the bar-flexure's pendulum dilution is 10 %
/// above that of the plain ribbon (thesis sec. 4.2, Table 4.1).
fn min_flexure_length(m: &Material, t: f64, w: f64, load: f64) -> f64 {
    let tension = load * G_N;
    let l = 0.3;
    let dil = |s: Vec<Section>| {
        let el = Element::with_thin_sections("b", s, LossOptions::default(), true).unwrap();
        let p = ElementProblem::new(
            el,
            tension,
            EndCondition::clamped(),
            EndCondition::clamped(),
        )
        .unwrap();
        p.pendulum_dilution(Group::BendX, Some(0.0), Some(0.0))
            .unwrap()
            .dilution
    };
    let d_ribbon = dil(presets::ribbon(m, l, t, w, 0.0));
    // an (almost) infinitely stiff bar: 20 mm thick
    let ratio = |lf: f64| dil(presets::bar_flexure(m, l, lf, t, w, 20e-3)) / d_ribbon;
    let (mut a, mut b) = (1e-5, 0.02);
    assert!(ratio(a) > 1.1 && ratio(b) < 1.1);
    for _ in 0..50 {
        let c = 0.5 * (a + b);
        if ratio(c) > 1.1 {
            a = c;
        } else {
            b = c;
        }
    }
    0.5 * (a + b)
}

#[test]
fn pendulum_dilution_of_a_ribbon_and_table_4_1() {
    // A uniform ribbon clamped at both ends: D = lambda / L to first order
    // (each clamp stores F_T lambda theta^2 / 4).
    let nb = mat("niobium");
    let (l, t, w, tension) = (0.3, 100e-6, 6e-3, 7.5 * G_N);
    let el = Element::new(
        "r",
        presets::ribbon(&nb, l, t, w, 0.0),
        LossOptions::default(),
    )
    .unwrap();
    let p = ElementProblem::new(
        el,
        tension,
        EndCondition::clamped(),
        EndCondition::clamped(),
    )
    .unwrap();
    let d = p
        .pendulum_dilution(Group::BendX, Some(0.0), Some(0.0))
        .unwrap();
    let pr = p.element.props()[0];
    let lam = (pr.e * pr.i_a / tension).sqrt();
    assert_relative_eq!(d.dilution, lam / l, max_relative = 5.0 * lam / l);
    // free to rotate at the bottom: one clamp, lambda / 2L
    let d1 = p.pendulum_dilution(Group::BendX, Some(0.0), None).unwrap();
    assert_relative_eq!(d1.dilution, lam / (2.0 * l), max_relative = 5.0 * lam / l);
    // Table 4.1 (infinitely stiff central bar; thesis values read from
    // Figs. 4.3-4.5): 1.5 mm, 2 mm, 0.5 mm (lower than 8 % there).
    let fs = mat("fused-silica");
    let a = min_flexure_length(&fs, 100e-6, 5.5e-3, 7.5);
    let b = min_flexure_length(&nb, 100e-6, 6e-3, 7.5);
    let c = min_flexure_length(&nb, 25e-6, 3e-3, 4.2 / 4.0);
    eprintln!(
        "Table 4.1: fused silica 100 um {:.2} mm, niobium 100 um {:.2} mm, niobium 25 um {:.2} mm",
        a * 1e3,
        b * 1e3,
        c * 1e3
    );
    assert!(a > 1.0e-3 && a < 2.0e-3, "{a}");
    assert!(b > 1.5e-3 && b < 2.5e-3, "{b}");
    assert!(c < 0.5e-3, "{c}");
}

#[test]
fn tapered_fibre_without_taper_is_a_fibre_and_poisson_raises_table_3_2() {
    let m = mat("fused-silica");
    let t = 7.4 * G_N;
    let mk = |s: Vec<Section>| {
        ElementProblem::new(
            Element::new("t", s, LossOptions::default()).unwrap(),
            t,
            EndCondition::clamped(),
            EndCondition::clamped(),
        )
        .unwrap()
    };
    let a = mk(presets::fibre(&m, 0.4, 236e-6))
        .frequencies(3000.0, None)
        .unwrap();
    let b = mk(presets::tapered_fibre(&m, 0.4, 236e-6, 236e-6, 7))
        .frequencies(3000.0, None)
        .unwrap();
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(&b) {
        assert_relative_eq!(x.0, y.0, max_relative = 1e-9);
    }
    // a real taper (thicker at the top) changes the modes but not their count
    let c = mk(presets::tapered_fibre(&m, 0.4, 300e-6, 200e-6, 10))
        .frequencies(3000.0, None)
        .unwrap();
    assert!(!c.is_empty());
    // Poisson correction (sec. 3.3): lighter per loaded length, thinner:
    // the string-like modes rise, towards the ANSYS column of Table 3.2.
    let mut s = presets::fibre(&m, 0.4, 236e-6);
    crate::model::element::poisson_correct(&mut s, t);
    let f0 = a.iter().find(|x| x.1 == Group::BendX).unwrap().0;
    let f1 = mk(s)
        .frequencies(600.0, Some(vec![ModeMotion::Bending]))
        .unwrap()[0]
        .0;
    assert!(f1 > f0 && f1 < f0 * 1.01, "{f0} {f1}");
}

#[test]
fn file_errors_name_the_field() {
    use crate::model::element::ElementFile;
    let db = MaterialDb::embedded();
    let base = |sec: &str, head: &str| {
        format!("[element]\nname = \"e\"\n{head}\n[[element.section]]\n{sec}\n")
    };
    let cases = [
        (base("length = \"0.4 m\"\nmaterial = \"unobtainium\"\nfibre = { radius = \"236 um\" }", "load = \"7 kg\""), "unobtainium"),
        (base("length = \"0 m\"\nmaterial = \"fused-silica\"\nfibre = { radius = \"236 um\" }", "load = \"7 kg\""), "length"),
        (base("length = \"0.4 m\"\nmaterial = \"fused-silica\"\nfibre = { radius = \"236 um\" }", ""), "tension"),
        (base("length = \"0.4 m\"\nmaterial = \"fused-silica\"\nfibre = { radius = \"236 kg\" }", "load = \"7 kg\""), "length"),
        (base("length = \"0.4 m\"\nmaterial = \"fused-silica\"\nribbon = { thickness = \"20 um\", width = \"3 mm\" }", "load = \"7 kg\""), "thickness"),
        (base("length = \"0.4 m\"\nmaterial = \"fused-silica\"\nfibre = { radius = \"236 um\" }", "tension = \"0 N\"\ntop = \"free\"\nbottom = \"free\""), "tension"),
    ];
    for (text, needle) in cases {
        let r = ElementFile::parse(&text).and_then(|f| f.problem(&db));
        let e = r.unwrap_err().to_string();
        assert!(e.contains(needle), "{e} should mention {needle}");
    }
    // a valid file with a body end and an angle
    let text = base(
        "length = \"0.3 m\"\nmaterial = \"niobium\"\nribbon = { thickness = \"100 um\", width = \"6 mm\", thin_along = \"30 deg\" }",
        "tension = \"73.5 N\"\nbottom = { mass = \"7.5 kg\", inertia = \"0.05 kg m^2\" }",
    );
    let p = ElementFile::parse(&text).unwrap().problem(&db).unwrap();
    assert!(!p.element.aligned());
    assert_relative_eq!(p.element.sections[0].angle, PI / 6.0, max_relative = 1e-12);
    let m = p
        .modes(&ModeOptions {
            f_max_hz: 500.0,
            ..Default::default()
        })
        .unwrap();
    assert!(m.modes.iter().any(|m| m.group == Group::Coupled));
}

#[test]
fn thick_rod_at_10_khz_is_the_clamped_beam() {
    // A 5 mm radius silica rod, 0.4 m, no tension: roots of cos x cosh x = 1.
    let m = mat("fused-silica");
    let (l, r) = (0.4, 5e-3);
    let p = fibre_problem(
        &m,
        l,
        r,
        0.0,
        EndCondition::clamped(),
        EndCondition::clamped(),
    );
    let pr = p.element.props()[0];
    let c = (pr.e * pr.i_a / pr.rho_l).sqrt() / (l * l) / (2.0 * PI);
    let f = freqs(&p, 10_000.0, ModeMotion::Bending, Axis::X);
    // characteristic function in a bounded form: cos x - 1/cosh x
    let g = |x: f64| x.cos() - 1.0 / x.cosh();
    let mut roots = Vec::new();
    let mut x = 1.0;
    while roots.len() < f.len() + 1 {
        let (a, b) = (x, x + 0.01);
        if g(a) * g(b) < 0.0 {
            let (mut lo, mut hi) = (a, b);
            for _ in 0..100 {
                let mid = 0.5 * (lo + hi);
                if g(lo) * g(mid) <= 0.0 {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            roots.push(0.5 * (lo + hi));
        }
        x = b;
    }
    assert!(f.len() >= 4, "{f:?}");
    for (fi, b) in f.iter().zip(&roots) {
        assert_relative_eq!(*fi, b * b * c, max_relative = 1e-9);
    }
    assert!(roots[f.len()].powi(2) * c >= 10_000.0);
}

#[test]
fn closed_form_clamped_mode_loss_matches_the_quadrature() {
    // The single-section closed form (Rayleigh derivative of the
    // characteristic function, beam::beam_clamped_dilution) against the
    // mode shape's energies by Gauss-Legendre quadrature
    // (ElementProblem::mode_at_frequency), for an AIGO-like niobium ribbon
    // (string-like, dilution ~ 2 / (k_e l)), a stiff untensioned steel rod
    // (dilution 1) and a fused-silica fibre, every motion.
    let cases = [
        (
            presets::ribbon(&mat("niobium"), 0.3, 25e-6, 3e-3, 0.0),
            10.3,
            3000.0,
        ),
        (presets::fibre(&mat("steel-c85"), 0.2, 1e-3), 0.0, 20000.0),
        (
            presets::fibre(&mat("fused-silica"), 0.6, 200e-6),
            100.0,
            8000.0,
        ),
    ];
    for (sections, t, fmax) in cases {
        let el = Element::new("e", sections, LossOptions::default()).unwrap();
        let p = ElementProblem::new(
            el.clone(),
            t,
            EndCondition::clamped(),
            EndCondition::clamped(),
        )
        .unwrap();
        let opts = ModeOptions {
            f_max_hz: fmax,
            ..Default::default()
        };
        let ms = p.modes(&opts).unwrap();
        assert!(ms.modes.len() >= 4, "{}", ms.modes.len());
        for m in &ms.modes {
            // the clamped frequency to 1e-15 (the search's is 1e-10; the
            // closed form is a derivative at the root) by bisection on the
            // closed-form count
            let w0 = 2.0 * PI * m.frequency_hz;
            let n0 = el.clamped_modes_below(w0 * (1.0 - 1e-8), t).unwrap();
            let (mut lo, mut hi) = (w0 * (1.0 - 1e-8), w0 * (1.0 + 1e-8));
            assert!(el.clamped_modes_below(hi, t).unwrap() > n0);
            while hi - lo > 1e-15 * hi {
                let mid = 0.5 * (lo + hi);
                if el.clamped_modes_below(mid, t).unwrap() > n0 {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            let w = 0.5 * (lo + hi);
            let q = p.mode_at_frequency(m.group, w).unwrap();
            let (phi, dil) = el
                .uniform_clamped_mode_loss(m.group, w, t)
                .expect("single aligned section");
            assert_relative_eq!(dil, q.dilution, max_relative = 1e-9);
            assert_relative_eq!(phi, q.loss_angle, max_relative = 1e-9);
            if t == 0.0 {
                assert_relative_eq!(dil, 1.0, max_relative = 1e-14);
            }
        }
    }
    // string limit: the stiff clamped string's frequencies
    // w_n = w_n,string (1 + 2 / lambda + (4 + n^2 pi^2 / 2) / lambda^2),
    // lambda = l sqrt(T / E I) (Fletcher 1964), and E I d/d(E I) =
    // (1 / 2 lambda) d/d(1 / lambda) give the violin-mode dilution
    // 2 / lambda + (4 + n^2 pi^2) / lambda^2 + O(lambda^-3) (the leading
    // terms of Gonzalez and Saulson 1994, Cagnoli et al. 2000)
    let el = Element::new(
        "r",
        presets::ribbon(&mat("niobium"), 0.3, 25e-6, 3e-3, 0.0),
        LossOptions::default(),
    )
    .unwrap();
    let pr = el.props()[0];
    let (t, l) = (10.3, 0.3);
    let ei = pr.e * pr.i_a;
    let lambda = l * (t / ei).sqrt();
    let p = ElementProblem::new(el, t, EndCondition::clamped(), EndCondition::clamped()).unwrap();
    let f = freqs(&p, 2000.0, ModeMotion::Bending, Axis::X);
    assert!(f.len() >= 5);
    for (i, fi) in f.iter().enumerate() {
        let n = (i + 1) as f64;
        // the search's 1e-10 frequency is ample for a 1e-6 comparison
        let d = beam::beam_clamped_dilution(ei, t, pr.rho_l, l, 2.0 * PI * fi).unwrap();
        let asym = 2.0 / lambda + (4.0 + (n * PI).powi(2)) / lambda.powi(2);
        let next = (1.0 + (n * PI).powi(2)).powi(2) / lambda.powi(2);
        assert_relative_eq!(d, asym, max_relative = next);
        assert!(
            (d - asym).abs() < 0.1 * (d - 2.0 / lambda),
            "{n}: {d} {asym}"
        );
    }
}

#[test]
fn real_loss_free_end_stiffness_is_the_complex_one() {
    // The loss-free end stiffness runs in real arithmetic; the complex
    // evaluation with zero loss angles must give the same matrix (to the
    // rounding of complex division), for an aligned ribbon and a turned
    // two-section element.
    let m = mat("niobium");
    let turned = {
        let mut s = presets::orthogonal_ribbon(&m, 0.3, 0.01, 100e-6, 6e-3);
        s[1].angle = 0.5;
        s
    };
    for sections in [presets::ribbon(&m, 0.3, 25e-6, 3e-3, 0.0), turned] {
        let el = Element::new("e", sections, LossOptions::default()).unwrap();
        for f in [0.0, 0.7, 30.0, 333.3, 2999.0] {
            let w = 2.0 * PI * f;
            let re = el.end_dynamic_stiffness(w, 10.0, LossSelect::NONE).unwrap();
            let mut c = [[Complex64::new(0.0, 0.0); 12]; 12];
            el.end_stiffness_into::<Complex64>(w, 10.0, LossSelect::NONE, [true; 4], &mut c)
                .unwrap();
            let big = c.iter().flatten().fold(0.0f64, |a, z| a.max(z.norm()));
            for (rr, cr) in re.iter().zip(&c) {
                for (a, b) in rr.iter().zip(cr) {
                    assert_eq!(a.im, 0.0);
                    assert!((a.re - b.re).abs() <= 1e-12 * big, "{f} Hz: {a} vs {b}");
                }
            }
        }
    }
}

#[test]
fn condensing_all_internal_nodes_at_once_matches_the_series_condensation() {
    // The fallback at a section's own resonance (Element::end_stiffness_pieces:
    // sections cut into pieces where needed, all internal nodes condensed
    // in one Schur complement) against the sequential series condensation,
    // on a 3-section fibre, loss-free and with loss, away from the sections'
    // resonances and 1e-6 from section[0]'s first clamped frequency (where
    // its matrix is large and both condensations cancel it). Tolerance
    // 1e-8 of the largest entry: the two are the same exact algebra in a
    // different order, with rounding amplified near the section's pole.
    let m = mat("fused-silica");
    let sections = vec![
        Section {
            length: 0.02,
            profile: Profile::Round { radius: 400e-6 },
            material: m.clone(),
            angle: 0.0,
        },
        Section {
            length: 0.55,
            profile: Profile::Round { radius: 205e-6 },
            material: m.clone(),
            angle: 0.0,
        },
        Section {
            length: 0.02,
            profile: Profile::Round { radius: 400e-6 },
            material: m.clone(),
            angle: 0.0,
        },
    ];
    let el = Element::new("f", sections.clone(), LossOptions::default()).unwrap();
    let neck = Element::new("n", sections[..1].to_vec(), LossOptions::default()).unwrap();
    let t = 98.0;
    // section[0]'s first clamped frequency (its own J0 jump), by bisection
    let (mut a, mut b) = (1.0_f64, 1e7_f64);
    while b - a > 1e-13 * b {
        let mid = 0.5 * (a + b);
        if neck.clamped_modes_below(mid, t).unwrap() >= 1 {
            b = mid;
        } else {
            a = mid;
        }
    }
    for w in [
        2.0 * PI * 300.0,
        2.0 * PI * 4000.0,
        b * (1.0 - 1e-6),
        b * (1.0 + 1e-6),
    ] {
        for loss in [LossSelect::NONE, LossSelect::ALL] {
            let fast = el.end_dynamic_stiffness(w, t, loss).unwrap();
            let mut out = [[Complex64::new(0.0, 0.0); 12]; 12];
            el.end_stiffness_pieces::<Complex64>(w, t, loss, [true; 4], &mut out)
                .unwrap();
            let big = fast.iter().flatten().map(|z| z.norm()).fold(0.0, f64::max);
            for r in 0..12 {
                for c in 0..12 {
                    assert!(
                        (out[r][c] - fast[r][c]).norm() <= 1e-8 * big,
                        "w {w}: [{r}][{c}] {} vs {}",
                        out[r][c],
                        fast[r][c]
                    );
                }
            }
        }
    }
}

#[test]
fn stress_thermoelastic_laws_are_cached_at_the_section_stresses() {
    // A tapered fused-silica fibre (400 um ends, 205 um middle) at the
    // aLIGO fibre tension: the ends sit near the stress that cancels the
    // thermoelastic strength, the middle well above it. Cagnoli and Willems
    // 2002: Delta = E T / (rho C) (alpha - sigma dlnE/dT)^2, sigma = T / A,
    // written out here; the cached laws must give it and the per-call
    // computation of the tension-dependent option must agree exactly.
    let m = mat("fused-silica");
    let sec = |l: f64, r: f64| Section {
        length: l,
        profile: Profile::Round { radius: r },
        material: m.clone(),
        angle: 0.0,
    };
    let sections = vec![sec(0.045, 400e-6), sec(0.5, 205e-6), sec(0.045, 400e-6)];
    let tension = 39.6 * G_N / 4.0;
    let mut el = Element::new("taper", sections, LossOptions::default()).unwrap();
    let linear = el.section_loss(
        0,
        Motion::Bending(BendDir::AcrossThickness),
        20.0,
        tension,
        LossSelect::ALL,
    );
    el.set_thermoelastic_stress(Some(tension));
    assert!(el.nonlinear_thermoelastic);
    let te_only = LossSelect {
        bulk: false,
        surface: false,
        ..LossSelect::ALL
    };
    for (i, r) in [400e-6, 205e-6, 400e-6].iter().enumerate() {
        let sigma = tension / (PI * r * r);
        let t = m.temperature_k;
        let c = m.thermal_expansion_per_k - sigma * m.dlne_dt_per_k / m.youngs_modulus_pa;
        let delta =
            m.youngs_modulus_pa * t * c * c / (m.density_kg_m3 * m.specific_heat_j_per_kg_k);
        let p = Profile::Round { radius: *r };
        let motion = Motion::Bending(BendDir::AcrossThickness);
        let tau = crate::material::loss::thermoelastic_tau(&m, &p, motion).unwrap();
        for f in [1.0, 20.0, 300.0] {
            let wt = 2.0 * PI * f * tau;
            let want = delta * wt / (1.0 + wt * wt);
            let got = el.section_loss(i, motion, f, tension, te_only);
            assert_relative_eq!(got, want, max_relative = 1e-12);
            // a tension other than the cached one takes the per-call path
            let other = el.section_loss(i, motion, f, 2.0 * tension, te_only);
            let s2 = 2.0 * sigma;
            let c2 = m.thermal_expansion_per_k - s2 * m.dlne_dt_per_k / m.youngs_modulus_pa;
            assert_relative_eq!(other, want * (c2 / c).powi(2), max_relative = 1e-12);
        }
    }
    // the ends' strength is nearly cancelled: far below the linear one
    let stressed = el.section_loss(
        0,
        Motion::Bending(BendDir::AcrossThickness),
        20.0,
        tension,
        LossSelect::ALL,
    );
    assert!(stressed < linear, "{stressed} vs {linear}");
    // and back to linear
    el.set_thermoelastic_stress(None);
    assert!(!el.nonlinear_thermoelastic);
    let back = el.section_loss(
        0,
        Motion::Bending(BendDir::AcrossThickness),
        20.0,
        tension,
        LossSelect::ALL,
    );
    assert_eq!(back, linear);
}
