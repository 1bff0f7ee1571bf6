//! The mode search at and near the members' clamped-clamped frequencies
//! (where D(w) has poles) and at extreme limits: it never errors, and a
//! limit on a clamped frequency counts from below.

use super::Assembly;
use crate::model::assembly::{apply_overrides, load_model};
use proptest::prelude::*;
use std::f64::consts::PI;

/// A small random model: body `b1` on a mirrored pair of wires (optionally
/// on blades, optionally of two sections), then either a third wire to
/// ground or a second body `b2` on a mirrored pair below: 1-2 bodies, 2-4
/// members, exact elements (identical twins have pure modes at their
/// clamped frequencies).
#[allow(clippy::too_many_arguments)]
fn model(
    m1: f64,
    m2: f64,
    two_bodies: bool,
    l1: f64,
    l2: f64,
    r: f64,
    split: Option<f64>,
    blade: Option<f64>,
    y1: f64,
    x2: f64,
) -> String {
    let d = 0.005;
    let z1 = if two_bodies { l2 + 2.0 * d } else { 0.0 };
    let inertia = |m: f64| {
        format!(
            "[[{a}, 0, 0], [0, {b}, 0], [0, 0, {c}]]",
            a = 0.01 * m,
            b = 0.012 * m,
            c = 0.015 * m
        )
    };
    let sections = |l: f64, r: f64| {
        match split {
        None => format!(
            "[ {{ length = \"{l} m\", material = \"steel-c85\", fibre = {{ radius = \"{r} um\" }} }} ]"
        ),
        Some(a) => format!(
            "[ {{ length = \"{} m\", material = \"steel-c85\", fibre = {{ radius = \"{} um\" }} }}, \
               {{ length = \"{} m\", material = \"steel-c85\", fibre = {{ radius = \"{r} um\" }} }} ]",
            a * l,
            1.5 * r,
            (1.0 - a) * l
        ),
    }
    };
    let mut t = format!(
        "[model]\nname = \"coincidence\"\n\n[[body]]\nname = \"b1\"\nmass = {m1}\ninertia = {}\nposition = [0, 0, {z1}]\n",
        inertia(m1)
    );
    if two_bodies {
        t += &format!(
            "\n[[body]]\nname = \"b2\"\nmass = {m2}\ninertia = {}\n",
            inertia(m2)
        );
    }
    let blade = blade
        .map(|k| format!("blade = {{ stiffness = \"{k} N/m\", loss = 1e-4 }}\n"))
        .unwrap_or_default();
    t += &format!(
        "\n[[element]]\nname = \"s1\"\nmirror = [\"y\"]\n\
         top = {{ body = \"ground\", at = [0, \"{y1} m\", {top}] }}\n\
         bottom = {{ body = \"b1\", at = [0, \"{y1} m\", {d}] }}\nsection = {}\n{blade}",
        sections(l1, r),
        top = z1 + d + l1
    );
    if two_bodies {
        t += &format!(
            "\n[[element]]\nname = \"s2\"\nmirror = [\"x\"]\n\
             top = {{ body = \"b1\", at = [\"{x2} m\", 0, {md}] }}\n\
             bottom = {{ body = \"b2\", at = [\"{x2} m\", 0, {d}] }}\nsection = {}\n",
            sections(l2, 0.8 * r),
            md = -d
        );
    } else {
        // a third, single wire to ground behind the centre of mass
        t += &format!(
            "\n[[element]]\nname = \"s3\"\n\
             top = {{ body = \"ground\", at = [\"-{x2} m\", 0, {top}] }}\n\
             bottom = {{ body = \"b1\", at = [\"-{x2} m\", 0, {d}] }}\nsection = {}\n",
            sections(l2, 0.9 * r),
            top = d + l2
        );
    }
    t
}

