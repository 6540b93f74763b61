//! `airride compare` and `airride report`: every table and figure is written, with the
//! expected content and sizes.

mod common;

use std::path::{Path, PathBuf};

use common::{airride, stderr};

fn scratch(name: &str) -> PathBuf {
    common::fresh_dir("report", name)
}

/// Width and height from a PNG's IHDR chunk.
fn png_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).expect("read png");
    assert_eq!(
        &bytes[..8],
        b"\x89PNG\r\n\x1a\n",
        "{} is not a PNG",
        path.display()
    );
    assert_eq!(&bytes[12..16], b"IHDR");
    let be = |b: &[u8]| u32::from_be_bytes([b[0], b[1], b[2], b[3]]);
    (be(&bytes[16..20]), be(&bytes[20..24]))
}

fn check_figure(dir: &Path, stem: &str, size: (u32, u32)) {
    let png = dir.join(format!("{stem}.png"));
    let svg = dir.join(format!("{stem}.svg"));
    assert_eq!(png_size(&png), size, "{}", png.display());
    let png_len = std::fs::metadata(&png).expect("png").len();
    assert!(
        png_len > 10_000,
        "{} is only {png_len} bytes",
        png.display()
    );
    let text = std::fs::read_to_string(&svg).expect("svg");
    assert!(
        text.len() > 5_000,
        "{} is only {} bytes",
        svg.display(),
        text.len()
    );
    assert!(text.contains("<svg"), "{}", svg.display());
    assert!(
        text.contains(&format!("width=\"{}\"", size.0))
            && text.contains(&format!("height=\"{}\"", size.1)),
        "{} has not the size {size:?}",
        svg.display()
    );
}

#[test]
fn report_writes_every_figure_as_png_and_svg() {
    let out = scratch("paper");
    let o = airride(&["report", "--out", out.to_str().expect("utf-8")]);
    assert!(o.status.success(), "{}", stderr(&o));
    for (stem, size) in airride_report::FIGURE_SIZES {
        check_figure(&out, stem, size);
    }
    let svg = std::fs::read_to_string(out.join("braking.svg")).expect("svg");
    for label in ["time [s]", "pitch [deg]", "A_z [m/s²]", "T1 = 300 N"] {
        assert!(svg.contains(label), "braking.svg lacks `{label}`");
    }
}

#[test]
fn report_without_its_scenarios_is_bad_input() {
    let out = scratch("no-scenarios");
    let o = airride(&[
        "report",
        "--out",
        out.to_str().expect("utf-8"),
        "--scenarios",
        "no/such/dir",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--scenarios"), "{}", stderr(&o));
}

#[test]
fn compare_writes_five_modes_normalized_to_hard() {
    let out = scratch("compare");
    let o = airride(&[
        "compare",
        "scenarios/paper-braking.toml",
        "--out",
        out.to_str().expect("utf-8"),
        "--set",
        "duration_secs=5.5",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("| index | soft | hard | basic | paper | multichamber |"),
        "{stdout}"
    );

    let csv = std::fs::read_to_string(out.join("compare.csv")).expect("csv");
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let modes: Vec<&str> = rows.iter().map(|r| r[0]).collect();
    assert_eq!(modes, ["soft", "hard", "basic", "paper", "multichamber"]);
    let hard = &rows[1];
    let norm: Vec<usize> = (0..header.len())
        .filter(|&i| header[i].ends_with("_norm"))
        .collect();
    assert_eq!(norm.len(), 6, "{header:?}");
    let mut present = 0;
    for &i in &norm {
        if !hard[i].is_empty() {
            present += 1;
            assert_eq!(
                hard[i].parse::<f64>().expect("number"),
                1.0,
                "{}",
                header[i]
            );
        }
    }
    // A braking run has J_pitch, J_z (all three) and the weighted rms.
    assert!(present >= 5, "{hard:?}");
    let j_pitch = header
        .iter()
        .position(|h| *h == "j_pitch_norm")
        .expect("column");
    let soft_pitch: f64 = rows[0][j_pitch].parse().expect("number");
    assert!(
        soft_pitch > 1.2,
        "the soft car pitches more than hard: {soft_pitch}"
    );

    let md = std::fs::read_to_string(out.join("compare.md")).expect("md");
    assert!(md.contains("## Normalized by hard"), "{md}");
    check_figure(&out, "compare-roll", (1200, 600));
    check_figure(&out, "compare-indexes", (1200, 600));
}

#[test]
fn compare_help_has_examples() {
    for command in ["compare", "report"] {
        let o = airride(&[command, "--help"]);
        assert!(o.status.success());
        let text = String::from_utf8_lossy(&o.stdout);
        assert!(text.contains("Examples:"), "{text}");
        assert!(text.contains(&format!("airride {command} ")), "{text}");
    }
}
