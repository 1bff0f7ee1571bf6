//! The 6-DOF aLIGO-like quad with blades (examples/assembly/aligo-quad.toml):
//! blade bounce closed form, and the longitudinal force response against the
//! 1-D chain (examples/assembly/quad-1d.toml) and pygwinc 0.6.2
//! (validation/quad/pygwinc_quad.json).

mod common;

use gwsus::model::assembly::{apply_overrides, load_model};
use gwsus::model::chain::load_chain;
use gwsus::modes::{Direction, Dof, ModeMotion};
use num_complex::Complex64 as C;
use serde::Deserialize;
use std::f64::consts::PI;

const QUAD6: &str = include_str!("../../../examples/assembly/aligo-quad.toml");
const QUAD1: &str = include_str!("../../../examples/assembly/quad-1d.toml");
const JSON: &str = include_str!("../../../validation/quad/pygwinc_quad.json");

#[derive(Deserialize)]
struct Reference {
    freq_hz: Vec<f64>,
    /// pygwinc's vertical-to-horizontal coupling angle, rad
    theta: f64,
    h_tf_re: Vec<f64>,
    h_tf_im: Vec<f64>,
}

fn one_stage(elements: &str) -> String {
    common::one_stage_on_blades(elements, "")
}

#[test]
fn blade_stage_bounce_is_blade_and_wire_in_series() {
    // f_V = sqrt(N k_s / m) / 2 pi, 1/k_s = 1/k_blade + L / (E A)
    let kw = 212e9 * PI * 150e-6f64.powi(2) / 0.4;
    let ks = 800.0 * kw / (800.0 + kw);
    let want = (4.0 * ks / 10.0).sqrt() / (2.0 * PI);
    let a = load_model(&one_stage("massless")).unwrap().assembly;
    let modes = a.lumped().unwrap().modes().unwrap();
    let v = modes.iter().find(|m| m.dof == Dof::V).unwrap().frequency_hz;
    assert!((v / want - 1.0).abs() < 1e-6, "lumped bounce {v} vs {want}");
    // exact elements: the same to the order of the wire mass (0.2 g of 10 kg)
    let a = load_model(&one_stage("exact")).unwrap().assembly;
    let modes = a.modes(20.0).unwrap();
    let v = modes
        .iter()
        .map(|m| m.frequency_hz)
        .min_by(|x, y| (x / want - 1.0).abs().total_cmp(&(y / want - 1.0).abs()))
        .unwrap();
    assert!((v / want - 1.0).abs() < 1e-3, "exact bounce {v} vs {want}");
}

/// Largest |a/b - 1| over frequencies at least 2 % away from every entry of
/// `res` (Hz).
fn worst(f: &[f64], a: &[f64], b: &[f64], res: &[f64]) -> (f64, f64) {
    let mut w = (0.0, 0.0);
    for i in 0..f.len() {
        if res.iter().any(|r| (f[i] / r - 1.0).abs() < 0.02) {
            continue;
        }
        let d = (a[i] / b[i] - 1.0).abs();
        if d > w.0 {
            w = (d, f[i]);
        }
    }
    w
}

