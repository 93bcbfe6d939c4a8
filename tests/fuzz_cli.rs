//! Mutated shape and packing files through the binary (`densest shape`,
//! `densest verify`): exit 0 or 2 (or verify's 1, a packing that fails its
//! checks), never a panic, a message naming the
//! file on 2, within a few seconds each. The in-process fuzzing of every
//! reader is `input::fuzz` in the binary's unit tests.

use crate::util::{densest, root};
use proptest::prelude::*;
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// What a replaced number becomes.
const NUMBERS: [&str; 8] = ["1e308", "-1e308", "nan", "inf", "-1", "0", "1e-300", "\"x\""];

/// The good files: every shape file and the benchmark packings.
fn originals() -> Vec<PathBuf> {
    let mut out = Vec::new();
    for dir in ["shapes", "runs/bench"] {
        let mut paths: Vec<PathBuf> = std::fs::read_dir(root().join(dir))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "toml" || e == "json"))
            .collect();
        paths.sort();
        out.extend(paths);
    }
    out
}

/// `text` cut at `cut` (when `truncate`) with its `which`-th digit run
/// replaced by `NUMBERS[choice]`.
fn mutate(text: &str, truncate: bool, cut: usize, which: usize, choice: usize) -> String {
    let mut spans = Vec::new();
    let b = text.as_bytes();
    let mut i = 0;
    while i < b.len() {
        if b[i].is_ascii_digit() && (i == 0 || !b[i - 1].is_ascii_alphanumeric()) {
            let start = i;
            while i < b.len() && (b[i].is_ascii_digit() || b".e-".contains(&b[i])) {
                i += 1;
            }
            spans.push(start..i);
        } else {
            i += 1;
        }
    }
    let mut out = match spans.get(which % spans.len().max(1)) {
        Some(s) => format!("{}{}{}", &text[..s.start], NUMBERS[choice % NUMBERS.len()], &text[s.end..]),
        None => text.to_string(),
    };
    if truncate {
        let at = cut % out.len().max(1);
        out = String::from_utf8_lossy(&out.as_bytes()[..at]).into_owned();
    }
    out
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn mutated_files_exit_0_or_2_with_a_named_error(
        which in any::<usize>(),
        truncate in any::<bool>(),
        cut in any::<usize>(),
        number in any::<usize>(),
        choice in any::<usize>(),
    ) {
        let files = originals();
        let original = &files[which % files.len()];
        let text = mutate(&std::fs::read_to_string(original).unwrap(), truncate, cut, number, choice);
        let dir = root().join("target/fuzz-cli").join(std::process::id().to_string());
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join(original.file_name().unwrap());
        std::fs::write(&file, &text).unwrap();
        let name = file.to_str().unwrap();
        let command = if name.ends_with(".json") { "verify" } else { "shape" };
        let t0 = Instant::now();
        let out = densest(&[command, name]);
        let took = t0.elapsed();
        let stderr = String::from_utf8_lossy(&out.stderr);
        prop_assert!(took < Duration::from_secs(10), "{command} {name}: {took:?}\n{text}");
        prop_assert!(!stderr.contains("panicked"), "{stderr}\n{text}");
        match out.status.code() {
            Some(0) => {}
            // verify's verdict on a readable packing that fails its checks.
            Some(1) if command == "verify" => {}
            Some(2) => prop_assert!(stderr.contains(name), "message does not name the file: {stderr}\n{text}"),
            code => prop_assert!(false, "{command} {name}: exit {code:?}: {stderr}\n{text}"),
        }
    }
}
