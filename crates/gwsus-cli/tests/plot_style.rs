//! The one plot style (issue 11 item 7): command files draw through
//! `crate::plot` only; a material has one colour in every figure; every
//! plot has y numbers; field maps have a colour bar and outlines;
//! simulations put one quantity per panel on a time axis in the unit of
//! the span; `--out DIR` writes every plot as SVG and PNG.

mod common;
use common::{ok, root, temp_dir};
use std::path::Path;

/// No command file names a colour, a width, a font or a backend: the
/// style lives in `src/plot/`.
#[test]
fn command_files_hold_no_plot_styling() {
    let forbidden = [
        "RGBColor(",
        "Palette99",
        "\"sans-serif\"",
        "register_font",
        "SVGBackend::new",
        "BitMapBackend::new",
        "include_bytes!",
        "configure_series_labels",
        "BLACK",
        "RED",
        "BLUE",
        "GREEN",
        "MAGENTA",
        "CYAN",
        "WHITE",
        ".mix(",
    ];
    let dir = root().join("crates/gwsus-cli/src/commands");
    let mut files = Vec::new();
    for e in walk(&dir) {
        if e.extension().is_some_and(|x| x == "rs") {
            files.push(e);
        }
    }
    assert!(files.len() > 20, "{} command files", files.len());
    let mut bad = Vec::new();
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        for (n, line) in text.lines().enumerate() {
            let code = line.split("//").next().unwrap_or("");
            for w in &forbidden {
                if code.contains(w) {
                    bad.push(format!("{}:{}: {w}", f.display(), n + 1));
                }
            }
            // a stroke width given as a number rather than a style width
            if let Some(i) = code.find("stroke_width(") {
                let arg = &code[i + 13..];
                if arg.starts_with(|c: char| c.is_ascii_digit()) {
                    bad.push(format!("{}:{}: stroke_width(<number>)", f.display(), n + 1));
                }
            }
        }
    }
    assert!(
        bad.is_empty(),
        "plot styling in command files:\n{}",
        bad.join("\n")
    );
}

fn walk(dir: &Path) -> Vec<std::path::PathBuf> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            out.extend(walk(&p));
        } else {
            out.push(p);
        }
    }
    out
}

/// The texts of an SVG, each with its `text-anchor`.
fn texts(svg: &str) -> Vec<(String, String)> {
    svg.split("<text")
        .skip(1)
        .map(|t| {
            let anchor = t
                .split("text-anchor=\"")
                .nth(1)
                .and_then(|a| a.split('"').next())
                .unwrap_or("start")
                .to_string();
            let body = t.split_once('>').map_or("", |x| x.1);
            let body = body
                .split("</text>")
                .next()
                .unwrap_or("")
                .trim()
                .to_string();
            (anchor, body)
        })
        .collect()
}

/// At least two distinct numbers right-aligned against an axis (the y
/// ticks: a log axis of one decade has two).
fn has_y_numbers(svg: &str) -> bool {
    let mut v: Vec<String> = texts(svg)
        .into_iter()
        .filter(|(a, b)| a == "end" && b.parse::<f64>().is_ok())
        .map(|x| x.1)
        .collect();
    v.sort();
    v.dedup();
    v.len() >= 2
}

/// The fill colour of the legend mark drawn just before `label`.
fn legend_colour(svg: &str, label: &str) -> String {
    let i = svg
        .find(&format!("\n{label}\n"))
        .unwrap_or_else(|| panic!("no legend label {label:?}"));
    let before = &svg[..i];
    let r = before.rfind("<rect").unwrap();
    let tag = &before[r..];
    tag.split("fill=\"")
        .nth(1)
        .unwrap()
        .split('"')
        .next()
        .unwrap()
        .to_string()
}

#[test]
fn a_material_has_one_colour_in_every_figure() {
    let dir = temp_dir("plot-style-materials");
    let d = dir.display().to_string();
    ok(&["study", "materials", "--out", &d]);
    let read = |f: &str| std::fs::read_to_string(dir.join(f)).unwrap();
    let (f1, f5) = (read("fig2_1_fibre_loss.svg"), read("fig2_5a_10hz.svg"));
    for m in ["sapphire", "silicon", "niobium", "fused-silica"] {
        let (a, b) = (legend_colour(&f1, m), legend_colour(&f5, m));
        assert_eq!(a, b, "{m}: {a} in fig. 2.1, {b} in fig. 2.5");
    }
    assert_ne!(
        legend_colour(&f1, "sapphire"),
        legend_colour(&f1, "silicon")
    );
    // and every figure of the study has y numbers
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "svg") {
            let t = std::fs::read_to_string(&p).unwrap();
            assert!(has_y_numbers(&t), "no y numbers in {}", p.display());
            assert!(
                p.with_extension("png").exists(),
                "no PNG beside {}",
                p.display()
            );
        }
    }
}

