//! Output paths: checked before any work (never the input, never a device,
//! FIFO or directory, a symbolic link written through), a lock on `run
//! --out`, `convert` refusing an overlapping packing, and stdout write
//! errors reported as the one-line error rather than a panic.

use crate::util::{densest, root};
use hoomd_gsd::file_layer::{GsdFile, Mode};
use std::os::unix::fs::FileTypeExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

/// A fresh scratch directory under target/test-outputs.
fn scratch(name: &str) -> PathBuf {
    let dir = root().join("target/test-outputs").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The jammed octagon packing the tests convert.
const OCTAGON: &str = "runs/bench/octagon_N4_jammed.json";

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Asserts exit 2 with a one-line error containing every one of `words`.
fn assert_refused(o: &Output, words: &[&str]) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(!err.contains("panicked") && !err.contains(".tmp"), "{err}");
    for w in words {
        assert!(err.contains(w), "{w:?} not in {err}");
    }
}

#[test]
fn convert_refuses_to_write_over_its_input_by_name_or_through_a_link() {
    let dir = scratch("convert-self");
    let copy = dir.join("copy.json");
    std::fs::copy(root().join(OCTAGON), &copy).unwrap();
    let before = std::fs::read(&copy).unwrap();
    let o = densest(&["convert", s(&copy), "--gsd", s(&copy)]);
    assert_refused(&o, &[s(&copy), "input"]);
    std::os::unix::fs::symlink("copy.json", dir.join("link.gsd")).unwrap();
    let o = densest(&["convert", s(&copy), "--gsd", s(&dir.join("link.gsd"))]);
    assert_refused(&o, &["link.gsd", "input"]);
    assert_eq!(std::fs::read(&copy).unwrap(), before, "the input is untouched");
}

#[test]
fn run_refuses_a_gsd_or_out_file_that_is_its_start_packing() {
    let dir = scratch("run-self");
    let start = dir.join("start.json");
    std::fs::copy(root().join(OCTAGON), &start).unwrap();
    let out = dir.join("out");
    let o = densest(&[
        "run",
        "runs/octagon_N1.toml",
        "--start",
        s(&start),
        "--seeds",
        "1",
        "--out",
        s(&out),
        "--gsd",
        s(&start),
    ]);
    assert_refused(&o, &["start.json", "input"]);
    // The start file as OUT/best.json.
    let best = dir.join("best.json");
    std::fs::rename(&start, &best).unwrap();
    let o = densest(&["run", "runs/octagon_N1.toml", "--start", s(&best), "--seeds", "1", "--out", s(&dir)]);
    assert_refused(&o, &["best.json", "input"]);
    assert_eq!(std::fs::read(&best).unwrap(), std::fs::read(root().join(OCTAGON)).unwrap());
}

