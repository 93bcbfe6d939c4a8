//! Every file in `tests/inputs/bad/` must be refused with a non-zero exit,
//! no panic, and one message naming the file and the problem. Shape, run,
//! sweep and billiards files state the message they must produce on their
//! first line (`# expect: ...`), packing files in an `"expect"` key (kept
//! as an unknown key) when they parse at all. Start packings of `run` and
//! GSD start frames, which are made from the records, are written by the
//! tests below.

use crate::fuzz_cli::Frame;
use crate::util::{densest, root};
use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use std::process::Output;
use std::time::{Duration, Instant};

fn expected(text: &str) -> &str {
    text.lines().next().and_then(|l| l.strip_prefix("# expect: ")).expect("first line states `# expect: ...`")
}

#[test]
fn bad_files_give_named_errors() {
    let dir = root().join("tests/inputs/bad");
    let mut checked = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let rel = path.strip_prefix(root()).unwrap().to_str().unwrap().to_string();
        let name = path.file_name().unwrap().to_str().unwrap().to_string();
        let (args, want): (Vec<&str>, String) = if name.ends_with(".json") {
            let text = std::fs::read_to_string(&path).unwrap();
            let stated = serde_json::from_str::<Value>(&text)
                .ok()
                .and_then(|v| v["expect"].as_str().map(String::from));
            (vec!["verify", &rel], stated.unwrap_or_else(|| rel.clone()))
        } else {
            let text = std::fs::read_to_string(&path).unwrap();
            let want = expected(&text).to_string();
            if name.ends_with(".run.toml") {
                (vec!["run", &rel, "--seeds", "1", "--out", "target/bad-run-out"], want)
            } else if name.ends_with(".sweep.toml") {
                (vec!["sweep", &rel, "--out", "target/bad-sweep-out"], want)
            } else if name.ends_with(".billiards.toml") {
                (vec!["billiards", &rel], want)
            } else {
                (vec!["shape", &rel], want)
            }
        };
        let out = densest(&args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{name}: accepted");
        assert_eq!(out.status.code(), Some(2), "{name}: exit code {:?}, stderr {stderr}", out.status.code());
        assert!(!stderr.contains("panicked"), "{name}: panicked: {stderr}");
        assert!(stderr.contains(&rel), "{name}: message does not name the file: {stderr}");
        assert!(stderr.contains(&want), "{name}: expected {want:?} in {stderr}");
        assert_eq!(stderr.matches("densest: error:").count(), 1, "{name}: not one message: {stderr}");
        assert!(stderr.starts_with("densest: error:"), "{name}: {stderr}");
        checked += 1;
    }
    assert!(checked >= 20, "only {checked} bad files");
}

