//! Blades act along their own tip direction, not along the wire (issue 12
//! item 1): the bounce of a mass on sloped wires with vertical blades, and
//! on vertical wires with tilted blades, against hand-derived series
//! stiffnesses; vertical blades on vertical wires unchanged; bad tip
//! directions refused by name.

mod common;

use gwsus::model::assembly::{apply_overrides, load_model};
use gwsus::model::chain::load_chain;
use gwsus::modes::{Dof, ModeMotion};
use std::f64::consts::PI;

const SLOPED: &str = include_str!("../../../examples/assembly/sloped-blades.toml");

/// The example with its wires made vertical (tops straight above the
/// bottoms, 0.30 m up).
fn vertical_wires() -> String {
    SLOPED.replace(
        "\"0.24 m\", \"0.1 m\", \"0.265329983228432 m\"",
        "\"0.1 m\", \"0.1 m\", \"0.3 m\"",
    )
}

/// The example's numbers (examples/assembly/sloped-blades.toml).
const MASS: f64 = 20.0;
const LENGTH: f64 = 0.30;
const SLOPE_X: f64 = 0.14;
const RADIUS: f64 = 300e-6;
/// steel-c85 at 300 K (crates/gwsus/data/materials.toml)
const E: f64 = 212e9;
const K_BLADE: f64 = 789.568352087149;

/// The lateral stiffness of a tensioned Euler-Bernoulli beam of length `l`
/// between ends that translate across it but do not turn (the bounce turns
/// neither the body nor the blade tip): solving E I w'''' - T w'' = 0 with
/// w(0) = w'(0) = w'(L) = 0, w(L) = D gives the end shear T D / (L - (2 /
/// kappa) tanh(kappa L / 2)), kappa = sqrt(T / (E I)).
fn lateral_stiffness(tension: f64, l: f64) -> f64 {
    let ei = E * PI * RADIUS.powi(4) / 4.0;
    let x = 0.5 * l * (tension / ei).sqrt();
    tension / l / (1.0 - x.tanh() / x)
}

/// Bounce of the mass on four legs of vertical stiffness `k_leg`, Hz.
fn bounce_hz(k_leg: f64) -> f64 {
    (4.0 * k_leg / MASS).sqrt() / (2.0 * PI)
}

/// The model's vertical rigid-body mode, Hz, from the lumped model (its
/// eigenvalues) and from the Wittrick-Williams search on D(w).
fn vertical_modes(text: &str) -> (f64, f64) {
    let a = load_model(text).unwrap().assembly;
    let lumped = a.lumped().unwrap().modes().unwrap();
    let l = lumped
        .iter()
        .find(|m| m.dof == Dof::V)
        .unwrap()
        .frequency_hz;
    let ww = a.modes(5.0).unwrap();
    let w = ww.iter().find(|m| m.dof == Dof::V).unwrap().frequency_hz;
    (l, w)
}

/// The four wires' common tension in the model, N: the exact statics'
/// m g / (4 cos theta) (issue 12 item 2, tests/statics.rs).
fn tension(text: &str) -> f64 {
    let a = load_model(text).unwrap().assembly;
    let t = a.tensions().to_vec();
    assert_eq!(t.len(), 4);
    for x in &t {
        assert!((x / t[0] - 1.0).abs() < 1e-12, "{t:?}");
    }
    t[0]
}