/// Run `gwsus COMMAND examples/EXAMPLE --out DIR` and read `DIR/STEM.svg`
/// (checking its PNG twin is there).
fn plot_of(
    command: &str,
    example: &str,
    dir_name: &str,
    stem: &str,
) -> (std::path::PathBuf, String) {
    let dir = temp_dir(dir_name);
    let d = dir.display().to_string();
    let file = root().join("examples").join(example);
    ok(&[command, &file.display().to_string(), "--out", &d]);
    let svg = std::fs::read_to_string(dir.join(format!("{stem}.svg"))).unwrap();
    assert!(dir.join(format!("{stem}.png")).exists());
    (dir, svg)
}

#[test]
fn field_map_has_a_colour_bar_and_outlines() {
    let (_, svg) = plot_of(
        "field",
        "electrostatic/thesis_comb.toml",
        "plot-style-field",
        "potential",
    );
    let t = texts(&svg);
    // the colour bar: its label with the unit, and numbers from -V/2 to
    // +V/2 (the file's 100 V across the comb)
    assert!(
        t.iter().any(|(_, b)| b == "potential (V)"),
        "no colour-bar label"
    );
    let bar: Vec<f64> = t
        .iter()
        .filter(|(a, _)| a == "start")
        .filter_map(|(_, b)| b.parse::<f64>().ok())
        .collect();
    assert!(
        bar.contains(&-50.0) && bar.contains(&50.0) && bar.contains(&0.0),
        "colour-bar numbers {bar:?}"
    );
    // the outlines: closed five-point paths, named
    let closed = svg
        .split("<polyline")
        .skip(1)
        .filter(|p| {
            let pts = p
                .split("points=\"")
                .nth(1)
                .unwrap()
                .split('"')
                .next()
                .unwrap();
            let v: Vec<&str> = pts.split_whitespace().collect();
            v.len() == 5 && v[0] == v[4]
        })
        .count();
    // the comb's electrodes in the half section, the substrate, the mass
    assert!(closed >= 4, "{closed} outlines");
    assert!(t.iter().any(|(_, b)| b == "substrate"));
    assert!(t.iter().any(|(_, b)| b == "test mass"));
    assert!(has_y_numbers(&svg));
}

#[test]
fn simulate_draws_one_quantity_per_panel_on_a_scaled_time_axis() {
    let (dir, svg) = plot_of(
        "simulate",
        "control/mirror_stop.toml",
        "plot-style-simulate",
        "trajectory",
    );
    let t = texts(&svg);
    let has = |s: &str| t.iter().filter(|(_, b)| b == s).count();
    assert_eq!(has("position (m)"), 1);
    assert_eq!(has("velocity (m/s)"), 1);
    assert_eq!(has("force (N)"), 1);
    // the stop lasts milliseconds (the CSV's last time): the axes read ms
    let csv = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    let t_end: f64 = csv
        .lines()
        .last()
        .unwrap()
        .split(',')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!((1e-3..1.0).contains(&t_end), "{t_end}");
    assert_eq!(has("time (ms)"), 3, "a time axis in ms on each panel");
    assert_eq!(has("time (s)"), 0);
}

