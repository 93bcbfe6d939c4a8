//! `densest sweep`: resuming after `kill -9`, the row workspace and its
//! collection, refusing to mix two sweeps in one directory or to reuse a
//! point set up with other settings, the lock on a directory in use.

use crate::util::{densest, root};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant, SystemTime};

const SWEEP: &str = "runs/sweep_ci_fat_cross.toml";
const POINTS: [&str; 4] = ["w0.2_N1", "w0.3_N1", "w0.4_N1", "w0.5_N1"];

/// A new, empty directory of this test process (test runs may overlap).
fn fresh_dir(name: &str) -> PathBuf {
    let dir = root().join("target/test-sweeps").join(std::process::id().to_string()).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn finished(dir: &Path) -> usize {
    POINTS.iter().filter(|p| dir.join("workspace").join(p).join("result.json").exists()).count()
}

fn modified(path: &Path) -> SystemTime {
    std::fs::metadata(path).and_then(|m| m.modified()).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The CSV without its last two columns (wall and CPU seconds differ
/// between runs), each checked to hold seconds.
fn csv_without_seconds(path: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let header: Vec<&str> = text.lines().next().expect("a header").split(',').collect();
    assert_eq!(header[header.len() - 2..], ["seconds", "cpu_seconds"]);
    text.lines()
        .enumerate()
        .map(|(i, l)| {
            let mut fields: Vec<&str> = l.split(',').collect();
            assert_eq!(fields.len(), header.len(), "{l}");
            let cpu = fields.pop().expect("a cpu_seconds column");
            let wall = fields.pop().expect("a seconds column");
            if i > 0 {
                assert!(
                    wall.parse::<f64>().is_ok() && cpu.parse::<f64>().is_ok(),
                    "seconds {wall:?}, {cpu:?}"
                );
            }
            fields.join(",")
        })
        .collect()
}

#[test]
fn a_sweep_killed_after_its_first_point_resumes_without_redoing_it() {
    let dir = fresh_dir("killed");
    let out = dir.to_str().unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_densest"))
        .args(["sweep", SWEEP, "--out", out])
        .current_dir(root())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("start densest sweep");
    let t0 = Instant::now();
    while finished(&dir) == 0 {
        assert!(t0.elapsed() < Duration::from_secs(300), "no point finished in 300 s");
        assert!(child.try_wait().unwrap().is_none(), "the sweep ended before its first point was seen");
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().expect("SIGKILL"); // Child::kill sends SIGKILL on Unix.
    child.wait().unwrap();
    let done_at_kill = finished(&dir);
    assert!(done_at_kill < POINTS.len(), "all points finished before the kill: the test proves nothing");
    let first = dir.join("workspace").join(POINTS[0]);
    let kept: Vec<(PathBuf, SystemTime, Vec<u8>)> = ["best.json", "result.json"]
        .iter()
        .map(|f| {
            let p = first.join(f);
            (p.clone(), modified(&p), std::fs::read(&p).unwrap())
        })
        .collect();

    let rerun = densest(&["sweep", SWEEP, "--out", out]);
    let stdout = String::from_utf8_lossy(&rerun.stdout);
    assert!(rerun.status.success(), "rerun failed: {}", String::from_utf8_lossy(&rerun.stderr));
    assert!(stdout.contains(&format!("{}: finished earlier, skipped", POINTS[0])), "{stdout}");
    for (p, when, bytes) in kept {
        assert_eq!(modified(&p), when, "{} was rewritten", p.display());
        assert_eq!(std::fs::read(&p).unwrap(), bytes, "{} changed", p.display());
    }
    let rows = csv_without_seconds(&dir.join("sweep.csv"));
    assert_eq!(rows.len(), 1 + POINTS.len(), "{rows:?}");
    assert!(
        rows[0].starts_with(
            "family,param,value,phi,basis,primitive_basis,group,published_phi,published_source,file,"
        ),
        "{}",
        rows[0]
    );
    assert!(rows[0].ends_with(",phi_N1"), "{}", rows[0]);
    assert!(rows[1].starts_with("fat_cross,w,0.2,"), "{}", rows[1]);
    for f in ["sweep.svg", "sweep.png", "contact_sheet.svg", "contact_sheet.png"] {
        assert!(dir.join(f).exists(), "{f} missing");
    }
    // Every point's packing passes an independent re-check.
    for p in POINTS {
        let best = dir.join("workspace").join(p).join("best.json");
        let v = densest(&["verify", best.to_str().unwrap()]);
        assert!(v.status.success(), "{p}: {}", String::from_utf8_lossy(&v.stdout));
    }
}

#[test]
fn a_row_workspace_run_point_by_point_collects_to_the_local_result() {
    let local = fresh_dir("local");
    let ws = fresh_dir("workspace");
    let run = densest(&["sweep", SWEEP, "--out", local.to_str().unwrap()]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let made = densest(&["sweep", SWEEP, "--workspace", ws.to_str().unwrap()]);
    assert!(made.status.success(), "{}", String::from_utf8_lossy(&made.stderr));
    let workflow = std::fs::read_to_string(ws.join("workflow.toml")).unwrap();
    assert!(workflow.contains("sweep --point {workspace_path}/{directory}"), "{workflow}");
    assert!(workflow.contains(r#"products = ["best.json", "result.json"]"#), "{workflow}");
    assert_eq!(finished(&ws), 0, "--workspace must not run anything");
    // What row's action does for each directory, from the project root.
    for p in POINTS {
        let value = std::fs::read_to_string(ws.join("workspace").join(p).join("value.json")).unwrap();
        assert!(value.contains("\"seeds\": 2"), "{value}");
        let out = Command::new(env!("CARGO_BIN_EXE_densest"))
            .args(["sweep", "--point", &format!("workspace/{p}")])
            .current_dir(&ws)
            .output()
            .unwrap();
        assert!(out.status.success(), "{p}: {}", String::from_utf8_lossy(&out.stderr));
    }
    let collected = densest(&["sweep", "--collect", ws.to_str().unwrap()]);
    assert!(collected.status.success(), "{}", String::from_utf8_lossy(&collected.stderr));
    assert_eq!(csv_without_seconds(&ws.join("sweep.csv")), csv_without_seconds(&local.join("sweep.csv")));
}

#[test]
fn a_directory_holding_another_sweep_is_refused() {
    let dir = fresh_dir("mixed");
    let out = dir.to_str().unwrap();
    let first = densest(&[
        "sweep",
        "shapes/fat_cross.toml",
        "--param",
        "w=0.3",
        "--basis",
        "1",
        "--seeds",
        "1",
        "--out",
        out,
    ]);
    assert!(first.status.success(), "{}", String::from_utf8_lossy(&first.stderr));
    let other = densest(&[
        "sweep",
        "shapes/moon.toml",
        "--param",
        "k=0.5",
        "--basis",
        "1",
        "--seeds",
        "1",
        "--out",
        out,
    ]);
    let err = String::from_utf8_lossy(&other.stderr);
    assert_eq!(other.status.code(), Some(2), "{err}");
    assert!(err.contains("holds a different sweep"), "{err}");
    let more_seeds = densest(&[
        "sweep",
        "shapes/fat_cross.toml",
        "--param",
        "w=0.3",
        "--basis",
        "1",
        "--seeds",
        "2",
        "--out",
        out,
    ]);
    let err = String::from_utf8_lossy(&more_seeds.stderr);
    assert_eq!(more_seeds.status.code(), Some(2), "{err}");
    assert!(err.contains("w0.3_N1/value.json: seeds: 1 → 2"), "{err}");
    assert!(err.contains("--recompute"), "{err}");
}

/// The value of `key` in the one data row of a sweep's CSV.
fn csv_value(dir: &Path, key: &str) -> String {
    let text = std::fs::read_to_string(dir.join("sweep.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let row: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert!(lines.next().is_none(), "{text}");
    row[header.iter().position(|h| *h == key).unwrap()].to_string()
}

/// The issue's reproduction: a point swept with a one-cycle schedule is not
/// reused by a sweep of the full schedule into the same directory; it is
/// refused with what differs, and recomputed with `--recompute`.
#[test]
fn a_point_set_up_with_another_schedule_is_refused_then_recomputed() {
    let dir = fresh_dir("schedule");
    let out = dir.to_str().unwrap();
    let quick =
        densest(&["sweep", "tests/inputs/fat_cross_one_cycle.run.toml", "--param", "w=0.3", "--out", out]);
    assert!(quick.status.success(), "{}", String::from_utf8_lossy(&quick.stderr));
    let quick_phi: f64 = csv_value(&dir, "phi").parse().unwrap();
    let value = std::fs::read_to_string(dir.join("workspace/w0.3_N1/value.json")).unwrap();
    for key in ["\"version\"", "\"schedule\"", "\"max_cycles\": 1,", "\"edges\"", "\"start_density\""] {
        assert!(value.contains(key), "value.json lacks {key}: {value}");
    }
    let full =
        ["sweep", "shapes/fat_cross.toml", "--param", "w=0.3", "--basis", "1", "--seeds", "1", "--out", out];
    let refused = densest(&full);
    let err = String::from_utf8_lossy(&refused.stderr);
    assert_eq!(refused.status.code(), Some(2), "{err}");
    assert!(err.contains("w0.3_N1/value.json: schedule.fine_tune: null"), "{err}");
    assert!(err.contains("schedule.main.max_cycles: 1 → 20000"), "{err}");
    assert!(err.contains("--recompute"), "{err}");
    assert_eq!(csv_value(&dir, "phi").parse::<f64>().unwrap(), quick_phi, "a refused sweep changed the CSV");
    let recomputed = densest(&[&full[..], &["--recompute"]].concat());
    let stdout = String::from_utf8_lossy(&recomputed.stdout);
    assert!(recomputed.status.success(), "{}", String::from_utf8_lossy(&recomputed.stderr));
    assert!(stdout.contains("w0.3_N1: set up with other settings"), "{stdout}");
    assert!(!stdout.contains("skipped"), "{stdout}");
    let phi: f64 = csv_value(&dir, "phi").parse().unwrap();
    assert!(phi > quick_phi + 0.1, "φ {phi} after the full schedule, {quick_phi} after one cycle");
    assert!(!dir.join("inputs/run.toml").exists(), "the one-cycle run file is still among the inputs");
    let info = std::fs::read_to_string(dir.join("sweep.json")).unwrap();
    assert!(info.contains("shapes/fat_cross.toml"), "{info}");
    // A run point checks its value file against the inputs it would run.
    let again = densest(&full);
    assert!(again.status.success(), "{}", String::from_utf8_lossy(&again.stderr));
    assert!(String::from_utf8_lossy(&again.stdout).contains("finished earlier, skipped"));
}

#[test]
fn a_sweep_into_a_directory_in_use_stops_with_a_message() {
    let dir = fresh_dir("locked");
    std::fs::create_dir_all(&dir).unwrap();
    let lock = std::fs::File::create(dir.join(".densest.lock")).unwrap();
    lock.try_lock().expect("the test takes the lock");
    let out = densest(&[
        "sweep",
        "shapes/fat_cross.toml",
        "--param",
        "w=0.3",
        "--seeds",
        "1",
        "--out",
        dir.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("another `densest sweep` is running in this sweep directory"), "{err}");
    assert!(!dir.join("workspace").exists(), "a refused sweep wrote its points");
    let collect = densest(&["sweep", "--collect", dir.to_str().unwrap()]);
    assert_eq!(collect.status.code(), Some(2), "{}", String::from_utf8_lossy(&collect.stderr));
    drop(lock);
}

#[test]
fn an_output_that_cannot_be_written_is_refused_before_the_search() {
    let dir = fresh_dir("occupied");
    std::fs::create_dir_all(dir.parent().unwrap()).unwrap();
    std::fs::write(&dir, "a file where the sweep directory should be").unwrap();
    let t0 = Instant::now();
    let out = densest(&["sweep", SWEEP, "--out", dir.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("exists and is not a directory"), "{err}");
    assert!(t0.elapsed() < Duration::from_secs(10), "refused only after {:?}", t0.elapsed());
}
