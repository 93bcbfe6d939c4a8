//! `densest run`, `verify` and `check` from the command line.

use crate::util::{densest, root};
use std::process::Command;

fn run_in(dir: &str, threads: &str) -> Vec<u8> {
    let out = Command::new(env!("CARGO_BIN_EXE_densest"))
        .args(["run", "runs/octagon_N2.toml", "--seeds", "2", "--out", dir, "--json"])
        .env("RAYON_NUM_THREADS", threads)
        .current_dir(root())
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    std::fs::read(root().join(dir).join("best.json")).unwrap()
}

#[test]
fn same_seeds_give_identical_packings_whatever_the_thread_count() {
    let one = run_in("target/test-out/det-1", "1");
    let two = run_in("target/test-out/det-2", "2");
    assert_eq!(one, two, "best.json differs between 1 and 2 threads");
}

#[test]
fn inverted_starts_are_identical_whatever_the_thread_count() {
    // Quenches from copies of a lattice packing (every second turned by π)
    // and from random starts, alternately.
    let dir = root().join("target/test-out/inverted");
    std::fs::create_dir_all(&dir).unwrap();
    let shape = root().join("shapes/crescent.toml");
    let file = dir.join("crescent_inverted.toml");
    let text = format!(
        "shape = {:?}\nset = {{ k = -0.8 }}\nbasis = 2\nquenches = 3\nstarts = \"alternate\"\n[main]\nmax_cycles = 150\nreexpansion = 0.0\n",
        shape.to_str().unwrap()
    );
    std::fs::write(&file, text).unwrap();
    let run = |threads: &str| {
        let out_dir = dir.join(format!("out-{threads}"));
        let out = Command::new(env!("CARGO_BIN_EXE_densest"))
            .args(["run", file.to_str().unwrap(), "--seeds", "2", "--out", out_dir.to_str().unwrap()])
            .env("RAYON_NUM_THREADS", threads)
            .current_dir(root())
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        std::fs::read(out_dir.join("best.json")).unwrap()
    };
    assert_eq!(run("1"), run("2"), "best.json differs between 1 and 2 threads");
}