#[test]
fn outputs_that_are_directories_fifos_or_devices_are_refused_before_any_work() {
    let dir = scratch("not-files");
    std::fs::create_dir(dir.join("a-directory.gsd")).unwrap();
    let fifo = dir.join("fifo.gsd");
    assert!(Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    // (A device node is refused by the same test of the file type; it is
    // not tried here, where a regression, run as root, would replace it.)
    for target in [dir.join("a-directory.gsd"), fifo.clone()] {
        let o = densest(&["convert", OCTAGON, "--gsd", s(&target)]);
        assert_refused(&o, &[s(&target), "not a regular file"]);
        let out = dir.join("run-out");
        let o =
            densest(&["run", "runs/octagon_N1.toml", "--seeds", "1", "--out", s(&out), "--gsd", s(&target)]);
        assert_refused(&o, &[s(&target), "not a regular file"]);
        assert!(!out.join("best.json").exists(), "refused before the search");
    }
    assert!(std::fs::metadata(&fifo).unwrap().file_type().is_fifo());
    // OUT/best.svg as a directory stops the run before its search.
    let out = dir.join("svg-dir");
    std::fs::create_dir_all(out.join("best.svg")).unwrap();
    let o = densest(&["run", "runs/octagon_N1.toml", "--seeds", "1", "--out", s(&out)]);
    assert_refused(&o, &["best.svg", "not a regular file"]);
    assert!(!out.join("best.json").exists());
    // billiards --gsd and --svg, and lattice --out, alike.
    let o = densest(&[
        "billiards",
        "--container",
        "square",
        "--n",
        "5",
        "--seeds",
        "1",
        "--gsd",
        s(&dir.join("a-directory.gsd")),
    ]);
    assert_refused(&o, &["a-directory.gsd", "not a regular file"]);
    let o = densest(&["billiards", "--container", "square", "--n", "5", "--seeds", "1", "--svg", s(&fifo)]);
    assert_refused(&o, &["fifo.gsd", "not a regular file"]);
}

#[test]
fn a_gsd_written_through_a_symbolic_link_replaces_its_target_and_keeps_the_link() {
    let dir = scratch("gsd-link");
    std::fs::create_dir(dir.join("real")).unwrap();
    std::fs::write(dir.join("real/x.gsd"), "old").unwrap();
    std::os::unix::fs::symlink("real/x.gsd", dir.join("x.gsd")).unwrap();
    let o = densest(&["convert", OCTAGON, "--gsd", s(&dir.join("x.gsd"))]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(std::fs::symlink_metadata(dir.join("x.gsd")).unwrap().file_type().is_symlink());
    let f = GsdFile::open(dir.join("real/x.gsd"), Mode::Read).expect("the target is the GSD file");
    assert_eq!(f.schema(), "hoomd");
}

#[test]
fn an_unwritable_gsd_is_refused_before_the_search_by_the_users_name() {
    let dir = scratch("gsd-unwritable");
    std::fs::write(dir.join("plain"), "").unwrap();
    // A directory that is a regular file cannot hold the GSD file (root
    // writes in read-only directories, so permissions cannot show it).
    let gsd = dir.join("plain/x.gsd");
    let out = dir.join("out");
    let o = densest(&["run", "runs/octagon_N1.toml", "--seeds", "1", "--out", s(&out), "--gsd", s(&gsd)]);
    assert_refused(&o, &["plain/x.gsd"]);
    assert!(!out.join("best.json").exists(), "refused before the search");
    let o = densest(&[
        "billiards",
        "--container",
        "square",
        "--n",
        "5",
        "--seeds",
        "1",
        "--out",
        s(&out),
        "--gsd",
        s(&gsd),
    ]);
    assert_refused(&o, &["plain/x.gsd"]);
    assert!(!out.join("best.json").exists(), "refused before the seeds ran");
    let o = densest(&["convert", OCTAGON, "--gsd", s(&gsd)]);
    assert_refused(&o, &["plain/x.gsd"]);
}

#[test]
fn a_second_run_into_a_locked_out_directory_is_refused() {
    let dir = scratch("run-lock");
    let lock = std::fs::File::create(dir.join(".densest.lock")).unwrap();
    lock.lock().unwrap();
    let o = densest(&["run", "runs/octagon_N1.toml", "--seeds", "1", "--out", s(&dir)]);
    assert_refused(&o, &[s(&dir), "another"]);
    assert!(!dir.join("best.json").exists());
    lock.unlock().unwrap();
    let o = densest(&["run", "runs/octagon_N1.toml", "--seeds", "1", "--out", s(&dir)]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dir.join("best.json").exists());
}

/// The octagon packing squeezed: lattice and positions scaled by `1 − δ`,
/// so touching particles overlap by about δ of their size.
fn squeezed_octagon(dir: &Path, delta: f64) -> PathBuf {
    let text = std::fs::read_to_string(root().join(OCTAGON)).unwrap();
    let mut json: serde_json::Value = serde_json::from_str(&text).unwrap();
    let k = 1.0 - delta;
    for row in json["lattice"].as_array_mut().unwrap() {
        for x in row.as_array_mut().unwrap() {
            *x = (x.as_f64().unwrap() * k).into();
        }
    }
    for p in json["particles"].as_array_mut().unwrap() {
        for key in ["x", "y"] {
            p[key] = (p[key].as_f64().unwrap() * k).into();
        }
    }
    json["phi"] = (json["phi"].as_f64().unwrap() / (k * k)).into();
    let path = dir.join("squeezed.json");
    std::fs::write(&path, serde_json::to_string_pretty(&json).unwrap()).unwrap();
    path
}

/// A float scalar of frame 0.
fn scalar(f: &GsdFile, name: &str) -> f64 {
    f.iter_scalars::<f64>(0, name).unwrap().next().unwrap()
}

#[test]
fn convert_refuses_an_overlapping_packing_and_never_scales_an_overlap_away() {
    let dir = scratch("convert-overlap");
    let squeezed = squeezed_octagon(&dir, 1e-6);
    let gsd = dir.join("squeezed.gsd");
    let o = densest(&["convert", s(&squeezed), "--gsd", s(&gsd)]);
    assert_refused(&o, &["squeezed.json", "overlap", "--allow-overlap"]);
    assert!(!gsd.exists());
    let o = densest(&["convert", s(&squeezed), "--gsd", s(&gsd), "--allow-overlap"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let f = GsdFile::open(&gsd, Mode::Read).unwrap();
    assert_eq!(scalar(&f, "log/densest/scale"), 1.0, "the box is not grown to hide the overlap");
}

#[test]
fn convert_writes_the_recomputed_phi_not_an_edited_one() {
    let dir = scratch("convert-phi");
    let text = std::fs::read_to_string(root().join(OCTAGON)).unwrap();
    let mut json: serde_json::Value = serde_json::from_str(&text).unwrap();
    let true_phi = json["phi"].as_f64().unwrap();
    json["phi"] = 0.99.into();
    let edited = dir.join("edited.json");
    std::fs::write(&edited, serde_json::to_string_pretty(&json).unwrap()).unwrap();
    let gsd = dir.join("edited.gsd");
    let o = densest(&["convert", s(&edited), "--gsd", s(&gsd)]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("0.99"), "the stated φ is pointed out: {}", stderr(&o));
    let f = GsdFile::open(&gsd, Mode::Read).unwrap();
    assert!((scalar(&f, "log/densest/phi") - true_phi).abs() < 1e-12);
    let stored: serde_json::Value =
        serde_json::from_str(&f.read_string(0, "log/densest/packing_json").unwrap()).unwrap();
    assert!((stored["phi"].as_f64().unwrap() - true_phi).abs() < 1e-12, "{}", stored["phi"]);
}

/// Runs `densest args` with stdout on /dev/full.
fn into_a_full_disk(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_densest"))
        .args(args)
        .current_dir(root())
        .stdout(std::fs::File::create("/dev/full").unwrap())
        .stderr(Stdio::piped())
        .output()
        .unwrap()
}

#[test]
fn a_full_stdout_is_the_one_line_error_not_a_panic() {
    let out = scratch("full-stdout");
    let commands: [&[&str]; 5] = [
        &["verify", OCTAGON],
        &["verify", OCTAGON, "--json"],
        &["shape", "shapes/pentagon.toml"],
        &["run", "runs/octagon_N1.toml", "--seeds", "1", "--out", s(&out), "--json"],
        &["billiards", "--container", "square", "--n", "5", "--seeds", "1", "--json"],
    ];
    for args in commands {
        let o = into_a_full_disk(args);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        // A log (stderr is piped here) may hold progress lines before it;
        // the error is one line, the last.
        let errors: Vec<&str> = err.lines().filter(|l| l.starts_with("densest: error: ")).collect();
        assert_eq!(errors.len(), 1, "{args:?}: {err}");
        assert_eq!(err.lines().last(), Some(errors[0]), "{args:?}: {err}");
        assert!(errors[0].contains("stdout") && !err.contains("panicked"), "{args:?}: {err}");
    }
    assert!(out.join("best.json").exists(), "the run's files are written before its output");
}

/// The kinds of thing an output path can be, made at `path` beside the
/// input `input`.
const PATH_KINDS: [&str; 11] = [
    "missing",
    "missing in new directories",
    "regular file",
    "directory",
    "fifo",
    "link to a file",
    "dangling link",
    "link loop",
    "link to the input",
    "hard link to the input",
    "under a regular file",
];

/// Makes an output path of `kind` in `dir`; returns it.
fn output_of_kind(dir: &Path, kind: &str, input: &Path) -> PathBuf {
    let path = dir.join("out.gsd");
    match kind {
        "missing" => {}
        "missing in new directories" => return dir.join("a/b/out.gsd"),
        "regular file" => std::fs::write(&path, "old").unwrap(),
        "directory" => std::fs::create_dir(&path).unwrap(),
        "fifo" => assert!(Command::new("mkfifo").arg(&path).status().unwrap().success()),
        "link to a file" => {
            std::fs::write(dir.join("target.gsd"), "old").unwrap();
            std::os::unix::fs::symlink("target.gsd", &path).unwrap();
        }
        "dangling link" => std::os::unix::fs::symlink("nowhere.gsd", &path).unwrap(),
        "link loop" => std::os::unix::fs::symlink("out.gsd", &path).unwrap(),
        "link to the input" => std::os::unix::fs::symlink(input, &path).unwrap(),
        "hard link to the input" => std::fs::hard_link(input, &path).unwrap(),
        "under a regular file" => {
            std::fs::write(dir.join("plain"), "").unwrap();
            return dir.join("plain/out.gsd");
        }
        _ => unreachable!("{kind}"),
    }
    path
}

#[test]
fn every_kind_of_output_path_is_written_safely_or_refused_by_name() {
    for kind in PATH_KINDS {
        for command in ["convert", "run"] {
            let dir = scratch(&format!("kinds/{command}-{}", kind.replace(' ', "-")));
            let input = dir.join("in.json");
            std::fs::copy(root().join(OCTAGON), &input).unwrap();
            let path = output_of_kind(&dir, kind, &input);
            let before = std::fs::symlink_metadata(&path).ok().map(|m| m.file_type());
            let o = match command {
                "convert" => densest(&["convert", s(&input), "--gsd", s(&path)]),
                _ => densest(&[
                    "run",
                    "runs/octagon_N1.toml",
                    "--start",
                    s(&input),
                    "--seeds",
                    "1",
                    "--out",
                    s(&dir.join("out")),
                    "--gsd",
                    s(&path),
                ]),
            };
            let err = stderr(&o);
            assert!(!err.contains("panicked") && !err.contains(".tmp"), "{command} {kind}: {err}");
            assert_eq!(
                std::fs::read(&input).unwrap(),
                std::fs::read(root().join(OCTAGON)).unwrap(),
                "{kind}"
            );
            let after = std::fs::symlink_metadata(&path).ok().map(|m| m.file_type());
            match o.status.code() {
                Some(0) => {
                    let written = std::fs::canonicalize(&path).unwrap();
                    assert_eq!(GsdFile::open(&written, Mode::Read).unwrap().schema(), "hoomd", "{kind}");
                    if before.is_some_and(|t| t.is_symlink()) {
                        assert!(after.unwrap().is_symlink(), "{command} {kind}: the link is kept");
                    }
                }
                Some(2) => {
                    assert!(err.contains(s(&path)) && err.lines().count() == 1, "{command} {kind}: {err}");
                    assert_eq!(before, after, "{command} {kind}: a refused output is left as it was");
                    assert!(
                        !dir.join("out/best.json").exists(),
                        "{command} {kind}: refused before the search"
                    );
                }
                code => panic!("{command} {kind}: exit {code:?}: {err}"),
            }
            let refused = [
                "directory",
                "fifo",
                "link loop",
                "link to the input",
                "hard link to the input",
                "under a regular file",
            ];
            assert_eq!(o.status.code() == Some(2), refused.contains(&kind), "{command} {kind}: {err}");
        }
    }
}

#[test]
fn a_sweep_and_a_lattice_curve_never_write_over_their_input_or_a_directory() {
    let dir = scratch("sweep-self");
    // A sweep file named as the workflow file the sweep writes beside it.
    let file = dir.join("workflow.toml");
    std::fs::copy(root().join("shapes/octagon.toml"), &file).unwrap();
    let o = densest(&[
        "sweep",
        s(&file),
        "--param",
        "sides=5,6",
        "--seeds",
        "1",
        "--basis",
        "1",
        "--out",
        s(&dir),
    ]);
    assert_refused(&o, &["workflow.toml", "input"]);
    assert_eq!(std::fs::read(&file).unwrap(), std::fs::read(root().join("shapes/octagon.toml")).unwrap());
    let out = scratch("lattice-dir");
    std::fs::create_dir(out.join("lattice.svg")).unwrap();
    let o = densest(&[
        "lattice",
        "--shape",
        "ellipse",
        "--lattice",
        "square",
        "--aspect-range",
        "1:2:3",
        "--out",
        s(&out),
    ]);
    assert_refused(&o, &["lattice.svg", "not a regular file"]);
}
