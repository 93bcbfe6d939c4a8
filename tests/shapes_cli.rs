//! `densest shape` and `densest overlap` from the command line.

use crate::util::densest;

fn json(args: &[&str]) -> serde_json::Value {
    let out = densest(args);
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("one JSON object")
}

#[test]
fn every_shape_file_builds_and_reports_its_properties() {
    for entry in std::fs::read_dir(crate::util::root().join("shapes")).unwrap() {
        let path = entry.unwrap().path();
        let rel = format!("shapes/{}", path.file_name().unwrap().to_str().unwrap());
        let v = json(&["shape", &rel, "--json"]);
        if v["dim"] == 3 {
            continue; // a solid: tests/solids_cli.rs
        }
        let area = v["area"].as_f64().unwrap();
        assert!(area > 0.0 && area.is_finite(), "{rel}");
        assert!(v["circumradius"].as_f64().unwrap() >= v["inradius"].as_f64().unwrap(), "{rel}");
        assert!(!v["edges"].as_array().unwrap().is_empty(), "{rel}");
    }
}

#[test]
fn set_overrides_the_parameter() {
    let v = json(&["shape", "shapes/fat_cross.toml", "--set", "w=0.5", "--json"]);
    assert!((v["area"].as_f64().unwrap() - 4.0 * (2.0 * 0.5 - 0.25)).abs() < 1e-12);
    assert_eq!(v["centrally_symmetric"], true);
    let v = json(&["shape", "shapes/curved_triangle.toml", "--set", "k=-0.8", "--json"]);
    assert_eq!(v["convex"], false);
    let spikes = v["edges"].as_array().unwrap().iter().filter(|e| e["kind"] == "spike").count();
    assert_eq!(spikes, 3);
}

#[test]
fn overlap_answers_per_pose_and_benchmarks() {
    let tmp = tempfile::Builder::new().prefix("densest-poses-").tempdir().unwrap();
    let dir = tmp.path();
    let poses = dir.join("poses.txt");
    // Octagon apothem cos(π/8): face-to-face at distance 2·apothem after a π/8 turn of both...
    // here: pentagons far apart, overlapping at the same spot, and a near touch.
    std::fs::write(&poses, "# dx,dy,dtheta\n3.0,0,0\n0,0,0.3\n0.5,0.5,1.0\n").unwrap();
    let p = poses.to_str().unwrap();
    let out = densest(&["overlap", "shapes/pentagon.toml", "shapes/crescent.toml", "--poses", p]);
    assert!(out.status.success());
    assert_eq!(String::from_utf8_lossy(&out.stdout), "0\n1\n1\n");
    let out =
        densest(&["overlap", "shapes/octagon.toml", "shapes/octagon.toml", "--poses", p, "--bench", "10"]);
    let ns: f64 = String::from_utf8_lossy(&out.stdout).trim().parse().unwrap();
    assert!(ns > 0.0);
    std::fs::write(&poses, "1.0,2.0\n").unwrap();
    let out = densest(&["overlap", "shapes/octagon.toml", "shapes/octagon.toml", "--poses", p]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("line 1: expected dx,dy,dtheta"));
}