/// The f64 limits (Hz) on either side of each jump of member `e`'s
/// clamped count J0 (as a function of the limit in Hz, w = 2 pi f as the
/// search computes it) below `fmax`: the lowest, a middle and the highest
/// jump, by bisection down to adjacent doubles.
fn jumps(a: &Assembly, e: usize, fmax: f64) -> Vec<(f64, f64)> {
    let t = a.tensions()[e];
    let el = &a.members[e].element;
    let j0 = |f: f64| el.clamped_modes_below(2.0 * PI * f, t).unwrap();
    let n = j0(fmax);
    let mut ks = vec![1, n.div_ceil(2), n];
    ks.retain(|&k| k >= 1);
    ks.dedup();
    ks.into_iter()
        .map(|k| {
            // the smallest f with J0(f) >= k lies in (lo, hi]
            let (mut lo, mut hi) = (0.0_f64, fmax);
            while hi > lo && f64::from_bits(lo.to_bits() + 1) < hi {
                let mid = 0.5 * (lo + hi);
                if j0(mid) >= k {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            (lo, hi)
        })
        .collect()
}

/// modes(f) at a coincidence is the search at a slightly larger limit
/// without the modes from f on: its modes are the first ones of the larger
/// search (same frequencies to 1e-11, the refinement's 1e-13 with room),
/// all strictly below f, and the larger search's others lie at or above f
/// to the search's margin at a clamped frequency (2 x 4e-14, so 1e-12).
fn check_limit(a: &Assembly, f: f64, big: &[super::Mode], fbig: f64) -> Result<(), TestCaseError> {
    let small = a
        .modes(f)
        .map_err(|e| TestCaseError::fail(format!("modes({f}) failed: {e}")))?;
    prop_assert!(small.len() <= big.len(), "{} > {}", small.len(), big.len());
    for (s, b) in small.iter().zip(big) {
        prop_assert!(s.frequency_hz < f, "{} not below {f}", s.frequency_hz);
        prop_assert!(
            (s.frequency_hz / b.frequency_hz - 1.0).abs() <= 1e-11,
            "mode {}: {} vs {} (limits {f}, {fbig})",
            s.index,
            s.frequency_hz,
            b.frequency_hz
        );
    }
    for b in &big[small.len()..] {
        prop_assert!(
            b.frequency_hz >= f * (1.0 - 1e-12),
            "mode {} at {} Hz below the limit {f} Hz is missing",
            b.index,
            b.frequency_hz
        );
    }
    Ok(())
}

fn build(text: &str) -> Option<Assembly> {
    // a random design that is overloaded or unstable is an error, never a
    // panic; those cases are skipped (few: the ranges keep stresses low)
    load_model(text).ok().map(|l| l.assembly)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]
    /// For random small models, a limit placed exactly on every distinct
    /// member's clamped-clamped frequencies (both f64 neighbours of the
    /// jump of its J0; a blade's count jumps at its condensed node's zero
    /// too) gives the modes of a slightly larger limit minus those from the
    /// limit on, and never an error.
    #[test]
    fn limit_on_a_clamped_frequency_counts_from_below(
        m1 in 0.5f64..4.0,
        m2 in 0.5f64..4.0,
        two_bodies in any::<bool>(),
        l1 in 0.15f64..0.5,
        l2 in 0.15f64..0.5,
        r in 150.0f64..300.0,
        split in proptest::option::of(0.1f64..0.5),
        blade in proptest::option::of(300.0f64..3000.0),
        y1 in 0.02f64..0.1,
        x2 in 0.02f64..0.1,
        fbig in 200.0f64..1500.0,
    ) {
        let Some(a) = build(&model(m1, m2, two_bodies, l1, l2, r, split, blade, y1, x2)) else {
            return Ok(());
        };
        let big = a.modes(fbig).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let mut seen = Vec::new();
        for e in 0..a.members.len() {
            let c = a.canonical_member(e);
            if seen.contains(&c) {
                continue;
            }
            seen.push(c);
            for (lo, hi) in jumps(&a, c, fbig) {
                for f in [lo, hi] {
                    if f > 0.0 {
                        check_limit(&a, f, &big, fbig)?;
                    }
                }
            }
        }
    }

    /// Any limit, log-uniform from 0.1 Hz to 20 kHz, on random small
    /// models: the search never errors, and its count is the
    /// Wittrick-Williams count at the limit.
    #[test]
    fn mode_search_never_errors_for_any_limit(
        m1 in 0.5f64..4.0,
        m2 in 0.5f64..4.0,
        two_bodies in any::<bool>(),
        l1 in 0.15f64..0.5,
        l2 in 0.15f64..0.5,
        r in 150.0f64..300.0,
        split in proptest::option::of(0.1f64..0.5),
        blade in proptest::option::of(300.0f64..3000.0),
        y1 in 0.02f64..0.1,
        x2 in 0.02f64..0.1,
        lg in -1.0f64..4.3,
    ) {
        let Some(a) = build(&model(m1, m2, two_bodies, l1, l2, r, split, blade, y1, x2)) else {
            return Ok(());
        };
        let f = 10f64.powf(lg);
        let modes = a.modes(f).map_err(|e| TestCaseError::fail(format!("{f} Hz: {e}")))?;
        let n = a.count_modes_below(2.0 * PI * f).map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert_eq!(modes.len(), n, "{} Hz", f);
    }
}

/// Issue 12 item 3: the aLIGO-like quad with 20 mm fibre necks stopped at
/// `--fmax 2600` with "top-wire-1: section[0] is at a clamped-clamped
/// resonance" (the search's bisection for the top wires' clamped frequency
/// met the wire's pole inside the blade's count). Now the search runs, and
/// its modes below 2275 Hz are those of the search at 2275 Hz.
#[test]
fn quad_with_20_mm_necks_searches_through_the_top_wire_pole() {
    let text = include_str!("../../../../examples/assembly/aligo-quad.toml");
    let sets: Vec<(String, String)> = [
        ("element.fibre.section.1.length", "\"20 mm\""),
        ("element.fibre.section.3.length", "\"20 mm\""),
        ("element.fibre.section.2.length", "\"550 mm\""),
    ]
    .iter()
    .map(|(a, b)| (a.to_string(), b.to_string()))
    .collect();
    let a = load_model(&apply_overrides(text, &sets).unwrap())
        .unwrap()
        .assembly;
    let hi = a.modes(2600.0).unwrap();
    let lo = a.modes(2275.0).unwrap();
    assert!(
        lo.len() > 100 && hi.len() > lo.len(),
        "{} {}",
        lo.len(),
        hi.len()
    );
    for (x, y) in lo.iter().zip(&hi) {
        assert!((x.frequency_hz / y.frequency_hz - 1.0).abs() < 1e-11);
    }
    assert!(hi[lo.len()].frequency_hz >= 2275.0);
    // the top wires' clamped frequency near 2270.5 Hz (14266.2 rad/s) is a
    // group of their modes, found
    assert!(hi
        .iter()
        .any(|m| (m.frequency_hz - 2270.538).abs() < 0.01 && m.element.is_some()));
}

/// Issue 15 item 3: a limit whose estimated count exceeds the documented
/// limit is refused at once (no search, no stack overflow), and the error
/// gives the value, the estimate and the limit.
#[test]
fn a_limit_with_too_many_modes_is_refused_with_the_estimate() {
    let text = include_str!("../../../../examples/assembly/aligo-quad.toml");
    let a = load_model(text).unwrap().assembly;
    let t0 = std::time::Instant::now();
    let e = a.modes(1e7).unwrap_err().to_string();
    assert!(t0.elapsed().as_secs_f64() < 2.0);
    assert!(e.contains("fmax") && e.contains("10000000 Hz"), "{e}");
    assert!(
        e.contains("about 8.") && e.contains("e4 modes") && e.contains("50000"),
        "{e}"
    );
    // the estimate against the count it estimates: within the body
    // freedoms plus, per member, one per section and motion (each
    // asymptotic count is within one of the section's own count), the
    // internal nodes' 6 freedoms (at most 2 for the 3-section fibres) and
    // a blade's node: at most 25 per member
    for f in [300.0, 3000.0, 30000.0] {
        let w = 2.0 * PI * f;
        let n = a.count_modes_below(w).unwrap() as f64;
        let est = a.mode_count_estimate(w);
        let slack = a.n_dof() as f64 + 25.0 * a.members.len() as f64;
        assert!((est - n).abs() <= slack, "{f} Hz: {est} vs {n}");
    }
}

/// Extreme limits on AIGO: tiny ones give no modes; huge ones are refused
/// at once by the size limit (exact elements) or, past 1e140 Hz where
/// w^2 M would overflow D(w), by name; massless members give their 6 body
/// modes for any limit up to there. None panics or hangs.
#[test]
fn extreme_limits_are_answered_at_once() {
    let a = load_model(crate::model::assembly::AIGO_TOML)
        .unwrap()
        .assembly;
    for f in [1e-300, 1e-3, 0.5] {
        assert!(a.modes(f).unwrap().is_empty(), "{f}");
    }
    for f in [1e8, 1e300, f64::MAX] {
        let t0 = std::time::Instant::now();
        let e = a.modes(f).unwrap_err().to_string();
        assert!(t0.elapsed().as_secs_f64() < 2.0);
        assert!(
            e.contains("fmax") && (e.contains("modes lie below") || e.contains("below 1e140 Hz")),
            "{f}: {e}"
        );
    }
    // massless members (no clamped count): the body modes, any limit
    let t = crate::model::assembly::AIGO_TOML.replacen(
        "[model]\n",
        "[model]\nelements = \"massless\"\n",
        1,
    );
    let m = load_model(&t).unwrap().assembly;
    assert_eq!(m.modes(1e100).unwrap().len(), 6);
    for f in [1e300, f64::MAX] {
        let e = m.modes(f).unwrap_err().to_string();
        assert!(e.contains("fmax") && e.contains("below 1e140 Hz"), "{e}");
    }
}