#[test]
fn sloped_wires_on_vertical_blades_bounce_is_the_vertical_series() {
    // Each leg: the blade tip moves vertically only (rigid across its tip)
    // and carries the wire's top. The wire, at theta from the vertical,
    // resists a vertical relative motion of its ends with k_w cos^2 theta
    // (axial, E A / L) plus k_lat sin^2 theta (lateral, tension and
    // bending); the horizontal part of its force goes into the rigid
    // blade. In series with the vertical blade:
    // k_leg = k_b k_v / (k_b + k_v), k_v = k_w cos^2 + k_lat sin^2.
    let t = tension(SLOPED);
    let sin2 = (SLOPE_X / LENGTH).powi(2);
    let cos2 = 1.0 - sin2;
    let kw = E * PI * RADIUS * RADIUS / LENGTH;
    let kv = kw * cos2 + lateral_stiffness(t, LENGTH) * sin2;
    let want = bounce_hz(K_BLADE * kv / (K_BLADE + kv));
    let (lumped, ww) = vertical_modes(SLOPED);
    eprintln!("sloped wires, vertical blades: bounce {lumped} Hz (lumped), {ww} Hz (D(w)), closed form {want} Hz, tension {t} N");
    // Massless wires: the closed form is the model's own physics, so the
    // only differences are rounding (lumped eigenvalues) and the mode
    // search's bisection; 1e-9 holds both with margin.
    assert!((lumped / want - 1.0).abs() < 1e-9, "{lumped} vs {want}");
    assert!((ww / want - 1.0).abs() < 1e-9, "{ww} vs {want}");
    // and it is the blade's 2.00 Hz softened by the wire's compliance by
    // about 0.25 %, not the 1.82 Hz of a blade along the wire
    assert!((want - 2.0).abs() < 0.01, "{want}");

    // Exact (distributed-mass) wires: the same to the order of the wires'
    // mass over the body's (4 x 0.66 g over 20 kg, 1.3e-4) and of the
    // wires' dynamic stiffening at 2 Hz (their violin modes are near 280 Hz:
    // (2 / 280)^2 = 5e-5). Measured 6.6e-5; held to 1e-3.
    let exact = apply_overrides(SLOPED, &[("model.elements".into(), "exact".into())]).unwrap();
    let te = tension(&exact);
    let kv = kw * cos2 + lateral_stiffness(te, LENGTH) * sin2;
    let want = bounce_hz(K_BLADE * kv / (K_BLADE + kv));
    let a = load_model(&exact).unwrap().assembly;
    let v = a
        .modes(5.0)
        .unwrap()
        .iter()
        .find(|m| m.dof == Dof::V)
        .unwrap()
        .frequency_hz;
    eprintln!("exact wires: bounce {v} Hz, closed form {want} Hz");
    assert!((v / want - 1.0).abs() < 1e-3, "{v} vs {want}");
    // The wires' own modes below 600 Hz are violin modes, two groups near
    // 274 and 549 Hz (a wire's first axial mode is near the quarter wave
    // sqrt(E / rho) / (4 L) = 4.3 kHz): 4 wires x 2 planes x 2 harmonics,
    // the in-plane ones with the top sliding on its blade, which only the
    // condensed pivot's sign count finds.
    let own: Vec<_> = a
        .modes(600.0)
        .unwrap()
        .into_iter()
        .filter(|m| m.motion != ModeMotion::Body)
        .collect();
    assert_eq!(own.len(), 16, "{own:?}");
    // string estimate n / (2 L) sqrt(T / mu), within the bending stiffening
    let mu = 7800.0 * PI * RADIUS * RADIUS;
    let f1 = (te / mu).sqrt() / (2.0 * LENGTH);
    for m in &own {
        let n = (m.frequency_hz / f1).round();
        assert!(
            (1.0..=2.0).contains(&n) && (m.frequency_hz / (n * f1) - 1.0).abs() < 0.05,
            "{m:?} vs {f1} Hz"
        );
    }
}

#[test]
fn sloped_wires_on_blades_along_the_wires_bounce_is_the_axial_series() {
    // Blades aimed along each wire (`direction` = the first copy's axis,
    // mirrored for the others): the wire's axial stiffness is in series with
    // the blade, the lateral is not, k_v = k_s cos^2 + k_lat sin^2 with
    // k_s = k_b k_w / (k_b + k_w). This is what every bladed sloped wire
    // gave before issue 12 (1.82 Hz).
    let up = (LENGTH * LENGTH - SLOPE_X * SLOPE_X).sqrt();
    let text = SLOPED.replace(
        "loss = 1e-4 }",
        &format!("loss = 1e-4, direction = [{SLOPE_X}, 0, {up}] }}"),
    );
    assert_ne!(text, SLOPED);
    let t = tension(&text);
    let sin2 = (SLOPE_X / LENGTH).powi(2);
    let kw = E * PI * RADIUS * RADIUS / LENGTH;
    let ks = K_BLADE * kw / (K_BLADE + kw);
    let want = bounce_hz(ks * (1.0 - sin2) + lateral_stiffness(t, LENGTH) * sin2);
    let (lumped, ww) = vertical_modes(&text);
    eprintln!("blades along the wires: bounce {lumped} Hz, closed form {want} Hz");
    assert!((lumped / want - 1.0).abs() < 1e-9, "{lumped} vs {want}");
    assert!((ww / want - 1.0).abs() < 1e-9, "{ww} vs {want}");
    assert!((want - 1.8207).abs() < 1e-3, "{want}");
}

#[test]
fn vertical_wires_on_tilted_blades_bounce_is_the_tip_series() {
    // Vertical wires (the tops straight above the bottoms) on blades whose
    // tips move along d = (sin a, 0, cos a) in the x-z plane (mirrored in x
    // for the mirrored copies). The bounce moves the body up by 1 and the
    // tip by s along d: energy k_b s^2 / 2 + k_w (1 - s cos a)^2 / 2 +
    // k_lat (s sin a)^2 / 2, least at s = k_w cos a / c with c = k_b +
    // k_w cos^2 a + k_lat sin^2 a, so k_leg = k_w - (k_w cos a)^2 / c.
    let a_tilt: f64 = 0.5;
    let text = vertical_wires().replace(
        "loss = 1e-4 }",
        &format!(
            "loss = 1e-4, direction = [{}, 0, {}] }}",
            a_tilt.sin(),
            a_tilt.cos()
        ),
    );
    let t = tension(&text);
    let kw = E * PI * RADIUS * RADIUS / LENGTH;
    let (s, c) = a_tilt.sin_cos();
    let den = K_BLADE + kw * c * c + lateral_stiffness(t, LENGTH) * s * s;
    let want = bounce_hz(kw - (kw * c).powi(2) / den);
    let (lumped, ww) = vertical_modes(&text);
    eprintln!("vertical wires, blades tilted 0.5 rad: bounce {lumped} Hz, closed form {want} Hz");
    assert!((lumped / want - 1.0).abs() < 1e-9, "{lumped} vs {want}");
    assert!((ww / want - 1.0).abs() < 1e-9, "{ww} vs {want}");
}

