//! The exact statics and the lumped modes of a two-stage chain on
//! converging wires against an independent potential-energy Hessian (issue
//! 12 item 2; validation/statics/).
//!
//! `validation/statics/hessian_modes.json` is written by
//! `validation/statics/hessian.py`, which builds V = sum m g z + sum over the
//! wires of 1/2 k_a (l - L0)^2 + the tensioned-beam bending energy of the
//! clamps relative to the chord + the torsion energy, from the physics and
//! the model file alone (not from gwsus's assembly code), solves grad V = 0
//! by Newton and takes the Hessian there (complex-step gradient, fourth-order
//! central differences: halving the step moves the frequencies by 2e-12
//! (steel) and 1e-10 (low strain)). It also gives, as diagnostics, the same
//! energy linearised at the model geometry with the equilibrium tensions as
//! constant pulls along the chords (what docs/model.md says gwsus does), and
//! the tensions of a statics that leaves the bending out (the wires pull
//! along their chords, as docs/model.md says gwsus's statics does).
//!
//! Two models: `two_stage.toml` (steel-c85, wire strain up to 2.4e-3) and
//! `two_stage_stiff.toml` (gravity / 1000, exactly the model with E and G
//! x 1000: strain up to 2.4e-6).

use gwsus::model::assembly::load_model;
use serde::Deserialize;
use std::f64::consts::PI;

const JSON: &str = include_str!("../../../validation/statics/hessian_modes.json");
const STEEL: &str = include_str!("../../../validation/statics/two_stage.toml");
const STIFF: &str = include_str!("../../../validation/statics/two_stage_stiff.toml");

/// steel-c85 Young's modulus (crates/gwsus/data/materials.toml) and the fibre
/// radius of the two models, SI.
const E: f64 = 212e9;
const RADIUS: f64 = 200e-6;

#[derive(Deserialize)]
struct Reference {
    variants: Variants,
}

#[derive(Deserialize)]
struct Variants {
    steel: Variant,
    stiff: Variant,
}

#[derive(Deserialize)]
struct Variant {
    members: Vec<Member>,
    /// the Hessian at the equilibrium
    modes: Vec<Mode>,
    /// the linearisation at the model geometry, the script's tensions
    modes_model_geometry: Vec<Mode>,
    /// the same with the tensions of a statics without bending
    modes_model_geometry_chord_tensions: Vec<Mode>,
}

#[derive(Deserialize)]
struct Member {
    name: String,
    tension_n: f64,
    tension_without_bending_n: f64,
    strain: f64,
    chord_angle_model_rad: f64,
    chord_angle_rad: f64,
}

#[derive(Deserialize)]
struct Mode {
    frequency_hz: f64,
}

fn reference() -> Reference {
    serde_json::from_str(JSON).unwrap()
}

/// The model with `[model] linearise = "equilibrium"`: the statics with
/// the clamps' bending and the dynamics linearised about the equilibrium.
fn about_equilibrium(text: &str) -> String {
    assert!(text.contains("[model]\n"));
    text.replacen("[model]\n", "[model]\nlinearise = \"equilibrium\"\n", 1)
}

/// gwsus's 12 lumped-model frequencies (Cholesky eigenvalues of K, M),
/// checked against the Wittrick-Williams search on D(w) to 1e-9.
fn gwsus_modes(text: &str) -> Vec<f64> {
    let a = load_model(text).unwrap().assembly;
    let lumped: Vec<f64> = a
        .lumped()
        .unwrap()
        .modes()
        .unwrap()
        .iter()
        .map(|m| m.frequency_hz)
        .collect();
    let ww = a.modes(1000.0).unwrap();
    assert_eq!(lumped.len(), 12);
    assert_eq!(ww.len(), 12);
    for (l, w) in lumped.iter().zip(&ww) {
        assert!(
            (w.frequency_hz / l - 1.0).abs() < 1e-9,
            "{l} {}",
            w.frequency_hz
        );
    }
    lumped
}

/// Largest |gwsus / reference - 1| over the 12 modes (both in frequency order).
fn worst(gwsus: &[f64], reference: &[Mode]) -> f64 {
    assert_eq!(reference.len(), gwsus.len());
    gwsus
        .iter()
        .zip(reference)
        .map(|(g, r)| (g / r.frequency_hz - 1.0).abs())
        .fold(0.0, f64::max)
}

fn max_strain(v: &Variant) -> f64 {
    v.members.iter().map(|m| m.strain).fold(0.0, f64::max)
}

