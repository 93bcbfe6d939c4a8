//! The binary on its own: signals, a closed stdout, and an installed copy
//! that has no source tree to read from.

use crate::util::{densest, root};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Duration;

/// A fresh directory under the system's temporary directory (outside the
/// source tree), deleted when dropped.
fn fresh_temp(name: &str) -> tempfile::TempDir {
    tempfile::Builder::new().prefix(&format!("densest-{name}-")).tempdir().unwrap()
}

/// Starts a long `densest` command, sends it `signal` after `after`
/// (counted from when `ready` exists, if given: a path the command creates
/// once it is under way, so a loaded machine's slow start cannot make the
/// signal come first), and returns its exit code.
fn stop_with(signal: &str, args: &[&str], ready: Option<&Path>, after: Duration) -> Option<i32> {
    let mut child = Command::new(env!("CARGO_BIN_EXE_densest"))
        .args(args)
        .current_dir(root())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    if let Some(ready) = ready {
        let waiting = std::time::Instant::now();
        while !ready.exists() {
            assert!(waiting.elapsed() < Duration::from_secs(120), "{} never appeared", ready.display());
            std::thread::sleep(Duration::from_millis(20));
        }
    }
    std::thread::sleep(after);
    let sent = Command::new("kill").args([signal, &child.id().to_string()]).status().unwrap();
    assert!(sent.success());
    child.wait().unwrap().code()
}

#[test]
fn sigterm_stops_a_run_and_still_writes_the_best_packing() {
    let tmp = fresh_temp("sigterm");
    let dir = tmp.path();
    let out = dir.join("out");
    let args = ["run", "runs/crescent_k-0.5_N2.toml", "--out", out.to_str().unwrap()];
    assert_eq!(stop_with("-TERM", &args, None, Duration::from_secs(2)), Some(143), "SIGTERM exits with 143");
    let best = out.join("best.json");
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&best).unwrap()).unwrap();
    assert_eq!(v["interrupted"], true);
    let verified = densest(&["verify", best.to_str().unwrap()]);
    assert!(verified.status.success(), "{}", String::from_utf8_lossy(&verified.stdout));
}

#[test]
fn sigterm_stops_billiards_and_reports_the_state_so_far() {
    let tmp = fresh_temp("billiards-sigterm");
    let dir = tmp.path();
    let out = dir.join("out");
    let args = [
        "billiards",
        "--container",
        "torus",
        "--n",
        "2000",
        "--rate",
        "0.001",
        "--seeds",
        "1",
        "--out",
        out.to_str().unwrap(),
    ];
    assert_eq!(stop_with("-TERM", &args, None, Duration::from_secs(2)), Some(143));
    let v: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("best.json")).unwrap()).unwrap();
    assert_eq!(v["interrupted"], true);
    assert_eq!(v["best"]["stop"], "observer");
    assert_eq!(v["best"]["disks"].as_array().unwrap().len(), 2000);
}

/// `densest run ... | head -1`: the reader closes the pipe early; the
/// process ends as killed by SIGPIPE, with no panic message.
#[test]
fn a_closed_stdout_ends_quietly() {
    let tmp = fresh_temp("pipe");
    let dir = tmp.path();
    let out = dir.join("out");
    let mut child = Command::new(env!("CARGO_BIN_EXE_densest"))
        .args(["run", "shapes/pentagon.toml", "--seeds", "1", "--out", out.to_str().unwrap()])
        .current_dir(root())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Close the read end before anything is written.
    drop(child.stdout.take());
    let output = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    use std::os::unix::process::ExitStatusExt;
    assert_eq!(output.status.signal(), Some(13), "killed by SIGPIPE: {:?} {stderr}", output.status);
}