#[test]
fn vertical_blades_on_vertical_wires_are_unchanged() {
    // The modes below 600 Hz (body modes, first and second violin groups)
    // of a vertical four-wire stage on vertical blades, exact elements, as
    // printed by `gwsus modes --json` before issue 12 (commit 8ec5f4a):
    // a blade along a vertical wire is evaluated exactly as before.
    const BEFORE: [f64; 22] = [
        0.6257375873899905,
        0.7874547337418011,
        0.791615684007886,
        0.95467187198221,
        2.22104681996442,
        2.817008713980516,
        266.089496012604,
        266.089496012604,
        266.089496012604,
        266.089496012604,
        266.089496012604,
        266.09096664796067,
        266.091857399049,
        266.091864309786,
        532.3487133877912,
        532.3487133877912,
        532.3487133877912,
        532.3487133877912,
        532.3487133877912,
        532.3494494154719,
        532.3498952229377,
        532.3498986802849,
    ];
    let stage = |direction: &str| common::one_stage_on_blades("exact", direction);
    // the default, the vertical given, and its opposite sense (a spring
    // does not care) are one blade
    for d in ["", ", direction = [0, 0, 1]", ", direction = [0, 0, -2.5]"] {
        let a = load_model(&stage(d)).unwrap().assembly;
        let f: Vec<f64> = a
            .modes(600.0)
            .unwrap()
            .iter()
            .map(|m| m.frequency_hz)
            .collect();
        assert_eq!(f.len(), BEFORE.len(), "{d:?}: {f:?}");
        for (got, want) in f.iter().zip(BEFORE) {
            assert!(
                (got / want - 1.0).abs() <= 1e-12,
                "{d:?}: {got} vs {want} before"
            );
        }
    }
}

#[test]
fn across_stiffness_leaves_the_vertical_bounce_of_vertical_wires() {
    // A vertical blade with a finite stiffness across its tip on a vertical
    // wire: the tip's 3 x 3 stiffness is diagonal in the wire's frame, so
    // the bounce is the axial series alone, k_b k_w / (k_b + k_w). (The
    // sideways series k_c k_lat / (k_c + k_lat) is checked on the end
    // stiffness itself, assembly::blade's unit tests.)
    let text = vertical_wires().replace(
        "loss = 1e-4 }",
        "loss = 1e-4, across_stiffness = \"150 N/m\" }",
    );
    let kw = E * PI * RADIUS * RADIUS / LENGTH;
    let want = bounce_hz(K_BLADE * kw / (K_BLADE + kw));
    let (lumped, ww) = vertical_modes(&text);
    assert!((lumped / want - 1.0).abs() < 1e-9, "{lumped} vs {want}");
    assert!((ww / want - 1.0).abs() < 1e-9, "{ww} vs {want}");
    // and the sideways blade lowers the pendulum modes below those of the
    // rigid blade (a softer spring in series)
    let rigid = text.replace(", across_stiffness = \"150 N/m\"", "");
    let l = |t: &str| {
        let a = load_model(t).unwrap().assembly;
        a.lumped()
            .unwrap()
            .modes()
            .unwrap()
            .iter()
            .find(|m| m.dof == Dof::L)
            .unwrap()
            .frequency_hz
    };
    assert!(l(&text) < 0.9 * l(&rigid), "{} vs {}", l(&text), l(&rigid));
}

#[test]
fn bad_blade_directions_name_the_field() {
    let with = |extra: &str| SLOPED.replace("loss = 1e-4 }", &format!("loss = 1e-4, {extra} }}"));
    for (extra, field) in [
        ("direction = [0, 0, 0]", "element.w.blade.direction"),
        ("direction = [nan, 0, 1]", "element.w.blade.direction"),
        ("direction = [inf, 0, 1]", "element.w.blade.direction"),
        ("direction = [0, 1]", "direction"),
        ("direction = \"up\"", "direction"),
        (
            "across_stiffness = \"-5 N/m\"",
            "element.w.blade.across_stiffness",
        ),
        (
            "across_stiffness = \"0 N/m\"",
            "element.w.blade.across_stiffness",
        ),
    ] {
        let e = load_model(&with(extra)).unwrap_err().to_string();
        assert!(e.contains(field), "{extra}: {e}");
    }
    // the 1-D chain's blades are vertical: a direction is refused there
    let chain = include_str!("../../../examples/assembly/quad-1d.toml");
    let i = chain.find("blade = {").unwrap();
    let j = i + chain[i..].find('}').unwrap();
    let bad = format!("{}, direction = [0, 0, 1] {}", &chain[..j], &chain[j..]);
    let e = load_chain(&bad).unwrap_err().to_string();
    assert!(e.contains("blade.direction"), "{e}");
}