/// Every mode against the three references of one variant. `equilibrium_tol`:
/// the known difference, gwsus linearising at the model geometry (the sag
/// changes the geometry by the strain): 3 x the largest wire strain (measured
/// 0.93 x for steel, 0.99 x at low strain).
fn check(text: &str, v: &Variant) {
    let f = gwsus_modes(text);
    let strain = max_strain(v);
    let eq = worst(&f, &v.modes);
    assert!(
        eq < 3.0 * strain,
        "equilibrium Hessian: {eq:e} (strain {strain:e})"
    );
    // the model-geometry linearisation with the tensions of a statics that
    // pulls along the chords: everything gwsus does; 1e-9 covers the
    // script's differences (1e-10) and gwsus's statics residual (1e-10 of
    // the weight) with margin (measured 1.2e-12 steel, 5.0e-11 low strain)
    let chord = worst(&f, &v.modes_model_geometry_chord_tensions);
    assert!(chord < 1e-9, "model geometry, chord tensions: {chord:e}");
    // with the script's own tensions (bending in the statics too) the
    // frequencies move by about half the tensions' relative difference
    // (pendulum f ~ sqrt(T)), below 1e-6 (measured 6.1e-7 steel, 2.3e-8 low
    // strain)
    let model = worst(&f, &v.modes_model_geometry);
    assert!(model < 1e-6, "model geometry: {model:e}");
    // linearise = "equilibrium": every mode to 1e-6 (issue 12's check).
    // What is left is the clamps' pre-bend at the equilibrium (the chord
    // turned by the sag against clamps fixed to the bodies), whose
    // second-order energy the reference has and a linearisation about an
    // unbent member does not: of the order (lambda / L) x the chord's turn
    // (measured 4.3e-7 steel, 1.2e-8 low strain; it was 2.19e-3 and 2.33e-6
    // at the model geometry).
    let f = gwsus_modes(&about_equilibrium(text));
    let eq = worst(&f, &v.modes);
    assert!(eq < 1e-6, "linearised about the equilibrium: {eq:e}");
}

#[test]
fn steel_chain_modes_match_the_energy_hessian_to_the_wire_strain() {
    check(STEEL, &reference().variants.steel);
}

#[test]
fn low_strain_chain_modes_match_the_energy_hessian() {
    let r = reference();
    let strain = max_strain(&r.variants.stiff);
    assert!(strain < 3e-6, "{strain}");
    check(STIFF, &r.variants.stiff);
}

/// The tensions: gwsus's statics leaves the bending stiffness of the clamps
/// out (docs/model.md), which moves a tension by about 2 (lambda / L) alpha
/// (lambda = sqrt(E I / T), alpha the chord's turn from the model geometry):
/// asserted against the script's full statics below that bound per wire
/// (measured 1.9e-6 of 7.8e-6, 1.1e-7 of 1.4e-6 for steel), and against the
/// script's statics without bending to 1e-9 (its residual; measured 7e-14
/// steel, 1.0e-10 low strain).
#[test]
fn chain_tensions_match_the_energy_statics() {
    let r = reference();
    for (text, v) in [(STEEL, &r.variants.steel), (STIFF, &r.variants.stiff)] {
        let a = load_model(text).unwrap().assembly;
        let eq = a.equilibrium();
        assert_eq!(eq.members.len(), v.members.len());
        for m in &v.members {
            let g = eq.members.iter().find(|x| x.name == m.name).unwrap();
            let length = if m.name.starts_with("top") { 0.3 } else { 0.4 };
            let lambda = (E * PI * RADIUS.powi(4) / 4.0 / m.tension_n).sqrt();
            let alpha = (m.chord_angle_model_rad - m.chord_angle_rad).abs();
            let bound = 2.0 * lambda / length * alpha;
            let full = (g.tension_n / m.tension_n - 1.0).abs();
            assert!(full < bound, "{}: {full:e} (bound {bound:e})", m.name);
            let chord = (g.tension_n / m.tension_without_bending_n - 1.0).abs();
            assert!(chord < 1e-9, "{}: {chord:e}", m.name);
        }
        // with the clamps' bending in the statics (linearise =
        // "equilibrium"): the script's full statics to 1e-9 (measured 6e-11
        // steel, 2e-11 low strain; the script's bending coefficients are at
        // the stretched length, gwsus's statics at the unstretched one, a
        // difference of the strain times the bending's 2e-6 share)
        let a = load_model(&about_equilibrium(text)).unwrap().assembly;
        let eq = a.equilibrium();
        for m in &v.members {
            let g = eq.members.iter().find(|x| x.name == m.name).unwrap();
            let full = (g.tension_n / m.tension_n - 1.0).abs();
            assert!(full < 1e-9, "{} (bending in the statics): {full:e}", m.name);
        }
    }
}