/// Longitudinal force on the test mass to its longitudinal displacement,
/// |x/F|, 300 points 5 Hz - 3 kHz, skipping 2 % around every mode of the
/// 6-DOF model below 3 kHz (pitch couples into L in 6 DOF, but only near
/// the pitch modes, all below 5 Hz).
#[test]
fn quad_6dof_longitudinal_response_agrees_with_chain_and_pygwinc() {
    let r: Reference = serde_json::from_str(JSON).unwrap();
    let f: Vec<f64> = r.freq_hz.iter().step_by(10).copied().collect();
    let py: Vec<f64> = r
        .h_tf_re
        .iter()
        .zip(&r.h_tf_im)
        .step_by(10)
        .map(|(a, b)| C::new(*a, *b).norm())
        .collect();
    let chain = load_chain(QUAD1).unwrap().response(&f).unwrap();
    let ch: Vec<f64> = chain.h_tf.iter().map(|c| c.norm()).collect();
    for (kind, text) in [
        ("massless", QUAD6.to_string()),
        (
            "exact",
            apply_overrides(QUAD6, &[("model.elements".into(), "exact".into())]).unwrap(),
        ),
    ] {
        let a = load_model(&text).unwrap().assembly;
        let d = a.parse_drive("tm.L").unwrap();
        let p = a.parse_probe("tm.L").unwrap();
        let h: Vec<f64> = a
            .transfer(&d, &p, &f)
            .unwrap()
            .iter()
            .map(|c| c.norm())
            .collect();
        let res: Vec<f64> = a
            .modes(3000.0)
            .unwrap()
            .iter()
            .map(|m| m.frequency_hz)
            .collect();
        let (dc, fc) = worst(&f, &h, &ch, &res);
        let (dp, fp) = worst(&f, &h, &py, &res);
        eprintln!("{kind}: vs chain {dc:.3e} at {fc:.1} Hz, vs pygwinc {dp:.3e} at {fp:.1} Hz");
        // measured 3.4e-4 (massless) and 3.6e-4 (exact); held to 0.1 %
        assert!(dc < 1e-3, "{kind} vs chain: {:.3} % at {fc} Hz", dc * 100.0);
        assert!(
            dp < 1e-3,
            "{kind} vs pygwinc: {:.3} % at {fp} Hz",
            dp * 100.0
        );
    }
}

/// The reference's points from 5 to 100 Hz (every `step`-th), as (indices,
/// frequencies).
fn band(r: &Reference, step: usize) -> (Vec<usize>, Vec<f64>) {
    let idx: Vec<usize> = (0..r.freq_hz.len())
        .step_by(step)
        .filter(|&i| r.freq_hz[i] < 100.0)
        .collect();
    let f = idx.iter().map(|&i| r.freq_hz[i]).collect();
    (idx, f)
}

/// The 6-DOF quad's thermal-noise PSD (m^2/Hz) along a beam tilted by
/// pygwinc's theta (so that it holds the vertical coupling), with the
/// elements and thermoelastic strength given, and its modes below 200 Hz.
fn quad6_noise(kind: &str, te: &str, theta: f64, f: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let beam = format!("[{}, 0, {}]", theta.cos(), theta.sin());
    let text = apply_overrides(
        QUAD6,
        &[
            ("readout.beam".into(), beam),
            ("model.elements".into(), kind.into()),
            ("model.thermoelastic".into(), te.into()),
        ],
    )
    .unwrap();
    let a = load_model(&text).unwrap().assembly;
    let n: Vec<f64> = a
        .thermal_noise_total(f)
        .unwrap()
        .iter()
        .map(|x| x * x)
        .collect();
    let res = a
        .modes(200.0)
        .unwrap()
        .iter()
        .map(|m| m.frequency_hz)
        .collect();
    (n, res)
}

/// How many of the frequencies in `lo..hi` Hz [`worst`] compares.
fn compared(f: &[f64], res: &[f64], lo: f64, hi: f64) -> usize {
    f.iter()
        .filter(|x| **x >= lo && **x < hi && !res.iter().any(|r| (*x / r - 1.0).abs() < 0.02))
        .count()
}

/// [`worst`] restricted to `lo..hi` Hz.
fn worst_in(f: &[f64], a: &[f64], b: &[f64], res: &[f64], lo: f64, hi: f64) -> (f64, f64) {
    let keep: Vec<usize> = (0..f.len()).filter(|&i| f[i] >= lo && f[i] < hi).collect();
    let pick = |v: &[f64]| keep.iter().map(|&i| v[i]).collect::<Vec<f64>>();
    worst(&pick(f), &pick(a), &pick(b), res)
}

