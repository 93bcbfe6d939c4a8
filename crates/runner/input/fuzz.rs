//! Mutation fuzzing of every input reader: the shape (2D and solid), run, sweep and
//! billiards files the repository ships and a packing file, mutated
//! (truncated, numbers replaced by huge, tiny, negative or non-finite
//! values, lines dropped, keys renamed, values given another type) and
//! read as the commands read them. Each must be read or refused with an
//! error naming the file (or a file it refers to), never a panic, and
//! within a few seconds.
//!
//! GSD start frames (float32, as another program writes them) are fuzzed
//! the same way: one value of the box, a position or an orientation
//! replaced by a non-finite, huge, tiny or zero value, or the frame's
//! particle count, types or orientations changed; each frame must start a
//! run or be refused by name before any search.
//!
//! The number of cases is proptest's (`PROPTEST_CASES`, 256 by default).

use crate::input::{
    Kind, billiards_file, kind_of, packing_file::PackingJson, run_file, shape_file, sweep_file,
};
use hoomd_gsd::file_layer::{GsdFile, Mode};
use proptest::prelude::*;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// Longest mutated file read (the size cap).
const MAX_BYTES: usize = 64 * 1024;

/// Longest a file may take to be read or refused.
const MAX_TIME: Duration = Duration::from_secs(5);

/// What a replaced number becomes: huge, tiny, negative, non-finite and
/// fractional values, and huge integers (counts of sides, seeds, disks or
/// basis sizes in the billions, and past 64 bits).
const NUMBERS: [&str; 16] = [
    "1e308",
    "-1e308",
    "nan",
    "inf",
    "-inf",
    "-1",
    "0",
    "1e-300",
    "-0.0",
    "2.5",
    "-7",
    "1e5",
    "1000000000",
    "4294967297",
    "18446744073709551615",
    "99999999999999999999999",
];

/// What a value of another type becomes.
const VALUES: [&str; 6] = ["\"x\"", "true", "[]", "{}", "[1, \"a\"]", "0.5"];

/// The good files mutated: (path, text), packing files last.
fn originals() -> Vec<(PathBuf, String)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut out = Vec::new();
    for dir in ["shapes", "runs", "runs/bench"] {
        let mut paths: Vec<PathBuf> = std::fs::read_dir(root.join(dir))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "toml" || e == "json"))
            .collect();
        paths.sort();
        out.extend(paths.into_iter().map(|p| {
            let text = std::fs::read_to_string(&p).unwrap();
            (p, text)
        }));
    }
    out
}

/// Byte ranges of the number tokens of a text.
fn numbers(text: &str) -> Vec<std::ops::Range<usize>> {
    let bytes = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let starts = bytes[i].is_ascii_digit()
            || (bytes[i] == b'-' && bytes.get(i + 1).is_some_and(u8::is_ascii_digit));
        if starts && (i == 0 || !(bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'_')) {
            let start = i;
            i += 1;
            while i < bytes.len() && (bytes[i].is_ascii_alphanumeric() || b".+-_".contains(&bytes[i])) {
                i += 1;
            }
            out.push(start..i);
        } else {
            i += 1;
        }
    }
    out
}

/// One mutation of a text: `(kind, which, choice)` picks what to change.
fn mutate(text: &str, (kind, which, choice): (u8, usize, usize)) -> String {
    let lines: Vec<&str> = text.lines().collect();
    match kind {
        // Truncation.
        0 => {
            let at = if text.is_empty() { 0 } else { which % text.len() };
            String::from_utf8_lossy(&text.as_bytes()[..at]).into_owned()
        }
        // A number replaced.
        1 => {
            let spans = numbers(text);
            if spans.is_empty() {
                return text.to_string();
            }
            let span = spans[which % spans.len()].clone();
            format!("{}{}{}", &text[..span.start], NUMBERS[choice % NUMBERS.len()], &text[span.end..])
        }
        // A line (a key, for most) dropped.
        2 if !lines.is_empty() => {
            let drop = which % lines.len();
            lines
                .iter()
                .enumerate()
                .filter(|(i, _)| *i != drop)
                .map(|(_, l)| *l)
                .collect::<Vec<_>>()
                .join("\n")
        }
        // A key renamed (TOML `key =` or JSON `"key":`).
        3 if !lines.is_empty() => {
            let at = which % lines.len();
            let renamed: Vec<String> = lines
                .iter()
                .enumerate()
                .map(|(i, l)| {
                    if i == at {
                        let trimmed = l.trim_start();
                        let indent = &l[..l.len() - trimmed.len()];
                        let quote = if trimmed.starts_with('"') { "\"" } else { "" };
                        format!("{indent}{quote}renamed_{}", trimmed.trim_start_matches('"'))
                    } else {
                        l.to_string()
                    }
                })
                .collect();
            renamed.join("\n")
        }
        // A value given another type.
        _ if !lines.is_empty() => {
            let at = which % lines.len();
            let swapped: Vec<String> = lines
                .iter()
                .enumerate()
                .map(|(i, l)| match l.find([':', '=']) {
                    Some(sep) if i == at => {
                        let comma = if l.trim_end().ends_with(',') { "," } else { "" };
                        format!("{} {}{comma}", &l[..=sep], VALUES[choice % VALUES.len()])
                    }
                    _ => l.to_string(),
                })
                .collect();
            swapped.join("\n")
        }
        _ => text.to_string(),
    }
}

