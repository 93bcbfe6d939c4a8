//! Mutated shape and packing files through the binary (`densest shape`,
//! `densest verify`): exit 0 or 2 (or verify's 1, a packing that fails its
//! checks), never a panic, a message naming the
//! file on 2, within a few seconds each; and mutated GSD start frames
//! through `densest run --start` (a short run), the same. The in-process
//! fuzzing of every reader is `input::fuzz` in the binary's unit tests.

use crate::bad_inputs::{run_from, short_pentagon_run, test_dir};
use crate::util::{densest, root};
use hoomd_gsd::file_layer::{GsdFile, Mode};
use proptest::prelude::*;
use std::path::{Path, PathBuf};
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

/// A float32 GSD frame as another program writes it (the HOOMD chunks
/// only): by default the pentagon record's box, positions and orientations.
pub(crate) struct Frame {
    pub box_: Vec<f32>,
    pub n: Option<u32>,
    pub position: Vec<[f32; 3]>,
    pub orientation: Vec<[f32; 4]>,
    pub typeid: Option<Vec<u32>>,
}

impl Frame {
    /// The pentagon record's frame (converted by `densest convert`).
    pub fn record(dir: &Path) -> Frame {
        let ours = dir.join("record.gsd");
        let record = root().join("runs/records/polygons/workspace/sides5_N1-6/best.json");
        let out = densest(&["convert", record.to_str().unwrap(), "--gsd", ours.to_str().unwrap()]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let f = GsdFile::open(&ours, Mode::Read).unwrap();
        Frame {
            box_: f.iter_scalars(0, "configuration/box").unwrap().collect(),
            n: Some(2),
            position: f.iter_arrays(0, "particles/position").unwrap().collect(),
            orientation: f.iter_arrays(0, "particles/orientation").unwrap().collect(),
            typeid: None,
        }
    }

    /// Writes the frame as a GSD file of one frame.
    pub fn write(&self, path: &Path) {
        let _ = std::fs::remove_file(path);
        let mut f = GsdFile::create(path, "test", "hoomd", (1, 4)).unwrap();
        f.write_scalars("configuration/dimensions", [2u8]).unwrap();
        f.write_scalars("configuration/box", self.box_.iter().copied()).unwrap();
        if let Some(n) = self.n {
            f.write_scalars("particles/N", [n]).unwrap();
        }
        if !self.position.is_empty() {
            f.write_arrays("particles/position", self.position.iter().copied()).unwrap();
            f.write_arrays("particles/orientation", self.orientation.iter().copied()).unwrap();
        }
        if let Some(t) = &self.typeid {
            f.write_scalars("particles/typeid", t.iter().copied()).unwrap();
        }
        f.end_frame().unwrap();
        f.sync_all().unwrap();
    }
}

/// What a replaced float32 value of a start frame becomes.
const FLOATS: [f32; 8] = [f32::NAN, f32::INFINITY, f32::NEG_INFINITY, 0.0, 1e30, -1e30, 1e-30, 0.5];

proptest! {
    #![proptest_config(ProptestConfig { cases: 16, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn mutated_gsd_start_frames_exit_0_or_2_with_a_named_error(
        chunk in 0usize..4,
        which in any::<usize>(),
        choice in any::<usize>(),
    ) {
        let dir = test_dir(&format!("fuzz-gsd-{}", std::process::id()));
        let mut frame = Frame::record(&dir);
        let value = FLOATS[choice % FLOATS.len()];
        match chunk {
            0 => frame.box_[which % 6] = value,
            1 => frame.position[which % 2][which / 2 % 3] = value,
            2 => frame.orientation[which % 2][which / 2 % 4] = value,
            _ => frame.typeid = Some(vec![0, (which % 3) as u32]),
        }
        let path = dir.join(format!("start_{chunk}_{}_{}.gsd", which % 24, choice % FLOATS.len()));
        frame.write(&path);
        let t0 = Instant::now();
        let out = run_from(&short_pentagon_run(&dir), &path, &[]);
        let took = t0.elapsed();
        let stderr = String::from_utf8_lossy(&out.stderr);
        prop_assert!(took < Duration::from_secs(30), "{took:?}: {stderr}");
        prop_assert!(!stderr.contains("panicked"), "{stderr}");
        match out.status.code() {
            Some(0) => {}
            Some(2) => prop_assert!(stderr.contains(path.to_str().unwrap()), "message does not name the file: {stderr}"),
            code => prop_assert!(false, "exit {code:?}: {stderr}"),
        }
    }
}