#[test]
fn quad_6dof_noise_agrees_with_chain_of_the_same_physics() {
    // The 6-DOF model's thermal noise against the 1-D chain switched to
    // the 6-DOF model's physics: dilution from the bending length instead
    // of ifo.yaml's Dilution, the wires' axial compliance in series with
    // the blades, and the same thermoelastic strength in both (linear, and
    // the stress-dependent form of Cagnoli and Willems). Compared from 5 to
    // 100 Hz: the deviation at the top of the band grows as (f /
    // f_violin)^2 (massless wires have no distributed mass; pygwinc's
    // continuum fibre is a uniform beam with the end radius's bending
    // stiffness, the exact element the stepped taper).
    let r: Reference = serde_json::from_str(JSON).unwrap();
    let (_, f) = band(&r, 10);
    let mut t = QUAD1.to_string();
    for d in ["dilution = 87\n", "dilution = 80\n", "dilution = 106\n"] {
        t = t.replace(d, "");
    }
    t = t.replace("wire_vertical = false", "wire_vertical = true");
    for te in ["linear", "stress"] {
        let tc = t.replace("[chain]\n", &format!("[chain]\nthermoelastic = \"{te}\"\n"));
        let chain = load_chain(&tc).unwrap().response(&f).unwrap();
        // measured (linear / stress), 5-100 Hz: massless 6.3 / 6.2 %, exact
        // 4.4 / 4.3 %, all at the top of the band; 8-60 Hz: massless 2.5 /
        // 2.4 %, exact 1.8 / 1.8 %. With the same physics on both sides the
        // deviation is the wire inertia the chain's lumped stages and the
        // massless wires lack (growing as f^2 above the band's middle) and
        // the 6-DOF model's pitch and roll (below 8 Hz, near the pitch and
        // bounce modes): held to 7 % (massless) and 5 % (exact) over the
        // band, 3 % over 8-60 Hz, where neither enters much.
        for kind in ["massless", "exact"] {
            let (n6, res) = quad6_noise(kind, te, r.theta, &f);
            let (d, at) = worst(&f, &n6, &chain.noise, &res);
            let (dm, atm) = worst_in(&f, &n6, &chain.noise, &res, 8.0, 60.0);
            eprintln!(
                "{te} {kind}: noise PSD vs chain {d:.3e} at {at:.1} Hz (5-100 Hz, {} points), {dm:.3e} at {atm:.1} Hz (8-60 Hz, {} points)",
                compared(&f, &res, 0.0, 100.0),
                compared(&f, &res, 8.0, 60.0)
            );
            let tol = if kind == "exact" { 0.05 } else { 0.07 };
            assert!(d < tol, "{te} {kind}: {:.2} % at {at} Hz", d * 100.0);
            assert!(
                dm < 0.03,
                "{te} {kind}, 8-60 Hz: {:.2} % at {atm} Hz",
                dm * 100.0
            );
        }
    }
}