/// Reads `text` as the file at `path` the way the commands do; `Err` is the
/// refusal's message.
fn read_as_the_commands_do(path: &Path, text: &str) -> Result<(), String> {
    let fail = |e: anyhow::Error| format!("{e:#}");
    if path.extension().is_some_and(|e| e == "json") {
        let json: PackingJson = serde_json::from_str(text).map_err(|e| format!("{}: {e}", path.display()))?;
        return json.to_packing(&path.display().to_string()).map(drop).map_err(fail);
    }
    match kind_of(path, text).map_err(fail)? {
        // 2D shapes and solids, as `densest shape` reads them.
        Kind::Shape => shape_file::parse_any_shape(text, path, &[]).map(drop).map_err(fail),
        Kind::Run => run_file::parse_run(path, text, &[])
            .and_then(|plan| run_file::load_start(&plan))
            .map(drop)
            .map_err(fail),
        Kind::Sweep => sweep_file::parse_sweep(path, text).map(drop).map_err(fail),
        Kind::Billiards => {
            // The billiards reader takes a file: the text is written to one.
            let dir =
                tempfile::Builder::new().prefix("densest-fuzz-").tempdir().map_err(|e| e.to_string())?;
            let file = dir.path().join(path.file_name().expect("a file name"));
            std::fs::write(&file, text).map_err(|e| e.to_string())?;
            let read = billiards_file::plan(Some(&file), &Default::default(), false).map(drop).map_err(fail);
            read.map_err(|m| m.replace(&file.display().to_string(), &path.display().to_string()))
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { failure_persistence: None, ..ProptestConfig::default() })]

    /// Mutated input files are read or refused with a message naming the
    /// file, never a panic, within [`MAX_TIME`].
    #[test]
    fn mutated_inputs_are_read_or_refused_by_name(
        which in any::<usize>(),
        edits in prop::collection::vec((0u8..5, any::<usize>(), any::<usize>()), 1..4),
    ) {
        let files = originals();
        let (path, original) = &files[which % files.len()];
        let mut text = original.clone();
        for edit in edits {
            text = mutate(&text, edit);
        }
        prop_assume!(text.len() <= MAX_BYTES);
        let t0 = Instant::now();
        let read = read_as_the_commands_do(path, &text);
        let took = t0.elapsed();
        prop_assert!(took < MAX_TIME, "{}: {took:?} to read\n{text}", path.display());
        if let Err(message) = read {
            // The file read, or a file it refers to (a run file's shape
            // file and start packing are named relative to its directory).
            let dir = path.parent().expect("a file in a directory").display().to_string();
            prop_assert!(message.contains(&format!("{dir}/")), "{message}\n{text}");
        }
    }
}

/// What a replaced float32 value of a GSD frame becomes.
const FLOATS: [f32; 10] =
    [f32::NAN, f32::INFINITY, f32::NEG_INFINITY, 0.0, -0.0, 1e30, -1e30, 1e-30, f32::MAX, 0.5];

/// The float32 chunks of a GSD start frame.
#[derive(Clone)]
struct Frame {
    box_: [f32; 6],
    n: Option<u32>,
    position: Vec<[f32; 3]>,
    orientation: Option<Vec<[f32; 4]>>,
    typeid: Option<Vec<u32>>,
}

/// The float32 frame of the pentagon record, as `densest convert` writes it.
fn record_frame(dir: &Path) -> Frame {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let path = root.join("runs/records/polygons/workspace/sides5_N1-6/best.json");
    let json = crate::input::packing_file::read(&path).unwrap();
    let (shape, _) = json.to_packing("record").unwrap();
    let gsd = dir.join("record.gsd");
    densest::formats::gsd_export::write(&gsd, &json, &shape).unwrap();
    let f = GsdFile::open(&gsd, Mode::Read).unwrap();
    let box_: Vec<f32> = f.iter_scalars(0, "configuration/box").unwrap().collect();
    Frame {
        box_: box_.try_into().unwrap(),
        n: Some(2),
        position: f.iter_arrays(0, "particles/position").unwrap().collect(),
        orientation: Some(f.iter_arrays(0, "particles/orientation").unwrap().collect()),
        typeid: None,
    }
}

