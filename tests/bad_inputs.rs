//! Every file in `tests/inputs/bad/` must be refused with a non-zero exit,
//! no panic, and one message naming the file and the problem. Shape, run,
//! sweep and billiards files state the message they must produce on their
//! first line (`# expect: ...`).

use crate::util::{densest, root};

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
            (vec!["verify", &rel], rel.clone())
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