#[test]
fn quad_6dof_noise_with_stress_thermoelastic_agrees_with_pygwinc() {
    // Issue 12 item 6: with each section's equilibrium stress in its
    // thermoelastic strength (`[model] thermoelastic = "stress"`, the
    // example's setting), the 6-DOF quad's suspension thermal noise is
    // pygwinc's. pygwinc's upper stages take ifo.yaml's Dilution (87, 80,
    // 106); a 6-DOF model has no such input and gets L / d_bend (92.6, 87,
    // 121) from the wires' bending, which is what pygwinc itself computes
    // when Dilution is nan (suspQuad: "if not, calculate"), the reference's
    // `noise_total_dil_nan`. Against that, the same loss physics, within
    // 5 % from 5 to 100 Hz; against ifo.yaml's dilution, within 5 % from
    // 10 to 100 Hz (below, the upper stages' horizontal noise, 10 % higher
    // with pygwinc's smaller dilution, dominates). Exclusion: 2 % around
    // every local maximum of pygwinc's PSDs (validation/quad/README.md) and
    // around every mode of the 6-DOF model (it has pitch, roll and yaw,
    // which pygwinc has not).
    #[derive(Deserialize)]
    struct Noise {
        freq_hz: Vec<f64>,
        noise_total: Vec<f64>,
        noise_h: Vec<f64>,
        noise_v: Vec<f64>,
        noise_total_dil_nan: Vec<f64>,
        noise_h_dil_nan: Vec<f64>,
        noise_v_dil_nan: Vec<f64>,
    }
    let r: Reference = serde_json::from_str(JSON).unwrap();
    let p: Noise = serde_json::from_str(JSON).unwrap();
    let peaks = |y: &[f64]| -> Vec<f64> {
        (1..y.len() - 1)
            .filter(|&i| y[i] > y[i - 1] && y[i] > y[i + 1])
            .map(|i| p.freq_hz[i])
            .collect()
    };
    let mut py_res = Vec::new();
    for y in [
        &p.noise_total,
        &p.noise_h,
        &p.noise_v,
        &p.noise_total_dil_nan,
        &p.noise_h_dil_nan,
        &p.noise_v_dil_nan,
    ] {
        py_res.extend(peaks(y));
    }
    let (idx, f) = band(&r, 5);
    let at = |v: &[f64]| idx.iter().map(|&i| v[i]).collect::<Vec<f64>>();
    let (py, py_nan) = (at(&p.noise_total), at(&p.noise_total_dil_nan));
    for kind in ["massless", "exact"] {
        let (n6, mut res) = quad6_noise(kind, "stress", r.theta, &f);
        res.extend(&py_res);
        let (dn, atn) = worst(&f, &n6, &py_nan, &res);
        let (d10, at10) = worst_in(&f, &n6, &py, &res, 10.0, 100.0);
        let (d5, at5) = worst(&f, &n6, &py, &res);
        let i18 = f.iter().position(|x| *x >= 18.0).unwrap();
        let (lin, _) = quad6_noise(kind, "linear", r.theta, &f[i18..i18 + 1]);
        eprintln!(
            "{kind}: vs pygwinc (computed dilution) {dn:.3e} at {atn:.1} Hz (5-100 Hz); vs pygwinc (ifo.yaml dilution) {d10:.3e} at {at10:.1} Hz (10-100 Hz), {d5:.3e} at {at5:.1} Hz (5-100 Hz); ASD ratio at {:.1} Hz: stress {:.3}, linear {:.3}",
            f[i18],
            (n6[i18] / py[i18]).sqrt(),
            (lin[0] / py[i18]).sqrt()
        );
        // massless wires leave out the fibres' inertia, a deviation growing
        // as f^2 to 6 % at 100 Hz (the massless over the exact model: 3 %
        // at 50 Hz, 11 % at 100 Hz): held to 5 % up to 70 Hz and 7 % above
        let (dn70, at70) = worst_in(&f, &n6, &py_nan, &res, 5.0, 70.0);
        let (top, lim) = if kind == "exact" {
            (dn, 0.05)
        } else {
            (dn70, 0.05)
        };
        assert!(top < lim, "{kind} vs pygwinc, computed dilution: {:.2} % (5-100 Hz: {:.2} % at {atn} Hz; 5-70 Hz: at {at70} Hz)", top * 100.0, dn * 100.0);
        assert!(
            dn < 0.07,
            "{kind} vs pygwinc, computed dilution: {:.2} % at {atn} Hz",
            dn * 100.0
        );
        let d10_lim = if kind == "exact" { 0.05 } else { 0.07 };
        assert!(
            d10 < d10_lim,
            "{kind} vs pygwinc, 10-100 Hz: {:.2} % at {at10} Hz",
            d10 * 100.0
        );
        eprintln!(
            "{kind}: vs pygwinc (computed dilution) 5-70 Hz {dn70:.3e} at {at70:.1} Hz; points compared 5-100 / 10-100 / 5-70 Hz: {} / {} / {}",
            compared(&f, &res, 0.0, 100.0),
            compared(&f, &res, 10.0, 100.0),
            compared(&f, &res, 5.0, 70.0)
        );
    }
}