/// One mutation of a frame: `(kind, which, choice)` picks what to change.
fn mutate_frame(frame: &mut Frame, (kind, which, choice): (u8, usize, usize)) {
    let value = FLOATS[choice % FLOATS.len()];
    match kind {
        0 => frame.box_[which % 6] = value,
        1 => {
            let n = frame.position.len().max(1);
            if let Some(p) = frame.position.get_mut(which % n) {
                p[which / n % 3] = value;
            }
        }
        2 => {
            if let Some(q) = frame.orientation.as_mut() {
                let n = q.len().max(1);
                if let Some(q) = q.get_mut(which % n) {
                    q[which / n % 4] = value;
                }
            }
        }
        3 => frame.n = [None, Some(0), Some(1), Some(3), Some(u32::MAX)][which % 5],
        4 => frame.typeid = Some(vec![0, [1, 7, u32::MAX][which % 3]]),
        5 => frame.orientation = None,
        _ => {
            frame.position.truncate(which % 3);
            if let Some(q) = frame.orientation.as_mut() {
                q.truncate(which % 3);
            }
        }
    }
}

/// Writes a frame as a GSD file of one frame.
fn write_frame(frame: &Frame, path: &Path) {
    let mut f = GsdFile::create(path, "fuzz", "hoomd", (1, 4)).unwrap();
    f.write_scalars("configuration/dimensions", [2u8]).unwrap();
    f.write_scalars("configuration/box", frame.box_).unwrap();
    if let Some(n) = frame.n {
        f.write_scalars("particles/N", [n]).unwrap();
    }
    if !frame.position.is_empty() {
        f.write_arrays("particles/position", frame.position.iter().copied()).unwrap();
    }
    if let Some(q) = frame.orientation.as_ref().filter(|q| !q.is_empty()) {
        f.write_arrays("particles/orientation", q.iter().copied()).unwrap();
    }
    if let Some(t) = &frame.typeid {
        f.write_scalars("particles/typeid", t.iter().copied()).unwrap();
    }
    f.end_frame().unwrap();
    f.sync_all().unwrap();
}

proptest! {
    #![proptest_config(ProptestConfig { failure_persistence: None, ..ProptestConfig::default() })]

    /// Mutated GSD start frames start a pentagon run with a finite,
    /// overlap-free packing, or are refused with a message naming the file,
    /// never a panic, within [`MAX_TIME`].
    #[test]
    fn mutated_gsd_start_frames_are_read_or_refused_by_name(
        edits in prop::collection::vec((0u8..7, any::<usize>(), any::<usize>()), 1..3),
    ) {
        let dir = tempfile::Builder::new().prefix("densest-fuzz-gsd-").tempdir().unwrap();
        let mut frame = record_frame(dir.path());
        for edit in edits {
            mutate_frame(&mut frame, edit);
        }
        let path = dir.path().join("start.gsd");
        write_frame(&frame, &path);
        let shape = Path::new(env!("CARGO_MANIFEST_DIR")).join("shapes/pentagon.toml");
        let text = std::fs::read_to_string(&shape).unwrap();
        let mut plan = run_file::plan_for_shape(&shape, &text, &[]).unwrap();
        plan.start = Some(path.clone());
        let t0 = Instant::now();
        let read = run_file::start_particles(&path).and_then(|n| {
            plan.basis = n;
            run_file::load_start(&plan)
        });
        prop_assert!(t0.elapsed() < MAX_TIME, "{:?} to read", t0.elapsed());
        match read {
            Ok(p) => {
                let p = p.expect("a start");
                prop_assert!(p.frac.iter().all(|f| f.x.is_finite() && f.y.is_finite()));
                prop_assert!(p.angle.iter().all(|a| a.is_finite()));
                prop_assert!(p.lattice.iter().all(|x| x.is_finite()));
            }
            Err(e) => {
                let message = format!("{e:#}");
                prop_assert!(message.contains(&path.display().to_string()), "{message}");
            }
        }
    }
}

#[test]
fn mutations_change_what_they_say() {
    let text = "a = 1\nb = [2.5, -3]\n";
    assert_eq!(numbers(text).len(), 3);
    assert_eq!(mutate(text, (0, 4, 0)), "a = ");
    assert_eq!(mutate(text, (1, 1, 0)), "a = 1\nb = [1e308, -3]\n");
    assert_eq!(mutate(text, (2, 0, 0)), "b = [2.5, -3]");
    assert_eq!(mutate(text, (3, 1, 0)), "a = 1\nrenamed_b = [2.5, -3]");
    assert_eq!(mutate(text, (4, 0, 1)), "a = true\nb = [2.5, -3]");
}