#[test]
fn run_writes_a_packing_that_verifies_and_a_picture() {
    let out =
        densest(&["run", "runs/octagon_N1.toml", "--seeds", "2", "--out", "target/test-out/oct1", "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let phi = v["best"]["phi"].as_f64().unwrap();
    // Octagon lattice optimum 4(3 − √2)/7; the paper's own run reached 0.906144.
    let optimum = 4.0 * (3.0 - 2f64.sqrt()) / 7.0;
    // With the polishing stage: the optimum to every printed digit (contacts
    // are accepted up to the touching tolerance, so a hair above is possible).
    assert!((phi - optimum).abs() < 2e-12, "phi = {phi}, optimum {optimum}");
    assert_eq!(v["runs"].as_array().unwrap().len(), 2);
    assert!(v["reference"]["phi"].as_f64().is_some());
    for f in ["best.json", "best.svg", "best.png"] {
        assert!(root().join("target/test-out/oct1").join(f).exists(), "{f}");
    }
    let out = densest(&["verify", "target/test-out/oct1/best.json", "--json"]);
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["ok"], true);
    assert_eq!(v["overlapping_pairs"], 0);
    // A jammed lattice packing touches at least three pairs of neighbours.
    assert!(v["contacts"].as_u64().unwrap() >= 3, "{v}");
    assert!(v["min_gap"].is_null(), "every pair within reach of the optimum touches: {v}");
}

#[test]
fn verify_counts_no_contacts_in_an_expanded_packing() {
    let path = root().join("runs/bench/octagon_N4_jammed.json");
    let mut v: serde_json::Value = serde_json::from_slice(&std::fs::read(&path).unwrap()).unwrap();
    // Scale the cell and the positions by 1 %: every contact opens.
    scale_packing(&mut v, 1.01);
    let dir = root().join("target/test-out/expanded");
    std::fs::create_dir_all(&dir).unwrap();
    let expanded = dir.join("octagon_N4.json");
    std::fs::write(&expanded, serde_json::to_vec(&v).unwrap()).unwrap();
    let out = densest(&["verify", expanded.to_str().unwrap(), "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    // φ is stated for the unscaled cell, so the recomputed one differs.
    assert_eq!(v["overlapping_pairs"], 0, "{v}");
    assert_eq!(v["contacts"], 0, "{v}");
    let gap = v["min_gap"].as_f64().unwrap();
    assert!(gap > 1e-3 && gap < 0.1, "{v}");
}

/// Multiplies a packing file's lattice and positions by `factor`.
fn scale_packing(v: &mut serde_json::Value, factor: f64) {
    for row in v["lattice"].as_array_mut().unwrap() {
        for x in row.as_array_mut().unwrap() {
            *x = serde_json::json!(x.as_f64().unwrap() * factor);
        }
    }
    for p in v["particles"].as_array_mut().unwrap() {
        for k in ["x", "y"] {
            p[k] = serde_json::json!(p[k].as_f64().unwrap() * factor);
        }
    }
}

#[test]
fn polishing_reaches_the_pentagon_double_lattice_and_can_be_turned_off() {
    let phi = |extra: &[&str]| {
        let mut args = vec!["run", "runs/pentagon_N2.toml", "--seeds", "1", "--json"];
        args.extend_from_slice(extra);
        let out = densest(&args);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        v["best"]["phi"].as_f64().unwrap()
    };
    let optimum = (5.0 - 5f64.sqrt()) / 3.0;
    let polished = phi(&["--out", "target/test-out/pent-polish"]);
    assert!((polished - optimum).abs() < 2e-12, "phi = {polished}, optimum {optimum}");
    let plain = phi(&["--out", "target/test-out/pent-plain", "--no-polish"]);
    assert!(plain < optimum - 1e-9, "without polishing the search alone stops short: {plain}");
}

#[test]
fn verify_catches_an_overlapping_packing() {
    let out =
        densest(&["run", "runs/pentagon_N2.toml", "--seeds", "1", "--out", "target/test-out/pent", "--json"]);
    assert!(out.status.success());
    let path = root().join("target/test-out/pent/best.json");
    let mut v: serde_json::Value = serde_json::from_slice(&std::fs::read(&path).unwrap()).unwrap();
    // Shrink the cell by 1%: the jammed packing must now overlap.
    scale_packing(&mut v, 0.99);
    let bad = root().join("target/test-out/pent/shrunk.json");
    std::fs::write(&bad, serde_json::to_vec(&v).unwrap()).unwrap();
    let out = densest(&["verify", "target/test-out/pent/shrunk.json"]);
    assert_eq!(out.status.code(), Some(1));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("FAILED") && text.contains("MISMATCH"), "{text}");
}

#[test]
fn check_rejects_unknown_case_names() {
    let out = densest(&["check", "no-such-case"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no case named"));
}

/// `densest run` with stdout and stderr captured (stderr is then not a
/// terminal, as in a log): exit code, stdout, stderr.
fn run_logged(args: &[&str]) -> (Option<i32>, String, String) {
    let mut all = vec!["run"];
    all.extend_from_slice(args);
    let out = densest(&all);
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn a_log_gets_one_line_per_finished_basis_size() {
    let out = root().join("target/test-out/log-lines");
    let (code, stdout, stderr) =
        run_logged(&["shapes/octagon.toml", "--basis", "2", "--seeds", "1", "--out", out.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{stderr}");
    let lines: Vec<&str> = stderr.lines().filter(|l| l.contains(" done (")).collect();
    assert_eq!(lines.len(), 2, "{stderr}");
    assert!(lines[0].starts_with("densest: N = 1 done (1 of 2 sizes): best φ = 0.9"), "{stderr}");
    assert!(lines[1].starts_with("densest: N = 2 done (2 of 2 sizes): best φ = 0.9"), "{stderr}");
    assert!(lines.iter().all(|l| l.ends_with(" s CPU")), "{stderr}");
    assert!(stdout.contains("CPU s"), "{stdout}");
}

#[test]
fn a_log_gets_one_line_per_finished_billiards_seed() {
    let out = root().join("target/test-out/log-lines-billiards");
    let args =
        ["billiards", "--container", "square", "--n", "5", "--seeds", "2", "--out", out.to_str().unwrap()];
    let run = densest(&args);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "{stderr}");
    for seed in [0, 1] {
        let line = format!("densest: seed {seed} done: φ = 0.6737651");
        assert_eq!(
            stderr.lines().filter(|l| l.starts_with(&line) && l.ends_with(" s wall")).count(),
            1,
            "{stderr}"
        );
    }
}

#[test]
fn the_seconds_reported_are_cpu_time_not_wall_time_per_slice() {
    // Four seeds on four threads sharing one core: each slice waits for
    // the other threads, so wall time per slice is about four times the
    // seed's time on the core. The seeds' seconds cannot add up to more
    // than the one core gave in the run's wall time.
    let out_dir = root().join("target/test-out/cpu-seconds");
    let out = Command::new("taskset")
        .args(["-c", "0", env!("CARGO_BIN_EXE_densest"), "run", "runs/octagon_N1.toml", "--seeds", "4"])
        .args(["--json", "--out", out_dir.to_str().unwrap()])
        .env("RAYON_NUM_THREADS", "4")
        .current_dir(root())
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let wall = v["elapsed_s"].as_f64().unwrap();
    let seeds: f64 = v["runs"].as_array().unwrap().iter().map(|r| r["elapsed_s"].as_f64().unwrap()).sum();
    assert!(seeds > 0.0 && seeds <= wall * 1.02 + 0.02, "seeds' seconds {seeds} on one core in {wall} s");
    let size: f64 = v["sizes"][0]["elapsed_s"].as_f64().unwrap();
    assert!((size - seeds).abs() < 1e-9, "{size} vs {seeds}");
}

#[test]
fn the_reference_is_printed_with_its_source_and_the_touching_slack_explained() {
    let out = root().join("target/test-out/reference-source");
    let (code, stdout, stderr) =
        run_logged(&["runs/pentagon_N2.toml", "--seeds", "1", "--out", out.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{stderr}");
    assert!(
        stdout.contains(
            "reference: phi = 0.921310674167, Atkinson-Jiao-Torquato 2012 (PRE 86, 031302; arXiv text 001), \
             Sec. I (seed tables: ajt-pentagon)"
        ),
        "{stdout}"
    );
    // Seed 1 ends a hair above the optimum: contacts touch within the tolerance.
    let line = stdout.lines().find(|l| l.starts_with("found − reference = +")).expect(&stdout);
    assert!(line.contains("less than the touching tolerance") && line.contains("1e-12"), "{line}");
}

#[test]
fn a_run_stopped_by_its_cycle_limit_before_converging_says_so() {
    let dir = root().join("target/test-out/cycle-limit");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("octagon_short.toml");
    let shape = root().join("shapes/octagon.toml");
    let text =
        format!("shape = {:?}\nbasis = 1\nquenches = 1\n[main]\nmax_cycles = 30\n", shape.to_str().unwrap());
    std::fs::write(&file, text).unwrap();
    let out = dir.join("out");
    let args = [file.to_str().unwrap(), "--seeds", "1", "--no-fine-tune", "--out", out.to_str().unwrap()];
    let (code, stdout, stderr) = run_logged(&args);
    assert_eq!(code, Some(0), "{stderr}");
    let note = stdout.lines().find(|l| l.starts_with("note: N = 1, seed 1: the main stage")).expect(&stdout);
    assert!(note.contains("ended at its limit of 30 cycles, not converged"), "{note}");
    assert!(note.contains("raise [main] max_cycles"), "{note}");
    let v = run_json(&args);
    let limit = &v["runs"][0]["unconverged"];
    assert_eq!(
        (&limit["stage"], &limit["max_cycles"]),
        (&serde_json::json!("main"), &serde_json::json!(30)),
        "{v}"
    );
    assert!(limit["rise"].as_f64().unwrap() > limit["tolerance"].as_f64().unwrap(), "{limit}");
    // A run that converges says nothing of the kind.
    let out = root().join("target/test-out/cycle-limit-converged");
    let (code, stdout, stderr) =
        run_logged(&["runs/octagon_N1.toml", "--seeds", "1", "--out", out.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{stderr}");
    assert!(!stdout.contains("note:"), "{stdout}");
    let v = run_json(&["runs/octagon_N1.toml", "--seeds", "1", "--out", out.to_str().unwrap()]);
    assert!(v["runs"][0]["unconverged"].is_null(), "{v}");
}

#[test]
fn the_title_and_the_picture_follow_set() {
    let out = root().join("target/test-out/set-title");
    let (code, stdout, stderr) = run_logged(&[
        "shapes/pentagon.toml",
        "--set",
        "sides=6",
        "--basis",
        "1",
        "--seeds",
        "1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, Some(0), "{stderr}");
    assert!(stdout.starts_with("regular 6-gon (pentagon) with N = 1, 1 seeds"), "{stdout}");
    let svg = std::fs::read_to_string(out.join("best.svg")).unwrap();
    assert!(svg.contains(">regular 6-gon  N = 1") && !svg.contains(">pentagon"), "{svg}");
    // Setting the file's own value keeps its name.
    let out = root().join("target/test-out/set-title-same");
    let (code, stdout, stderr) = run_logged(&[
        "shapes/pentagon.toml",
        "--set",
        "sides=5",
        "--basis",
        "1",
        "--seeds",
        "1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, Some(0), "{stderr}");
    assert!(stdout.starts_with("pentagon with N = 1, 1 seeds"), "{stdout}");
}

#[test]
fn a_negative_seed_count_is_told_what_a_seed_count_is() {
    for command in ["run", "sweep"] {
        let out = densest(&[command, "shapes/pentagon.toml", "--seeds", "-1"]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{stderr}");
        assert!(!stderr.contains("-- -1"), "{stderr}");
        assert!(stderr.contains("'--seeds <SEEDS>'") && stderr.contains("at least 1"), "{stderr}");
        // Too many seeds is the flag's fault, not the file's.
        let out = densest(&[command, "shapes/pentagon.toml", "--seeds", "20000"]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{stderr}");
        assert!(stderr.contains("'--seeds <SEEDS>': seeds = 20000: at most 10000"), "{stderr}");
    }
    let out = densest(&["run", "shapes/pentagon.toml", "--basis", "-1"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("--basis: basis \"-1\": \"-1\" is negative; each basis is at least 1 particle"),
        "{stderr}"
    );
}

#[test]
fn a_file_of_another_kind_is_named_as_that_kind() {
    let out = densest(&["run", "tests/check.toml"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("tests/check.toml: this is a case file of `densest check --cases`"), "{stderr}");
    // A run file where a shape file belongs is named as a run file.
    for args in [
        &["shape", "runs/pentagon_N2.toml"][..],
        &["lattice", "--shape", "runs/pentagon_N2.toml", "--lattice", "square", "--aspect", "1"],
    ] {
        let out = densest(args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{stderr}");
        assert!(
            stderr.contains("runs/pentagon_N2.toml: this is a run file; expected a shape file"),
            "{stderr}"
        );
    }
}

#[test]
fn ctrl_c_stops_and_still_writes_the_best_packing() {
    let dir = root().join("target/test-out/interrupt");
    let _ = std::fs::remove_dir_all(&dir);
    let mut child = Command::new(env!("CARGO_BIN_EXE_densest"))
        .args(["run", "runs/crescent_k-0.5_N2.toml", "--out", "target/test-out/interrupt"])
        .current_dir(root())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(1500));
    let killed = Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap();
    assert!(killed.success());
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130), "an interrupted run exits with 130");
    let v: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("best.json")).unwrap()).unwrap();
    assert_eq!(v["interrupted"], true);
    let out = densest(&["verify", "target/test-out/interrupt/best.json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stdout));
}

/// `densest run ... --json` from the workspace root, parsed.
fn run_json(args: &[&str]) -> serde_json::Value {
    let mut all = vec!["run"];
    all.extend_from_slice(args);
    all.push("--json");
    let out = densest(&all);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

/// The best φ at each basis size of a `run --json` output, by size.
fn phi_by_size(v: &serde_json::Value) -> Vec<(u64, f64)> {
    v["sizes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| (s["basis"].as_u64().unwrap(), s["phi"].as_f64().unwrap()))
        .collect()
}

#[test]
fn basis_four_alone_also_runs_its_divisors_and_is_never_below_them() {
    // Fat cross w = 0.55: its lattice (29/31) is its densest packing; a
    // 4-particle search from random starts alone ended at 0.9107780.
    let v = run_json(&[
        "shapes/fat_cross.toml",
        "--set",
        "w=0.55",
        "--basis",
        "4",
        "--seeds",
        "1",
        "--out",
        "target/test-out/fat-cross-N4",
    ]);
    let sizes = phi_by_size(&v);
    assert_eq!(sizes.iter().map(|s| s.0).collect::<Vec<_>>(), [1, 2, 4], "{v}");
    let (_, at4) = sizes[2];
    assert!(sizes.iter().all(|&(_, phi)| at4 >= phi), "{sizes:?}");
    assert!(at4 > 29.0 / 31.0 - 1e-9, "{sizes:?}");
    let runs = v["runs"].as_array().unwrap();
    assert_eq!(runs.iter().map(|r| r["basis"].as_u64().unwrap()).collect::<Vec<_>>(), [1, 2, 4]);
    // The best is the lattice, reported at the smallest size that holds it;
    // found again with N = 4, it is a 1-particle packing.
    assert_eq!(v["best"]["basis"], 1, "{}", v["best"]);
    let at4 = &v["sizes"].as_array().unwrap()[2];
    assert_eq!(at4["primitive_basis"], 1, "{at4}");
    // Curved triangle k = 0.1: a 4-particle search alone ended below the
    // double lattice (0.9672248 against 0.9675828).
    let v = run_json(&[
        "tests/inputs/curved_triangle_short.toml",
        "--set",
        "k=0.1",
        "--basis",
        "4",
        "--seeds",
        "1",
        "--out",
        "target/test-out/curved-triangle-N4",
    ]);
    let sizes = phi_by_size(&v);
    assert_eq!(sizes.iter().map(|s| s.0).collect::<Vec<_>>(), [1, 2, 4], "{v}");
    assert!(sizes[2].1 >= sizes[0].1 && sizes[2].1 >= sizes[1].1, "{sizes:?}");
}

#[test]
fn a_search_over_sizes_is_identical_whatever_the_thread_count() {
    let run = |threads: &str| {
        let dir = format!("target/test-out/sizes-T{threads}");
        let out = Command::new(env!("CARGO_BIN_EXE_densest"))
            .args(["run", "tests/inputs/octagon_short.toml", "--basis", "1-3", "--seeds", "2", "--out", &dir])
            .args(["--json"])
            .env("RAYON_NUM_THREADS", threads)
            .current_dir(root())
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let phis: Vec<(u64, u64, f64)> = v["runs"]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| (r["basis"].as_u64().unwrap(), r["seed"].as_u64().unwrap(), r["phi"].as_f64().unwrap()))
            .collect();
        (std::fs::read(root().join(dir).join("best.json")).unwrap(), phis)
    };
    let (one, two) = (run("1"), run("2"));
    assert_eq!(one.1.len(), 6, "{:?}", one.1);
    assert_eq!(one, two, "a search over sizes differs between 1 and 2 threads");
}

#[test]
fn basis_lists_and_ranges_are_checked() {
    for (bad, why) in
        [("0", "at least 1"), ("3-1", "downwards"), ("1,1", "listed twice"), ("x", "not a count")]
    {
        let out = densest(&[
            "run",
            "tests/inputs/octagon_short.toml",
            "--basis",
            bad,
            "--out",
            "target/test-out/bad",
        ]);
        assert_eq!(out.status.code(), Some(2), "{bad}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(why), "{bad}: {err}");
    }
}

#[test]
fn a_run_names_the_structure_of_what_it_found() {
    // The pentagon's double lattice: two particles turned by π, so the
    // packing is centrally symmetric though the pentagon is not.
    let v = run_json(&["runs/pentagon_N2.toml", "--seeds", "1", "--out", "target/test-out/pent-structure"]);
    let s = &v["best"]["structure"];
    assert_eq!(s["primitive_basis"], 2, "{s}");
    assert_eq!(s["centrally_symmetric_basis"], true, "{s}");
    assert_eq!(
        (s["convex"].as_bool(), s["centrally_symmetric_particle"].as_bool()),
        (Some(true), Some(false)),
        "{s}"
    );
    assert_eq!(s["certified"], true, "{s}");
    assert!(s["group"].as_str().unwrap().starts_with('p'), "{s}");
    // The file written holds the same structure, and verify recomputes it.
    let file: serde_json::Value = serde_json::from_slice(
        &std::fs::read(root().join("target/test-out/pent-structure/best.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(&file["structure"], s);
    let out = densest(&["verify", "target/test-out/pent-structure/best.json", "--json"]);
    assert!(out.status.success());
    let verified: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    // (The residual moves with the rounding of positions read back.)
    for key in [
        "primitive_basis",
        "group",
        "centrally_symmetric_basis",
        "contacts_per_particle",
        "rattlers",
        "certified",
    ] {
        assert_eq!(verified["structure"][key], s[key], "{key}: {verified}");
    }
    let out = densest(&["verify", "target/test-out/pent-structure/best.json"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("primitive basis     2") && text.contains("certified jammed    yes"), "{text}");
    // Which gap each contact count used: verify's own, the structure's.
    assert!(text.contains("(boundaries within 1e-9 circumradii)"), "{text}");
    assert!(text.contains("(outlines within 1e-7 circumradii)"), "{text}");
    // The octagon's lattice found with N = 4 is a 1-particle packing.
    let v = run_json(&[
        "tests/inputs/octagon_short.toml",
        "--basis",
        "4",
        "--seeds",
        "1",
        "--out",
        "target/test-out/oct-N4",
    ]);
    let at4 = &v["sizes"].as_array().unwrap()[2];
    assert_eq!((at4["basis"].as_u64(), at4["primitive_basis"].as_u64()), (Some(4), Some(1)), "{at4}");
    let optimum = 4.0 * (3.0 - 2f64.sqrt()) / 7.0;
    assert!((at4["phi"].as_f64().unwrap() - optimum).abs() < 1e-9, "{at4}");
}

#[test]
fn a_packing_file_without_a_structure_still_verifies() {
    // Written before packings carried their structure.
    let path = root().join("runs/bench/octagon_N4_jammed.json");
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&path).unwrap()).unwrap();
    assert!(v.get("structure").is_none());
    let out = densest(&["verify", path.to_str().unwrap(), "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stdout));
    let verified: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(verified["structure_stated"].is_null());
    assert!(verified["structure"]["primitive_basis"].as_u64().is_some(), "{verified}");
}

#[test]
fn an_occupied_output_directory_is_refused_before_the_search() {
    let file = std::env::temp_dir().join(format!("densest-run-occupied-{}", std::process::id()));
    std::fs::write(&file, "").unwrap();
    let run = root().join("runs/pentagon_N2.toml");
    let out = densest(&["run", run.to_str().unwrap(), "--out", file.to_str().unwrap()]);
    std::fs::remove_file(&file).ok();
    let e = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{e}");
    assert!(e.contains("exists and is not a directory"), "{e}");
    // Refused before the search: nothing of a search's table was printed.
    assert!(out.stdout.is_empty(), "{}", String::from_utf8_lossy(&out.stdout));
}

#[test]
fn every_record_passes_verify() {
    let dir = root().join("runs/records");
    let csv = std::fs::read_to_string(dir.join("records.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let file = header.iter().position(|h| *h == "file").expect("a file column");
    let mut checked = 0;
    for line in lines {
        let path = dir.join(line.split(',').nth(file).unwrap());
        let out = densest(&["verify", path.to_str().unwrap()]);
        assert!(out.status.success(), "{}: {}", path.display(), String::from_utf8_lossy(&out.stdout));
        checked += 1;
    }
    // records.csv covers every finished point of the records sweeps.
    let finished = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path().join("workspace"))
        .filter(|ws| ws.is_dir())
        .flat_map(|ws| std::fs::read_dir(ws).unwrap().map(|e| e.unwrap().path().join("result.json")))
        .filter(|r| r.exists())
        .count();
    assert!(
        checked > 0 && checked == finished,
        "{checked} records in records.csv, {finished} finished points"
    );
}

/// A packing file edited from the pentagon record (a two-particle double
/// lattice, every pair of images in contact).
fn edited_pentagon(edit: impl FnOnce(&mut serde_json::Value), name: &str) -> std::path::PathBuf {
    let path = root().join("runs/records/polygons/workspace/sides5_N1-6/best.json");
    let mut v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    edit(&mut v);
    let dir = root().join("target/test-out/edited");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join(name);
    std::fs::write(&file, serde_json::to_string(&v).unwrap()).unwrap();
    file
}

#[test]
fn verify_refuses_edges_that_are_not_the_named_family() {
    let file = edited_pentagon(|v| v["shape"]["params"]["sides"] = 6.into(), "wrong_family.json");
    let out = densest(&["verify", file.to_str().unwrap()]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{stdout}");
    assert!(stdout.contains("MISMATCH: 5 edges, but family regular_polygon has 6"), "{stdout}");
}

#[test]
fn verify_refuses_a_touching_pair_a_million_circumradii_from_the_origin() {
    // The record's two particles touch; in a cell 1e6 across, shifted far
    // out, their coordinates round by ~1e-10 circumradii, far more than the
    // touching tolerance: f64 cannot decide the overlap, and verify says so.
    for (k, shift) in [(4.0e5, 3.0e5), (7.3e5, 1.1e5), (2.9e5, 6.7e5), (9.1e5, 8.3e5)].iter().enumerate() {
        let file = edited_pentagon(
            |v| {
                let l = v["lattice"].clone();
                let a = [l[0][0].as_f64().unwrap(), l[0][1].as_f64().unwrap()];
                let b = [l[1][0].as_f64().unwrap(), l[1][1].as_f64().unwrap()];
                let f = 1e6 / a[0].hypot(a[1]);
                v["lattice"] = serde_json::json!([[a[0] * f, a[1] * f], [b[0] * f, b[1] * f]]);
                for p in v["particles"].as_array_mut().unwrap() {
                    p["x"] = (p["x"].as_f64().unwrap() + shift.0).into();
                    p["y"] = (p["y"].as_f64().unwrap() + shift.1).into();
                }
                let det = (a[0] * b[1] - a[1] * b[0]).abs() * f * f;
                v["phi"] = (2.0 * v["shape"]["area"].as_f64().unwrap() / det).into();
                v.as_object_mut().unwrap().remove("structure");
            },
            &format!("far_out_{k}.json"),
        );
        let out = densest(&["verify", file.to_str().unwrap()]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{stderr}");
        assert!(stderr.contains("so overlap cannot be decided"), "{stderr}");
    }
}

#[test]
fn an_overlapping_start_packing_is_refused_before_the_search() {
    let start = edited_pentagon(
        |v| {
            // The cell and the positions shrunk by 10 %: neighbours overlap.
            for row in v["lattice"].as_array_mut().unwrap() {
                for x in row.as_array_mut().unwrap() {
                    *x = (x.as_f64().unwrap() * 0.9).into();
                }
            }
            for p in v["particles"].as_array_mut().unwrap() {
                p["x"] = (p["x"].as_f64().unwrap() * 0.9).into();
                p["y"] = (p["y"].as_f64().unwrap() * 0.9).into();
            }
            v["phi"] = (v["phi"].as_f64().unwrap() / 0.81).into();
            v.as_object_mut().unwrap().remove("structure");
        },
        "overlapping_start.json",
    );
    let file = start.with_file_name("overlapping_start.toml");
    let shape = root().join("shapes/pentagon.toml");
    std::fs::write(
        &file,
        format!(
            "shape = {:?}\nbasis = 2\n[start]\npacking = \"overlapping_start.json\"\n",
            shape.to_str().unwrap()
        ),
    )
    .unwrap();
    let out =
        densest(&["run", file.to_str().unwrap(), "--seeds", "1", "--out", "target/test-out/overlap-out"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("overlapping_start.json: density"), "{stderr}");
    assert!(stderr.contains("above 1, so the particles overlap"), "{stderr}");
    assert!(!stderr.contains("internal error"), "{stderr}");
}

#[test]
fn start_takes_a_gsd_frame_and_its_particle_count_is_the_basis() {
    let record = root().join("runs/records/polygons/workspace/sides5_N1-6/best.json");
    let dir = root().join("target/test-out/start-flag");
    std::fs::create_dir_all(&dir).unwrap();
    let gsd = dir.join("pentagon.gsd");
    let converted = densest(&["convert", record.to_str().unwrap(), "--gsd", gsd.to_str().unwrap()]);
    assert!(converted.status.success(), "{}", String::from_utf8_lossy(&converted.stderr));
    let out_dir = dir.join("out");
    let shape = root().join("shapes/pentagon.toml");
    let run = densest(&[
        "run",
        shape.to_str().unwrap(),
        "--start",
        gsd.to_str().unwrap(),
        "--seeds",
        "1",
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    assert!(stdout.contains("best: N = 2, seed 1, phi = 0.92131067416"), "{stdout}");
    let best: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.join("best.json")).unwrap()).unwrap();
    assert_eq!(best["settings"]["sizes"], serde_json::json!([2]), "{}", best["settings"]);
    assert_eq!(best["settings"]["seeds"], 1);
    assert!(best["settings"]["schedule"]["main"]["max_cycles"].as_u64().is_some());
    let both = densest(&["run", shape.to_str().unwrap(), "--start", gsd.to_str().unwrap(), "--basis", "1-2"]);
    assert_eq!(both.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&both.stderr).contains("--start fixes the basis size"));
}