/// A copy of the binary outside the tree, run from another directory,
/// checks itself with its built-in cases and runs a shape file given there.
#[test]
fn an_installed_binary_needs_no_source_tree() {
    let tmp = fresh_temp("installed");
    let dir = tmp.path();
    let bin = dir.join("bin/densest");
    std::fs::create_dir_all(bin.parent().unwrap()).unwrap();
    std::fs::copy(env!("CARGO_BIN_EXE_densest"), &bin).unwrap();
    let work = dir.join("work");
    std::fs::create_dir_all(&work).unwrap();
    std::fs::copy(root().join("shapes/octagon.toml"), work.join("octagon.toml")).unwrap();
    let run = |args: &[&str]| {
        Command::new(&bin).args(args).current_dir(&work).env_remove("DENSEST_SEED_TABLES").output().unwrap()
    };
    let check = run(&["check", "--quick"]);
    let text = String::from_utf8_lossy(&check.stdout);
    assert!(check.status.success(), "{text}{}", String::from_utf8_lossy(&check.stderr));
    assert!(text.contains("octagon-N1") && text.matches(" ok").count() >= 4, "{text}");
    let out = run(&["run", "octagon.toml", "--seeds", "1", "--json", "--out", "out"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    // The reference comes from the built-in seed tables.
    assert_eq!(v["reference"]["id"], "ajt-octagon");
    assert!(Path::new(&work.join("out/best.json")).exists());
}

#[test]
fn data_files_can_be_replaced_at_run_time() {
    let tmp = fresh_temp("data");
    let dir = tmp.path();
    let cases = dir.join("cases.toml");
    std::fs::write(
        &cases,
        "[[case]]\nname = \"mine\"\nrun = \"(built-in)/runs/octagon_N1.toml\"\nreference = \"ajt-octagon\"\nseeds = 1\ntolerance = 1.0\n",
    )
    .unwrap();
    let out = densest(&["check", "--cases", cases.to_str().unwrap(), "mine"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let out = Command::new(env!("CARGO_BIN_EXE_densest"))
        .args(["check", "mine"])
        .env("DENSEST_CHECK_CASES", &cases)
        .current_dir(root())
        .output()
        .unwrap();
    assert!(
        String::from_utf8_lossy(&out.stdout).contains("mine"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let tables = dir.join("tables.toml");
    std::fs::write(&tables, "[[entry]]\nid = \"other\"\nphi = 0.5\n").unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_densest"))
        .args(["check", "octagon-N1"])
        .env("DENSEST_SEED_TABLES", &tables)
        .current_dir(root())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("\"ajt-octagon\" is not in") && stderr.contains("tables.toml"), "{stderr}");
}

/// `densest check --cases FILE NAME...` run from `cwd`: exit code, stdout, stderr.
fn check_cases(cwd: &Path, cases: &Path, names: &[&str]) -> (Option<i32>, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_densest"))
        .args(["check", "--cases", cases.to_str().unwrap()])
        .args(names)
        .current_dir(cwd)
        .output()
        .unwrap();
    let text = |b: &[u8]| String::from_utf8_lossy(b).into_owned();
    (out.status.code(), text(&out.stdout), text(&out.stderr))
}

#[test]
fn a_case_file_that_would_check_nothing_or_wrongly_is_refused() {
    let tmp = fresh_temp("bad-cases");
    let dir = tmp.path();
    let case = |extra: &str| {
        format!(
            "[[case]]\nname = \"bad\"\nrun = \"x.toml\"\nreference = \"ajt-octagon\"\nseeds = 1\n{extra}\n"
        )
    };
    let bad = [
        ("empty.toml", String::new(), "no cases"),
        ("comments.toml", "# only a comment\n".to_string(), "no cases"),
        ("negative.toml", case("tolerance = -1.0"), "case bad: tolerance = -1: must be a finite number >= 0"),
        ("nan.toml", case("tolerance = nan"), "case bad: tolerance = NaN: must be a finite number >= 0"),
        ("infinite.toml", case("tolerance = inf"), "case bad: tolerance = inf: must be a finite number >= 0"),
        (
            "both.toml",
            case("tolerance = 0.0\nbilliards = { container = \"square\", n = 2 }"),
            "case bad: gives both `run` and `billiards`",
        ),
        ("no-seeds.toml", case("tolerance = 0.0").replace("seeds = 1", "seeds = 0"), "case bad: seeds = 0"),
        ("not-toml.toml", "[[case]\n".to_string(), "not-toml.toml: TOML parse error"),
    ];
    for (file, text, message) in bad {
        let path = dir.join(file);
        std::fs::write(&path, text).unwrap();
        let (code, stdout, stderr) = check_cases(dir, &path, &[]);
        assert_eq!(code, Some(2), "{file}: {stdout}{stderr}");
        assert!(stderr.contains(&path.display().to_string()) && stderr.contains(message), "{file}: {stderr}");
        assert!(!stdout.contains("case "), "{file}: nothing runs: {stdout}");
    }
}

#[test]
fn case_paths_resolve_against_the_case_file_not_the_working_directory() {
    let tmp = fresh_temp("case-paths");
    let dir = tmp.path();
    let cases_dir = dir.join("cases");
    std::fs::create_dir_all(&cases_dir).unwrap();
    std::fs::copy(root().join("shapes/octagon.toml"), cases_dir.join("my_octagon.toml")).unwrap();
    let cases = cases_dir.join("cases.toml");
    std::fs::write(
        &cases,
        "[[case]]\nname = \"mine\"\nrun = \"my_octagon.toml\"\nbasis = \"1\"\nreference = \"ajt-octagon\"\nseeds = 1\ntolerance = 1e-6\n",
    )
    .unwrap();
    // From the source tree, which has no my_octagon.toml.
    let (code, stdout, stderr) = check_cases(&root(), &cases, &["mine"]);
    assert_eq!(code, Some(0), "{stdout}{stderr}");
    assert!(stdout.lines().any(|l| l.starts_with("mine ") && l.ends_with(" ok")), "{stdout}");
    // The project's own case file, given from elsewhere, finds its run files.
    let (code, stdout, stderr) = check_cases(dir, &root().join("tests/check.toml"), &["octagon-N1"]);
    assert_eq!(code, Some(0), "{stdout}{stderr}");
    assert!(stdout.lines().any(|l| l.starts_with("octagon-N1 ") && l.ends_with(" ok")), "{stdout}");
}

#[test]
fn sigint_stops_a_lattice_sweep_and_writes_the_points_so_far() {
    let tmp = fresh_temp("lattice-sigint");
    let dir = tmp.path();
    let out = dir.join("out");
    let args = [
        "lattice",
        "--shape",
        "spheroid",
        "--lattice",
        "fcc",
        "--aspect-range",
        "1/100:100:3000000",
        "--out",
        out.to_str().unwrap(),
    ];
    // The output directory is made just before the stop handler is installed.
    assert_eq!(stop_with("-INT", &args, Some(&out), Duration::from_secs(1)), Some(130));
    let csv = std::fs::read_to_string(out.join("lattice.csv")).unwrap();
    let rows = csv.lines().count() - 1;
    assert!(rows > 0 && rows < 3_000_000, "{rows} rows");
    assert!(!out.join("lattice.svg").exists());
}

#[test]
fn sigterm_stops_a_sweep_leaving_the_cut_point_unfinished() {
    let tmp = fresh_temp("sweep-sigterm");
    let dir = tmp.path();
    let out = dir.join("out");
    let args = ["sweep", "runs/sweep_table4_moons.toml", "--out", out.to_str().unwrap()];
    assert_eq!(stop_with("-TERM", &args, None, Duration::from_secs(2)), Some(143));
    let cut: Vec<PathBuf> = std::fs::read_dir(out.join("workspace"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.join("best.json").exists() && !p.join("result.json").exists())
        .collect();
    assert_eq!(cut.len(), 1, "{cut:?}");
    let v: serde_json::Value =
        serde_json::from_slice(&std::fs::read(cut[0].join("best.json")).unwrap()).unwrap();
    assert_eq!(v["interrupted"], true);
}
