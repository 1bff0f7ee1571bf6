//! The aLIGO quad as a 1-D chain against pygwinc 0.6.2 (validation/quad/).
//!
//! `validation/quad/pygwinc_quad.json` is pygwinc's output on its own aLIGO
//! ifo (validation/quad/pygwinc_quad.py); `examples/assembly/quad-1d.toml`
//! holds the same parameters, cited to ifo.yaml. Agreement is asserted to
//! 0.1 % away from resonances (the issue asks for 1 %). Exclusion rule: a point is skipped if it lies
//! within 2 % in frequency of a resonance, a local maximum of the reference
//! quantity's magnitude (|x/F| for the transfer functions, the PSD for the
//! noise) found in pygwinc's own output; the violin modes of the fibres
//! (near 500 Hz and its multiples) and the bounce modes are such maxima.

use gwsus::model::chain::load_chain;
use num_complex::Complex64 as C;
use serde::Deserialize;

#[derive(Deserialize)]
struct Reference {
    freq_hz: Vec<f64>,
    theta: f64,
    h_tf_re: Vec<f64>,
    h_tf_im: Vec<f64>,
    v_tf_fibre_re: Vec<f64>,
    noise_total: Vec<f64>,
    noise_h: Vec<f64>,
    noise_v: Vec<f64>,
}

const JSON: &str = include_str!("../../../validation/quad/pygwinc_quad.json");
const QUAD: &str = include_str!("../../../examples/assembly/quad-1d.toml");

/// Frequencies of the local maxima of `y` (strict, on the grid).
fn peaks(f: &[f64], y: &[f64]) -> Vec<f64> {
    (1..y.len() - 1)
        .filter(|&i| y[i] > y[i - 1] && y[i] > y[i + 1])
        .map(|i| f[i])
        .collect()
}

/// Largest relative deviation |a/b - 1| over points at least 2 % away from
/// every peak; returns (deviation, its frequency, points compared).
fn worst(f: &[f64], got: &[f64], want: &[f64], res: &[f64]) -> (f64, f64, usize) {
    let mut out = (0.0, 0.0, 0);
    for i in 0..f.len() {
        if res.iter().any(|r| (f[i] / r - 1.0).abs() < 0.02) {
            continue;
        }
        out.2 += 1;
        let d = (got[i] / want[i] - 1.0).abs();
        if d > out.0 {
            out.0 = d;
            out.1 = f[i];
        }
    }
    out
}

#[test]
fn aligo_quad_chain_agrees_with_pygwinc() {
    let r: Reference = serde_json::from_str(JSON).unwrap();
    let chain = load_chain(QUAD).unwrap();
    assert!((chain.theta / r.theta - 1.0).abs() < 1e-12, "theta");
    let g = chain.response(&r.freq_hz).unwrap();
    let f = &r.freq_hz;
    let h_ref: Vec<f64> = r
        .h_tf_re
        .iter()
        .zip(&r.h_tf_im)
        .map(|(a, b)| C::new(*a, *b).norm())
        .collect();
    let h_got: Vec<f64> = g.h_tf.iter().map(|c| c.norm()).collect();
    // the vertical reference has only the fibre's loss on; away from the
    // resonances its real part is the loss-free response
    let v_ref: Vec<f64> = r.v_tf_fibre_re.clone();
    let v_got: Vec<f64> = g.v_tf.iter().map(|c| c.re).collect();
    let h_noise: Vec<f64> = g.noise_h.iter().fold(vec![0.0; f.len()], |mut a, s| {
        a.iter_mut().zip(s).for_each(|(x, y)| *x += y);
        a
    });
    let v_noise: Vec<f64> = g.noise_v.iter().fold(vec![0.0; f.len()], |mut a, s| {
        a.iter_mut().zip(s).for_each(|(x, y)| *x += y);
        a
    });
    let abs_v: Vec<f64> = v_ref.iter().map(|x| x.abs()).collect();
    let res_h = peaks(f, &h_ref);
    let res_v = peaks(f, &abs_v);
    let mut res_n = peaks(f, &r.noise_total);
    res_n.extend(peaks(f, &r.noise_h));
    res_n.extend(peaks(f, &r.noise_v));
    res_n.extend(&res_h);
    res_n.extend(&res_v);
    let cases = [
        ("|x/F| longitudinal", worst(f, &h_got, &h_ref, &res_h)),
        ("Re x/F vertical", worst(f, &v_got, &v_ref, &res_v)),
        ("noise total", worst(f, &g.noise, &r.noise_total, &res_n)),
        ("noise horizontal", worst(f, &h_noise, &r.noise_h, &res_n)),
        ("noise vertical", worst(f, &v_noise, &r.noise_v, &res_n)),
    ];
    for (what, (dev, at, n)) in cases {
        eprintln!(
            "{what}: max deviation {:.3e} at {at:.2} Hz over {n} points",
            dev
        );
        assert!(n > 2000, "{what}: too few points compared ({n})");
        // the issue asks for 1 %; the physics is the same, so hold it to 0.1 %
        assert!(dev < 1e-3, "{what}: {:.3} % at {at} Hz", dev * 100.0);
    }
    eprintln!("resonances excluded: h {res_h:?}\n v {res_v:?}");
}