#[test]
fn noise_violin_noise_and_tf_write_svg_and_png_into_out() {
    let dir = temp_dir("plot-style-out");
    let d = dir.display().to_string();
    ok(&["noise", "--freq", "1:50:1000", "--out", &d]);
    ok(&[
        "tf",
        "--from",
        "ground.L",
        "--to",
        "readout",
        "--freq",
        "0.1:50:100",
        "--out",
        &d,
    ]);
    for f in [
        "noise.svg",
        "noise.png",
        "noise.csv",
        "tf.svg",
        "tf.png",
        "tf.csv",
    ] {
        assert!(dir.join(f).exists(), "{f}");
    }
    let tf = std::fs::read_to_string(dir.join("tf.csv")).unwrap();
    assert!(tf.starts_with("frequency_hz,re,im,magnitude,phase_deg\n"));
    assert_eq!(tf.lines().count(), 51);
    let noise = std::fs::read_to_string(dir.join("noise.svg")).unwrap();
    assert!(has_y_numbers(&noise));
    assert!(has_y_numbers(
        &std::fs::read_to_string(dir.join("tf.svg")).unwrap()
    ));
    let el = root().join("examples/elements/fused-silica-fibre-thick-ends.toml");
    let v = temp_dir("plot-style-violin");
    let vd = v.display().to_string();
    ok(&[
        "violin-noise",
        &el.display().to_string(),
        "--freq",
        "10:40:1000",
        "--out",
        &vd,
    ]);
    let svg = std::fs::read_to_string(v.join("violin_noise.svg")).unwrap();
    assert!(v.join("violin_noise.png").exists());
    assert!(has_y_numbers(&svg));
}

/// `(x, y, w, h)` of the legend box (the `#505050` frame) of an SVG.
fn legend_box(svg: &str) -> (f64, f64, f64, f64) {
    let tag = svg
        .split("<rect")
        .skip(1)
        .map(|t| &t[..t.find("/>").unwrap()])
        .find(|t| t.contains("stroke=\"#505050\""))
        .expect("a legend box");
    let attr = |name: &str| -> f64 {
        let k = format!(" {name}=\"");
        let i = tag.find(&k).unwrap() + k.len();
        tag[i..i + tag[i..].find('"').unwrap()].parse().unwrap()
    };
    (attr("x"), attr("y"), attr("width"), attr("height"))
}

#[test]
fn the_report_legends_cover_no_data() {
    let dir = temp_dir("plot-style-report");
    let d = dir.display().to_string();
    ok(&["report", "--out", &d]);
    for stem in ["noise", "noise_by_element", "transfer", "spot_spectra"] {
        let svg = std::fs::read_to_string(dir.join(format!("{stem}.svg"))).unwrap();
        let (bx, by, bw, bh) = legend_box(&svg);
        let mut n = 0;
        for p in svg.split("<polyline").skip(1) {
            let pts = p
                .split("points=\"")
                .nth(1)
                .unwrap()
                .split('"')
                .next()
                .unwrap();
            for xy in pts.split_whitespace() {
                let (x, y) = xy.split_once(',').unwrap();
                let (x, y): (f64, f64) = (x.parse().unwrap(), y.parse().unwrap());
                n += 1;
                assert!(
                    !(x >= bx && x <= bx + bw && y >= by && y <= by + bh),
                    "{stem}: point ({x}, {y}) under the legend"
                );
            }
        }
        assert!(n > 100, "{stem}: {n} points");
        assert!(has_y_numbers(&svg), "{stem}");
    }
}

#[test]
fn old_and_new_spellings_write_the_same_files() {
    let el = root().join("examples/elements/fused-silica-fibre-thick-ends.toml");
    let el = el.display().to_string();
    let (a, b) = (
        temp_dir("plot-style-shapes"),
        temp_dir("plot-style-modes-out"),
    );
    let (ad, bd) = (a.display().to_string(), b.display().to_string());
    ok(&["modes", &el, "--fmax", "600", "--shapes", &ad]);
    ok(&["modes", &el, "--fmax", "600", "--out", &bd]);
    let names = |d: &Path| {
        let mut v: Vec<String> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    };
    assert_eq!(names(&a), names(&b));
    assert!(names(&b).contains(&"shapes.png".to_string()));
    assert_eq!(
        std::fs::read_to_string(a.join("mode-001.csv")).unwrap(),
        std::fs::read_to_string(b.join("mode-001.csv")).unwrap()
    );
    let (c, e) = (temp_dir("plot-style-csv"), temp_dir("plot-style-ss-out"));
    ok(&["statespace", "--csv", &c.display().to_string()]);
    ok(&["statespace", "--out", &e.display().to_string()]);
    assert_eq!(names(&c), names(&e));
    assert_eq!(
        std::fs::read_to_string(c.join("A.csv")).unwrap(),
        std::fs::read_to_string(e.join("A.csv")).unwrap()
    );
    // --fmax and the older --fmax-modes of violin-noise: the same numbers
    let run = |flag: &str| {
        ok(&[
            "violin-noise",
            &el,
            "--freq",
            "100,500",
            flag,
            "3000",
            "--json",
        ])
    };
    assert_eq!(run("--fmax"), run("--fmax-modes"));
}
