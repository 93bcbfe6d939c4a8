//! Integration tests of `densest billiards`.

use crate::util::densest;

fn json(args: &[&str]) -> serde_json::Value {
    let out = densest(args);
    assert!(out.status.success(), "densest {args:?} failed: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("JSON on stdout")
}

#[test]
fn ten_disks_in_the_square_json_has_the_documented_fields() {
    let v = json(&[
        "billiards",
        "--container",
        "square",
        "--n",
        "10",
        "--seeds",
        "8",
        "--rate",
        "0.01",
        "--json",
    ]);
    let best = &v["best"];
    let phi = best["phi"].as_f64().unwrap();
    assert!((phi - 0.690035785264).abs() < 1e-9, "{phi}");
    assert_eq!(best["n"], 10);
    assert_eq!(best["container"], "square");
    assert_eq!(best["disks"].as_array().unwrap().len(), 10);
    for d in best["disks"].as_array().unwrap() {
        assert!(d["x"].is_f64() && d["y"].is_f64() && d["r"].is_f64());
    }
    for key in ["contacts", "rattlers", "collisions"] {
        assert!(best[key].is_u64(), "{key}");
    }
    assert!(best["elapsed_s"].is_f64());
    // About a third of the seeds reach the optimum; the issue asks for the best of 8.
    assert_eq!(v["runs"].as_array().unwrap().len(), 8);
}

#[test]
fn seeds_do_not_depend_on_the_thread_count() {
    let args = ["billiards", "--container", "torus", "--n", "30", "--seeds", "3", "--rate", "0.1", "--json"];
    let in_pool = |threads: &str| {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_densest"))
            .args(args)
            .env("RAYON_NUM_THREADS", threads)
            .current_dir(crate::util::root())
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        serde_json::from_slice::<serde_json::Value>(&out.stdout).unwrap()
    };
    let a = in_pool("1");
    let b = in_pool("2");
    // The deprecated --threads still sets the pool size.
    let c = json(&[&args[..], &["--threads", "1"]].concat());
    for k in 0..3 {
        for other in [&b, &c] {
            assert_eq!(a["runs"][k]["phi"], other["runs"][k]["phi"]);
            assert_eq!(a["runs"][k]["collisions"], other["runs"][k]["collisions"]);
        }
    }
}

#[test]
fn run_file_and_outputs_are_written() {
    let dir = std::env::temp_dir().join(format!("densest-billiards-test-{}", std::process::id()));
    let dir_s = dir.to_str().unwrap();
    let out = densest(&["billiards", "runs/billiards_triangle_16.toml", "--seeds", "2", "--out", dir_s]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("reference phi 0.718174807623"), "{stdout}");
    let best: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("best.json")).unwrap()).unwrap();
    assert!(best["best"]["phi"].as_f64().unwrap() > 0.71);
    let svg = std::fs::read_to_string(dir.join("best.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("<polygon") && svg.trim_end().ends_with("</svg>"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_input_is_a_clear_error() {
    for (args, needle) in [
        (vec!["billiards", "--container", "cube", "--n", "5"], "unknown container"),
        (vec!["billiards", "--container", "square"], "--n"),
        (vec!["billiards", "--container", "square", "--n", "0"], "at least one disk"),
        (vec!["billiards", "--container", "torus", "--n", "3"], "too few"),
        (vec!["billiards", "--container", "square", "--n", "5", "--rate", "-1"], "rate"),
        (vec!["billiards", "--container", "circle", "--n", "5", "--aspect", "2"], "aspect"),
        (vec!["billiards", "--container", "torus", "--n", "5", "--hex", "3x"], "--hex"),
        (vec!["billiards", "--container", "torus", "--n", "10", "--hex", "2x2"], "does not match"),
        (vec!["billiards", "no-such-file.toml"], "no-such-file.toml"),
        (vec!["billiards", "--container", "torus", "--n", "10", "--max-collisions", "0"], "--max-collisions"),
        (vec!["billiards", "--container", "torus", "--n", "10", "--seeds", "1000000"], "--seeds"),
        (
            vec![
                "billiards",
                "--container",
                "torus",
                "--n",
                "10",
                "--seed",
                "18446744073709551615",
                "--seeds",
                "2",
            ],
            "--seed",
        ),
        // An output that cannot be written is refused before a long run.
        (
            vec!["billiards", "--container", "torus", "--n", "2000000", "--out", "Cargo.toml"],
            "not a directory",
        ),
    ] {
        let out = densest(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}

#[test]
fn grain_statistics_and_picture_are_written_and_consistent() {
    let dir = std::env::temp_dir().join(format!("densest-billiards-grains-{}", std::process::id()));
    let dir_s = dir.to_str().unwrap();
    let args = [
        "billiards",
        "--container",
        "torus",
        "--n",
        "300",
        "--seeds",
        "2",
        "--rate",
        "0.1",
        "--json",
        "--out",
        dir_s,
    ];
    let v = json(&args);
    let n = 300.0;
    let definition = &v["grain_definition"];
    let min_grain = definition["min_grain"].as_f64().unwrap();
    assert!(definition["psi6_threshold"].as_f64().unwrap() > 0.0);
    let mut records: Vec<&serde_json::Value> = vec![&v["best"]];
    records.extend(v["runs"].as_array().unwrap());
    assert_eq!(records.len(), 3);
    for r in records {
        let g = &r["grains"];
        let crystalline = g["crystalline_fraction"].as_f64().unwrap();
        let (count, mean) = (g["grains"].as_f64().unwrap(), g["mean_size"].as_f64().unwrap());
        let largest = g["largest"].as_f64().unwrap();
        assert!((0.0..=1.0).contains(&crystalline), "{g}");
        // The grains hold crystalline disks only, and at least min_grain each.
        assert!(count * mean <= crystalline * n + 1e-9, "{g}");
        if count > 0.0 {
            assert!(largest >= mean && mean >= min_grain && largest <= n, "{g}");
        } else {
            assert_eq!(largest, 0.0, "{g}");
        }
        assert!((g["largest_fraction"].as_f64().unwrap() - largest / n).abs() < 1e-12, "{g}");
        let rate = r["effective_rate"].as_f64().unwrap();
        assert!(rate > 0.0 && rate <= 0.1 * 1.5, "{rate}");
    }
    let picture = std::fs::read_to_string(dir.join("best_grains.svg")).unwrap();
    assert!(picture.starts_with("<svg") && picture.contains("crystalline") && picture.contains("<circle"));
    assert!(std::fs::metadata(dir.join("best_grains.png")).unwrap().len() > 1000);
    let text = densest(&args[..args.len() - 3]);
    assert!(String::from_utf8_lossy(&text.stdout).contains("crystalline"));
    std::fs::remove_dir_all(&dir).ok();
}

/// The best-known table (tests/billiards_best_known.toml): every n = 2..30
/// in each container, and each density follows from the printed digits by
/// the container's convention, to what those digits resolve.
#[test]
fn best_known_densities_follow_from_the_printed_digits() {
    let text = std::fs::read_to_string(crate::util::root().join("tests/billiards_best_known.toml")).unwrap();
    let table: toml::Table = toml::from_str(&text).unwrap();
    let pi = std::f64::consts::PI;
    let s3 = 3f64.sqrt();
    for container in ["square", "circle", "triangle"] {
        let entries = table[container].as_array().unwrap();
        let ns: Vec<i64> = entries.iter().map(|e| e["n"].as_integer().unwrap()).collect();
        assert_eq!(ns, (2..=30).collect::<Vec<_>>(), "{container}");
        for e in entries {
            let n = e["n"].as_integer().unwrap() as f64;
            let phi = e["phi"].as_float().unwrap();
            let source = e["source"].as_str().unwrap();
            assert!(!source.is_empty());
            let Some(printed) = e.get("printed").and_then(|p| p.as_str()) else {
                // Only closed forms may stand without printed digits.
                assert!(e.get("expr").is_some() && source == "exact", "{container} {n}");
                continue;
            };
            let x: f64 = printed.parse().unwrap();
            let r = match e["quantity"].as_str().unwrap() {
                "r" => x,
                "d" => x / (2.0 + 2.0 * s3 * x),
                other => panic!("unknown quantity {other}"),
            };
            let from_digits = match container {
                "square" => n * pi * r * r,
                "circle" => n * r * r,
                _ => n * pi * r * r / (s3 / 4.0),
            };
            // 12 decimals of r move phi by at most ~1e-11 here.
            assert!((phi - from_digits).abs() < 2e-11, "{container} {n}: {phi} vs {from_digits}");
        }
    }
}

/// The default search of a small case: 16 seeds on the rate ladder, each
/// with its restarts, reports how sure it is, and the best packing of 10
/// disks in the triangle (the 4-row lattice) is certified jammed.
#[test]
fn default_search_reports_its_confidence() {
    let v = json(&["billiards", "--container", "triangle", "--n", "10", "--json"]);
    let best = v["best"]["phi"].as_f64().unwrap();
    let lattice =
        10.0 * std::f64::consts::PI * (1.0f64 / (6.0 + 2.0 * 3f64.sqrt())).powi(2) / (3f64.sqrt() / 4.0);
    assert!((best - lattice).abs() < 1e-12, "{best} vs {lattice}");
    let c = &v["confidence"];
    assert_eq!(c["seeds"], 16);
    assert_eq!(c["runs"], 64);
    assert_eq!(c["certified"], true);
    let at_best = c["seeds_at_best"].as_u64().unwrap();
    assert!((1..=16).contains(&at_best));
    assert!(c["distinct_packings"].as_u64().unwrap() >= 1);
    let runs = v["runs"].as_array().unwrap();
    let rates: Vec<f64> = runs.iter().take(4).map(|r| r["rate"].as_f64().unwrap()).collect();
    assert_eq!(rates, [1.0, 0.1, 0.01, 0.001]);
    for r in runs {
        let phis = r["run_phis"].as_array().unwrap();
        assert_eq!(phis.len(), 4);
        let seed_best = phis.iter().map(|p| p.as_f64().unwrap()).fold(0.0, f64::max);
        assert_eq!(seed_best, r["phi"].as_f64().unwrap());
    }
}

#[test]
fn one_disk_filling_the_circle_is_certified_and_small_hard_wall_cases_still_are() {
    // Regression: the disk that fills the circle (φ = 1) touches the wall
    // all round; its one linearised contact had no direction (its centre is
    // the circle's), so the LP found a "motion that grows the disks" and
    // the disk was counted a rattler.
    let v = json(&["billiards", "--container", "circle", "--n", "1", "--seeds", "2", "--json"]);
    assert!((v["best"]["phi"].as_f64().unwrap() - 1.0).abs() < 1e-12, "{}", v["best"]["phi"]);
    assert_eq!(v["confidence"]["certified"], true, "{}", v["confidence"]);
    assert_eq!(v["best"]["rattlers"], 0);
    for container in ["circle", "square", "triangle"] {
        for n in ["2", "3"] {
            let v = json(&["billiards", "--container", container, "--n", n, "--seeds", "2", "--json"]);
            assert_eq!(v["confidence"]["certified"], true, "{container} {n}: {}", v["confidence"]);
        }
    }
}

#[test]
fn a_thousand_threads_asked_for_cost_no_more_than_one() {
    // Regression: RAYON_NUM_THREADS=1000 made rayon start 1000 threads on
    // this machine's few cores, whose search for work took 15 s of a 0.9 s
    // run; the pool is now no larger than the cores and the seeds.
    let args =
        ["billiards", "--container", "square", "--n", "6", "--seeds", "4", "--restarts", "0", "--json"];
    let timed = |threads: &str| {
        let start = std::time::Instant::now();
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_densest"))
            .args(args)
            .env("RAYON_NUM_THREADS", threads)
            .current_dir(crate::util::root())
            .output()
            .unwrap();
        let seconds = start.elapsed().as_secs_f64();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        (serde_json::from_slice::<serde_json::Value>(&out.stdout).unwrap(), seconds)
    };
    let (one, t_one) = timed("1");
    let (many, t_many) = timed("1000");
    for k in 0..4 {
        assert_eq!(one["runs"][k]["phi"], many["runs"][k]["phi"]);
        assert_eq!(one["runs"][k]["collisions"], many["runs"][k]["collisions"]);
    }
    assert!(t_many < 3.0 * t_one + 2.0, "1000 threads: {t_many:.2} s, one thread: {t_one:.2} s");
}