#[test]
fn blade_wire_internal_mode_is_counted() {
    // With exact elements, each wire between its blade (top) and the heavy
    // body (effectively clamped at kHz) has an axial mode where
    // k_b + E A k cot(k L) = 0, k = w sqrt(rho / E): a quarter-wave mode
    // stiffened by the blade. It exists only through the condensed blade
    // node, so Wittrick-Williams finds it only with the pivot's sign count
    // in J0. Four wires: a group of four.
    let (e, rho, a, l, kb): (f64, f64, f64, f64, f64) =
        (212e9, 7800.0, PI * 150e-6f64.powi(2), 0.4, 800.0);
    let g = |w: f64| {
        let k = w * (rho / e).sqrt();
        kb + e * a * k / (k * l).tan()
    };
    // bracket just above the quarter wave, where cot changes sign
    let c = (e / rho).sqrt();
    let (mut lo, mut hi) = (
        2.0 * PI * c / (4.0 * l) * 1.0001,
        2.0 * PI * c / (2.0 * l) * 0.9999,
    );
    assert!(g(lo) > 0.0 && g(hi) < 0.0);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if g(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let want = lo / (2.0 * PI);
    let a = load_model(&one_stage("exact")).unwrap().assembly;
    let modes = a.modes(want * 1.05).unwrap();
    let near: Vec<&gwsus::assembly::Mode> = modes
        .iter()
        .filter(|m| (m.frequency_hz / want - 1.0).abs() < 2e-3)
        .collect();
    assert_eq!(
        near.len(),
        4,
        "{want} Hz: {:?}",
        near.iter().map(|m| m.frequency_hz).collect::<Vec<_>>()
    );
    for m in near {
        assert_eq!(m.motion, ModeMotion::Axial, "{m:?}");
    }
    // and the count agrees with the list
    let n = a.count_modes_below(2.0 * PI * want * 1.05).unwrap();
    assert_eq!(n, modes.len());
}

/// Issue 12 item 8: the quad with the installed aLIGO fibres (20 mm necks
/// of 400 um radius, a 550 mm middle of 200 um radius;
/// examples/assembly/aligo-quad-20mm-necks.toml). Its fibres' violin modes,
/// harmonic by harmonic, against the measured aLIGO ones: LHO aLOG 57649
/// (Kissel and Sadecki 2021, four ITMY fibres in air: fundamentals 501.4 to
/// 508.1 Hz, 3rd 1448 to 1485 Hz, 4th 1930 to 1953 Hz, 5th 2392 to 2414
/// Hz) and the installed detectors (L1 500-515 Hz and 991-1025 Hz; H1
/// 500-509 Hz, 991-1010 Hz, 1456-1485 Hz). The model's fibres are nominal
/// (the real ones differ in radius by a few um and in neck profile, which
/// spreads the measured values by 1-2 %). Measured here: 508.65, 1015.97,
/// 1520.47, 2020.37, 2513.47 Hz: the first two inside the measured ranges,
/// the 3rd to 5th 2.4 %, 3.4 % and 4.1 % above them. The model's harmonics
/// fall below n times its fundamental (by 1.3, 5.5, 14 and 30 Hz: the
/// necks' extra mass, which the higher harmonics feel more, outweighs the
/// bending stiffness, which would push them above), as measured, but less
/// than the measured "about 25 Hz per harmonic": the real necks taper over
/// a longer length with more mass near the welds than two 20 mm cylinders
/// (docs/validation.md). Asserted: the fundamental and 2nd harmonic inside
/// the measured ranges widened by 1 % (the fibres' spread), the higher
/// harmonics within 5 % (the neck-profile difference), and every harmonic
/// below n times the fundamental.
#[test]
fn aligo_20mm_necks_violin_harmonics_match_the_measured_ones() {
    let text = include_str!("../../../examples/assembly/aligo-quad-20mm-necks.toml");
    let a = load_model(text).unwrap().assembly;
    let modes = a.modes(2600.0).unwrap();
    // the fibres' own bending modes, grouped by harmonic (the 4 fibres x 2
    // planes of a harmonic lie within 1 % of each other)
    let violin: Vec<f64> = modes
        .iter()
        .filter(|m| {
            m.motion == ModeMotion::Bending
                && m.element.as_deref().is_some_and(|e| e.starts_with("fibre"))
        })
        .map(|m| m.frequency_hz)
        .collect();
    let mut groups: Vec<Vec<f64>> = Vec::new();
    for f in violin {
        match groups.last_mut() {
            Some(g) if f < 1.01 * g[0] => g.push(f),
            _ => groups.push(vec![f]),
        }
    }
    let centre: Vec<f64> = groups
        .iter()
        .map(|g| g.iter().sum::<f64>() / g.len() as f64)
        .collect();
    eprintln!(
        "20 mm necks: fibre violin harmonics {centre:?} Hz ({:?} modes each)",
        groups.iter().map(|g| g.len()).collect::<Vec<_>>()
    );
    assert_eq!(groups.len(), 5, "{groups:?}");
    assert!(groups.iter().all(|g| g.len() == 8), "{groups:?}");
    // measured ranges, Hz (the union of the sources above)
    let measured = [
        (500.0, 515.0),
        (991.0, 1025.0),
        (1448.0, 1485.0),
        (1930.0, 1953.0),
        (2392.0, 2414.0),
    ];
    for (n, (f, (lo, hi))) in centre.iter().zip(measured).enumerate() {
        let tol = if n < 2 { 0.01 } else { 0.05 };
        assert!(
            *f > (1.0 - tol) * lo && *f < (1.0 + tol) * hi,
            "harmonic {}: {f} Hz vs measured {lo}-{hi} Hz",
            n + 1
        );
        if n > 0 {
            assert!(
                *f < (n + 1) as f64 * centre[0],
                "harmonic {}: {f} Hz",
                n + 1
            );
        }
    }
}

#[test]
fn bladed_member_modes_report_the_dilution_of_the_member() {
    // A stage on four steel wires, with and without an 800 N/m blade atop
    // each wire. The blades are vertical and rigid across. The yaw mode
    // does not move them (the tips move vertically only to second order in
    // the rotation) nor turn the wires' ends (the body turns about their
    // axes' direction), so its gravitational energy and the wires' elastic
    // energy are those of the same mode without blades: the same dilution
    // to the rounding of the mode search and of the condensation (1e-9).
    // The wires' own violin modes (exact elements) are the wires' clamped
    // modes in both models (the blade, rigid across, clamps the wire's top
    // in bending), so their dilution is the same to the same rounding.
    // (The pendulum modes are not such modes: the soft blades free the
    // body's pitch and roll, the body turns with the wires and their bottom
    // ends bend less, so the dilution falls, 3.2e-3 against 4.7e-3 on
    // rigid tops.)
    for kind in ["massless", "exact"] {
        let with = one_stage(kind);
        let without: String = with
            .lines()
            .filter(|l| !l.starts_with("blade ="))
            .collect::<Vec<_>>()
            .join("\n");
        let fmax = if kind == "exact" { 400.0 } else { 100.0 };
        let mb = load_model(&with).unwrap().assembly.modes(fmax).unwrap();
        let m0 = load_model(&without).unwrap().assembly.modes(fmax).unwrap();
        // a body mode by its dominant coordinate, a member's own mode by
        // its direction (bending plane)
        let pick = |ms: &[gwsus::assembly::Mode], motion: ModeMotion, dir: Direction| {
            ms.iter()
                .find(|m| {
                    m.motion == motion
                        && if motion == ModeMotion::Body {
                            m.dof == dir.dof()
                        } else {
                            m.direction == dir
                        }
                })
                .cloned()
                .unwrap_or_else(|| panic!("{kind}: no {motion} {dir} mode"))
        };
        // yaw (rz, coordinate Y) and the x violin mode
        let mut cases = vec![(ModeMotion::Body, Direction::Rz)];
        if kind == "exact" {
            cases.push((ModeMotion::Bending, Direction::X));
        }
        for (motion, dof) in cases {
            let (b, n) = (pick(&mb, motion, dof), pick(&m0, motion, dof));
            let db = b
                .dilution
                .unwrap_or_else(|| panic!("{kind} {motion} {dof}: no dilution with blades"));
            let dn = n.dilution.unwrap();
            eprintln!(
                "{kind} {motion} {dof}: {:.4} Hz dilution {db:.6e} with blades, {dn:.6e} without ({:.2e})",
                b.frequency_hz,
                (db / dn - 1.0).abs()
            );
            assert!(db > 0.0 && db < 1.0);
            assert!(
                (db / dn - 1.0).abs() < 1e-9,
                "{kind} {motion} {dof}: {db} vs {dn}"
            );
        }
    }
}