#[test]
fn bad_command_line_values_are_refused() {
    let out = densest(&["shape", "shapes/moon.toml", "--set", "k=abc"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("is not a number"));
    let out = densest(&["shape", "shapes/moon.toml", "--set", "q=0.1"]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("unknown parameter"));
    let out = densest(&["shape", "shapes/no_such_file.toml"]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("shapes/no_such_file.toml: cannot read"));
    let out = densest(&["run", "shapes/pentagon.toml", "--basis", "0"]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("basis must be at least 1"));
    // Sizes that would exhaust memory or never end are refused at once.
    let out = densest(&["run", "shapes/pentagon.toml", "--basis", "1000000000000"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("more than the limit of 10000"));
    let out = densest(&["run", "shapes/pentagon.toml", "--seeds", "1000000000000"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("seeds = 1000000000000: at most 10000"));
}

/// The pentagon record (N = 2) as JSON.
fn pentagon_record() -> Value {
    let path = root().join("runs/records/polygons/workspace/sides5_N1-6/best.json");
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// A directory of its own under target/ for a test's files.
pub(crate) fn test_dir(name: &str) -> PathBuf {
    let dir = root().join("target/test-out/bad-inputs").join(name);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Writes `v` as a packing file.
fn write_json(dir: &Path, name: &str, v: &Value) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, serde_json::to_string(v).unwrap()).unwrap();
    path
}

/// A run file of the pentagon with a short schedule (a search that runs
/// finishes in about a second).
pub(crate) fn short_pentagon_run(dir: &Path) -> PathBuf {
    let path = dir.join("pentagon_short.toml");
    let shape = root().join("shapes/pentagon.toml");
    std::fs::write(
        &path,
        format!(
            "shape = {:?}\nseeds = 1\nquenches = 1\npolish = false\n[main]\nmax_cycles = 10\n\
             [fine_tune]\nenabled = false\n",
            shape.to_str().unwrap()
        ),
    )
    .unwrap();
    path
}

/// `densest run RUN --start START [extra]` into a fresh output directory.
pub(crate) fn run_from(run: &Path, start: &Path, extra: &[&str]) -> Output {
    let out = run.with_file_name(format!("out-{}", start.file_stem().unwrap().to_str().unwrap()));
    let mut args = vec![
        "run",
        run.to_str().unwrap(),
        "--start",
        start.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    densest(&args)
}

/// Asserts a refusal: exit 2, one message naming `file` and saying `want`.
fn assert_refused(out: &Output, file: &Path, want: &str) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(stderr.contains(file.to_str().unwrap()), "does not name {}: {stderr}", file.display());
    assert!(stderr.contains(want), "expected {want:?} in {stderr}");
    assert_eq!(stderr.matches("densest: error:").count(), 1, "{stderr}");
}

#[test]
fn verify_decides_overlap_relative_to_the_particle_size() {
    // Two pentagons 0.5 apart (circumradius 1) in a cell 1e30 across: the
    // tolerance used to grow with the cell, and the pair passed.
    let dir = test_dir("huge-cell");
    let mut v = pentagon_record();
    v["lattice"] = json!([[1e30, 0.0], [0.0, 1e30]]);
    v["particles"] = json!([{"x": 0.0, "y": 0.0, "theta": 0.0}, {"x": 0.5, "y": 0.0, "theta": 0.0}]);
    v["phi"] = json!(2.0 * v["shape"]["area"].as_f64().unwrap() / 1e60);
    v.as_object_mut().unwrap().remove("structure");
    let file = write_json(&dir, "apart_0.5_in_1e30.json", &v);
    let out = densest(&["verify", file.to_str().unwrap()]);
    assert_refused(&out, &file, "so overlap cannot be decided");
    // The same pair in a cell the size of the record's is an overlap.
    v["lattice"] = pentagon_record()["lattice"].clone();
    let file = write_json(&dir, "apart_0.5.json", &v);
    let out = densest(&["verify", file.to_str().unwrap()]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{stdout}");
    assert!(stdout.contains("FAILED"), "{stdout}");
}

#[test]
fn verify_allows_no_more_penetration_than_the_contact_tolerance() {
    // The record's contacts sit near the search's own tolerance (5e-13 of
    // the circumradius); the cell shrunk by 1e-12/1.8 (1.8: about the
    // distance between touching centroids) pushes them to about 1.5e-12:
    // within the 2e-12 that verify used to allow, beyond the documented
    // 1e-12 that `overlap` and `run` use.
    let dir = test_dir("penetration");
    let v = pentagon_record();
    let out = densest(&["verify", write_json(&dir, "record.json", &v).to_str().unwrap(), "--json"]);
    let base: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(base["overlapping_pairs"], 0);
    let contacts = base["contacts"].as_u64().unwrap();
    assert!(contacts > 0);
    // Shrink the cell uniformly about the first particle: every contact
    // closes by about the same depth.
    let mut shrunk = v.clone();
    let s = 1.0 - 1e-12 / 1.8;
    for row in shrunk["lattice"].as_array_mut().unwrap() {
        for x in row.as_array_mut().unwrap() {
            *x = json!(x.as_f64().unwrap() * s);
        }
    }
    for p in shrunk["particles"].as_array_mut().unwrap() {
        p["x"] = json!(p["x"].as_f64().unwrap() * s);
        p["y"] = json!(p["y"].as_f64().unwrap() * s);
    }
    shrunk["phi"] = json!(v["phi"].as_f64().unwrap() / (s * s));
    shrunk.as_object_mut().unwrap().remove("structure");
    let file = write_json(&dir, "pushed_1e-12.json", &shrunk);
    let out = densest(&["verify", file.to_str().unwrap(), "--json"]);
    let found: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(out.status.code(), Some(1), "{found}");
    assert!(found["overlapping_pairs"].as_u64().unwrap() > 0, "{found}");
}

/// The record repeated `a × b` times (an exact supercell, computed in f64).
fn supercell(v: &Value, a: usize, b: usize) -> Value {
    let l: Vec<[f64; 2]> = v["lattice"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| [r[0].as_f64().unwrap(), r[1].as_f64().unwrap()])
        .collect();
    let mut particles = Vec::new();
    for i in 0..a {
        for j in 0..b {
            for p in v["particles"].as_array().unwrap() {
                let (x, y) = (p["x"].as_f64().unwrap(), p["y"].as_f64().unwrap());
                let (fi, fj) = (i as f64, j as f64);
                particles.push(json!({"x": x + fi * l[0][0] + fj * l[1][0], "y": y + fi * l[0][1] + fj * l[1][1], "theta": p["theta"]}));
            }
        }
    }
    let mut out = v.clone();
    out["lattice"] =
        json!([[a as f64 * l[0][0], a as f64 * l[0][1]], [b as f64 * l[1][0], b as f64 * l[1][1]]]);
    out["basis"] = json!(particles.len());
    out["particles"] = json!(particles);
    out.as_object_mut().unwrap().remove("structure");
    out
}

#[test]
fn verify_takes_time_linear_in_the_particles() {
    // 20,000 particles: > 60 s before (every pair of particles, and the
    // structure's symmetry search and linear program).
    let dir = test_dir("supercell");
    let file = write_json(&dir, "pentagon_20000.json", &supercell(&pentagon_record(), 100, 100));
    let t0 = Instant::now();
    let out = densest(&["verify", file.to_str().unwrap()]);
    let took = t0.elapsed();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{stdout}{}", String::from_utf8_lossy(&out.stderr));
    assert!(stdout.contains("overlapping pairs   0"), "{stdout}");
    // Three contacts per particle, each pair once.
    assert!(stdout.contains("contacts            60000 "), "{stdout}");
    assert!(stdout.contains("structure           not computed"), "{stdout}");
    assert!(took < Duration::from_secs(10), "{took:?}");
}

#[test]
fn a_density_above_one_is_refused_before_any_pair_is_tested() {
    let dir = test_dir("one-point");
    let mut v = pentagon_record();
    v["particles"] = json!(vec![json!({"x": 0.1, "y": 0.2, "theta": 0.3}); 20_000]);
    v["basis"] = json!(20_000);
    let file = write_json(&dir, "all_at_one_point.json", &v);
    let t0 = Instant::now();
    let out = densest(&["verify", file.to_str().unwrap()]);
    assert!(t0.elapsed() < Duration::from_secs(5), "{:?}", t0.elapsed());
    assert_refused(&out, &file, "above 1, so the particles overlap");
    let run = short_pentagon_run(&dir);
    let t0 = Instant::now();
    assert_refused(&run_from(&run, &file, &[]), &file, "above 1, so the particles overlap");
    assert!(t0.elapsed() < Duration::from_secs(5), "{:?}", t0.elapsed());
}

#[test]
fn verify_names_the_parameter_that_is_not_a_whole_number() {
    // Was "TOML parse error at line 2, column 9".
    let dir = test_dir("sides");
    let mut v = pentagon_record();
    v["shape"]["params"]["sides"] = json!(5.5);
    let out = densest(&["verify", write_json(&dir, "sides_5.5.json", &v).to_str().unwrap()]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{stdout}");
    assert!(stdout.contains("shape.params.sides = 5.5: not a whole number"), "{stdout}");
    assert!(!stdout.contains("TOML"), "{stdout}");
}

#[test]
fn verify_says_when_every_pair_overlaps() {
    // Squares of side 2, 1.5 apart along x: the only pairs within reach
    // are a particle and its images ±x, and they overlap.
    let square = densest(&["shape", "shapes/fat_cross.toml", "--set", "w=1", "--json"]);
    let shape: Value = serde_json::from_slice(&square.stdout).unwrap();
    let dir = test_dir("all-overlap");
    let v = json!({"phi": 4.0 / 15.0, "basis": 1, "lattice": [[1.5, 0.0], [0.0, 10.0]],
        "particles": [{"x": 0.0, "y": 0.0, "theta": 0.0}],
        "shape": {"family": "custom", "params": {}, "area": 4.0, "edges": shape["edges"]}});
    let out = densest(&["verify", write_json(&dir, "squares.json", &v).to_str().unwrap()]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{stdout}{}", String::from_utf8_lossy(&out.stderr));
    assert!(stdout.contains("overlapping pairs   1"), "{stdout}");
    assert!(stdout.contains("none (every pair within reach overlaps)"), "{stdout}");
}

#[test]
fn a_start_of_another_shape_is_refused() {
    // A hexagon packing used to start a pentagon run without a word.
    let dir = test_dir("other-shape");
    let hexagon = root().join("runs/records/polygons/workspace/sides6_N1-6/best.json");
    let run = short_pentagon_run(&dir);
    let out = run_from(&run, &hexagon, &[]);
    assert_refused(
        &out,
        &hexagon,
        "the start packing is of family regular_polygon (sides = 6), the run packs family",
    );
}

#[test]
fn an_overlapping_start_names_the_pair() {
    let dir = test_dir("overlapping-start");
    let mut v = pentagon_record();
    let first = v["particles"][0].clone();
    v["particles"][1]["x"] = json!(first["x"].as_f64().unwrap() + 0.3);
    v["particles"][1]["y"] = first["y"].clone();
    let file = write_json(&dir, "pentagons_0.3_apart.json", &v);
    let out = run_from(&short_pentagon_run(&dir), &file, &[]);
    assert_refused(&out, &file, "particles of the start packing overlap (pentagon): particles 0 and 1");
}

#[test]
fn start_with_basis_repeats_the_start_as_a_supercell() {
    // `--basis 4` with a start of 2 used to give "--basis gives 2 sizes ([1, 2, 4])".
    let dir = test_dir("start-basis");
    let record = root().join("runs/records/polygons/workspace/sides5_N1-6/best.json");
    let run = short_pentagon_run(&dir);
    let out = run_from(&run, &record, &["--basis", "4", "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let json: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(json["best"]["basis"], 4);
    assert_eq!(json["best"]["settings"]["sizes"], json!([4]));
    // From the jammed record the search keeps its density.
    let phi = pentagon_record()["phi"].as_f64().unwrap();
    assert!((json["best"]["phi"].as_f64().unwrap() - phi).abs() < 1e-9, "{}", json["best"]["phi"]);
    assert_refused(&run_from(&run, &record, &["--basis", "3"]), &record, "basis is 3, not a multiple of it");
    let out = run_from(&run, &record, &["--basis", "2-4"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("--start fixes the basis size: --basis takes one size")
    );
}

#[test]
fn gsd_start_frames_with_bad_values_are_refused_by_field() {
    // A NaN position used to search and then panic in `primitive_lattice`;
    // a zero quaternion said "particles overlap"; an empty frame "chunk
    // particles/N not found".
    let dir = test_dir("gsd-start");
    let run = short_pentagon_run(&dir);
    let good = dir.join("good.gsd");
    Frame::record(&dir).write(&good);
    let out = run_from(&run, &good, &[]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    type Edit = fn(&mut Frame);
    let cases: [(&str, Edit, &str); 9] = [
        ("nan_position", |f| f.position[1][0] = f32::NAN, "particles/position[1] = [NaN"),
        ("inf_position", |f| f.position[0][1] = f32::INFINITY, "inf is not a finite number"),
        ("inf_box", |f| f.box_[1] = f32::INFINITY, "configuration/box: Ly = inf: not a finite number"),
        ("nan_box", |f| f.box_[3] = f32::NAN, "configuration/box: xy = NaN: not a finite number"),
        (
            "zero_quaternion",
            |f| f.orientation[0] = [0.0; 4],
            "particles/orientation[0] = [0.0, 0.0, 0.0, 0.0]: no turn about z",
        ),
        ("nan_quaternion", |f| f.orientation[1][2] = f32::NAN, "particles/orientation[1] = ["),
        (
            "empty_frame",
            |f| {
                f.n = None;
                f.position.clear();
            },
            "the frame holds no particle (particles/N is 0 or absent)",
        ),
        (
            "zero_particles",
            |f| {
                f.n = Some(0);
                f.position.clear();
            },
            "the frame holds no particle",
        ),
        (
            "two_types",
            |f| f.typeid = Some(vec![0, 1]),
            "particles/typeid[1] = 1: more than one particle type",
        ),
    ];
    for (name, edit, want) in cases {
        let mut frame = Frame::record(&dir);
        edit(&mut frame);
        let path = dir.join(format!("{name}.gsd"));
        frame.write(&path);
        let t0 = Instant::now();
        let out = run_from(&run, &path, &[]);
        assert_refused(&out, &path, want);
        assert!(t0.elapsed() < Duration::from_secs(5), "{name}: {:?}", t0.elapsed());
    }
}
