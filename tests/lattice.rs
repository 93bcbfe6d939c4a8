//! Integration tests of `densest lattice`.

use crate::util::densest;
use std::f64::consts::PI;

fn json(args: &[&str]) -> serde_json::Value {
    let out = densest(args);
    assert!(out.status.success(), "densest {args:?} failed: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("JSON on stdout")
}

fn error(args: &[&str]) -> String {
    let out = densest(args);
    assert!(!out.status.success(), "densest {args:?} should fail");
    String::from_utf8_lossy(&out.stderr).to_string()
}

#[test]
fn spheroids_on_sc_at_the_papers_special_points() {
    for (x, phi, contacts) in
        [("1", PI / 6.0, 6), ("1/2", PI / 18f64.sqrt(), 12), ("2", PI * 3f64.sqrt() / 8.0, 8)]
    {
        let v = json(&["lattice", "--shape", "spheroid", "--lattice", "sc", "--aspect", x, "--json"]);
        assert!((v["phi"].as_f64().unwrap() - phi).abs() < 1e-12, "X = {x}: {v}");
        assert_eq!(v["contacts"].as_u64().unwrap(), contacts, "X = {x}");
        assert_eq!(v["orientation"].as_array().unwrap().len(), 3);
    }
}

#[test]
fn ellipse_at_x21_max_reaches_the_disk_density_with_six_contacts() {
    // X_21^max = (4 + √13)/√3 (Fig. 3 of the paper; Eq. (2) corrected).
    let x = format!("{:.17}", (4.0 + 13f64.sqrt()) / 3f64.sqrt());
    let v = json(&["lattice", "--shape", "ellipse", "--lattice", "square", "--aspect", &x, "--json"]);
    assert!((v["phi"].as_f64().unwrap() - PI / 12f64.sqrt()).abs() < 1e-12, "{v}");
    assert_eq!(v["contacts"].as_u64().unwrap(), 6);
    let w = v["orientation"].as_f64().unwrap();
    assert!((0.0..PI).contains(&w));
}

#[test]
fn rectangles_tile_at_five_and_follow_eq1_at_seven() {
    let v = json(&["lattice", "--shape", "rectangle", "--lattice", "square", "--aspect", "5", "--json"]);
    assert!((v["phi"].as_f64().unwrap() - 1.0).abs() < 1e-12);
    // Eq. (1): between X_21^max = 5 and X_31^max = 10, φ = max(5/X, X/10) = 5/7 at X = 7.
    let v = json(&["lattice", "--shape", "rectangle", "--lattice", "square", "--aspect", "7", "--json"]);
    assert!((v["phi"].as_f64().unwrap() - 5.0 / 7.0).abs() < 1e-12);
    // The orientation is the lattice direction (2, 1) or one of its images.
    let w = v["orientation"].as_f64().unwrap();
    let t = w.tan().abs();
    assert!((t - 0.5).abs() < 1e-9 || (t - 2.0).abs() < 1e-9, "ω = {w}");
}

#[test]
fn shape_file_octagon_on_the_square_lattice() {
    // A regular octagon (circumradius 1, vertex on +y) on Z²: check the
    // value against the admissibility of its own reported orientation.
    let v = json(&["lattice", "--shape", "shapes/octagon.toml", "--lattice", "square", "--json"]);
    let phi = v["phi"].as_f64().unwrap();
    // Never above 1, and at least what the unrotated octagon reaches: its
    // width across the flats is 2 cos(π/8), touching (1, 0) at scale 1/(2 cos(π/8)).
    let area = 2.0 * 2f64.sqrt();
    let s = 1.0 / (2.0 * (PI / 8.0).cos());
    assert!(phi <= 1.0 && phi >= s * s * area - 1e-12, "{phi}");
    assert!(v["contacts"].as_u64().unwrap() >= 4);
}

#[test]
fn refuses_bad_input_with_clear_messages() {
    let e = error(&["lattice", "--shape", "shapes/pentagon.toml", "--lattice", "square"]);
    assert!(e.contains("centrally symmetric"), "{e}");
    let e = error(&["lattice", "--shape", "shapes/fat_cross.toml", "--lattice", "square"]);
    assert!(e.contains("convex"), "{e}");
    let e = error(&["lattice", "--shape", "ellipse", "--lattice", "sc", "--aspect", "2"]);
    assert!(e.contains("dimensional"), "{e}");
    let e = error(&["lattice", "--shape", "ellipse", "--lattice", "square", "--aspect", "-1"]);
    assert!(e.contains("positive"), "{e}");
    let e = error(&["lattice", "--shape", "ellipse", "--lattice", "cubic-ish", "--aspect", "2"]);
    assert!(e.contains("unknown lattice"), "{e}");
    let e = error(&["lattice", "--shape", "ellipse", "--lattice", "square"]);
    assert!(e.contains("--aspect"), "{e}");
    let e = error(&["lattice", "--shape", "ellipse", "--lattice", "square", "--aspect-range", "3:1:10"]);
    assert!(e.contains("below"), "{e}");
    let e = error(&["lattice", "--shape", "nonexistent.toml", "--lattice", "square"]);
    assert!(e.contains("no such shape file"), "{e}");
}

#[test]
fn sweep_writes_csv_singular_points_and_svg() {
    let dir = std::env::temp_dir().join(format!("densest-lattice-sweep-{}", std::process::id()));
    let out = dir.to_str().unwrap();
    let v = json(&[
        "lattice",
        "--shape",
        "ellipse",
        "--lattice",
        "square",
        "--aspect-range",
        "1:12:221",
        "--out",
        out,
        "--json",
    ]);
    let pts = v["points"].as_array().unwrap();
    assert_eq!(pts.len(), 221);
    // φ(X) ≤ π/√12 everywhere; the paper's maxima in [1, 12] are at √3, 4.391, 9.128, 11.460.
    let hex = PI / 12f64.sqrt();
    assert!(pts.iter().all(|p| p["phi"].as_f64().unwrap() <= hex + 1e-13));
    let maxima: Vec<f64> = v["singular"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|s| s["kind"] == "max")
        .map(|s| s["aspect"].as_f64().unwrap())
        .collect();
    let want = [3f64.sqrt(), 4.3910670762, 9.1280519063, 11.459743395];
    assert_eq!(maxima.len(), want.len(), "{maxima:?}");
    for (m, w) in maxima.iter().zip(want) {
        assert!((m - w).abs() < 1e-6, "{maxima:?}");
    }
    let csv = std::fs::read_to_string(dir.join("lattice.csv")).unwrap();
    assert_eq!(csv.lines().count(), 222);
    assert!(csv.starts_with("aspect,phi,contacts,omega_rad"));
    let svg = std::fs::read_to_string(dir.join("lattice.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    assert!(dir.join("singular.csv").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

/// Aspect ratios far from 1 once never returned (the search visits every
/// lattice vector within a few body lengths); they are refused at once.
#[test]
fn aspect_ratios_outside_the_supported_range_are_refused_at_once() {
    let t0 = std::time::Instant::now();
    for (flag, value) in [
        ("--aspect", "1e-300"),
        ("--aspect", "1e-6"),
        ("--aspect", "1e4"),
        ("--aspect-range", "1e-6:1:10"),
        ("--aspect-range", "1:1e9:10"),
    ] {
        for (shape, lattice) in [("ellipse", "square"), ("spheroid", "fcc")] {
            let e = error(&["lattice", "--shape", shape, "--lattice", lattice, flag, value]);
            assert!(e.contains("outside the supported range 1e-3 to 1e3"), "{flag} {value}: {e}");
        }
    }
    assert!(t0.elapsed() < std::time::Duration::from_secs(10), "{:?}", t0.elapsed());
    let v = json(&["lattice", "--shape", "rectangle", "--lattice", "square", "--aspect", "1e-3", "--json"]);
    assert!(v["phi"].as_f64().unwrap() > 0.0, "{v}");
}

#[test]
fn an_occupied_sweep_directory_is_refused_before_the_sweep() {
    let file = std::env::temp_dir().join(format!("densest-lattice-occupied-{}", std::process::id()));
    std::fs::write(&file, "").unwrap();
    let e = error(&[
        "lattice",
        "--shape",
        "ellipse",
        "--lattice",
        "square",
        "--aspect-range",
        "1:12:100000",
        "--out",
        file.to_str().unwrap(),
    ]);
    assert!(e.contains("exists and is not a directory"), "{e}");
    std::fs::remove_file(&file).ok();
}
