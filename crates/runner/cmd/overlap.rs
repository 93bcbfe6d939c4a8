//! `densest overlap A.toml B.toml --poses FILE [--bench R]`.

use crate::input::shape_file::load_shape;
use anyhow::{Context, Result, anyhow, bail};
use clap::Args;
use densest_shapes::{Pose, overlaps};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

/// Arguments of `densest overlap`.
#[derive(Args, Debug)]
pub struct OverlapArgs {
    /// Shape file of body A.
    a: PathBuf,
    /// Shape file of body B.
    b: PathBuf,
    /// File with one pose per line, `dx,dy,dtheta`: B's centroid in A's frame
    /// and B's angle relative to A.
    #[arg(long)]
    poses: PathBuf,
    /// Repeat the batch R times and print ns per test instead of the answers.
    #[arg(long, value_name = "R")]
    bench: Option<u64>,
}

/// Reads a pose file: `dx,dy,dtheta` per line; blank lines and `#` comments
/// are skipped.
pub fn read_poses(path: &Path) -> Result<Vec<Pose>> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("{}: cannot read the pose file", path.display()))?;
    let mut poses = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let nums: Vec<&str> = line.split(',').map(str::trim).collect();
        if nums.len() != 3 {
            bail!("{}: line {}: expected dx,dy,dtheta, found {} fields", path.display(), i + 1, nums.len());
        }
        let mut v = [0.0; 3];
        for (slot, (text, name)) in v.iter_mut().zip(nums.iter().zip(["dx", "dy", "dtheta"])) {
            *slot = text.parse::<f64>().ok().filter(|x| x.is_finite()).ok_or_else(|| {
                anyhow!("{}: line {}: {name} = {text:?} is not a finite number", path.display(), i + 1)
            })?;
        }
        poses.push(Pose::new(v[0], v[1], v[2]));
    }
    Ok(poses)
}

/// Prints 1/0 per pose, or the time per test with `--bench`.
pub fn run(args: OverlapArgs) -> Result<ExitCode> {
    let a = load_shape(&args.a, &[])?.shape;
    let b = load_shape(&args.b, &[])?.shape;
    let poses = read_poses(&args.poses)?;
    match args.bench {
        None => {
            let lines: String =
                poses.iter().map(|p| if overlaps(&a, &b, p) { "1\n" } else { "0\n" }).collect();
            crate::console::write_bytes(lines.as_bytes());
        }
        Some(0) => bail!("--bench 0: the number of repetitions must be at least 1"),
        Some(reps) => {
            if poses.is_empty() {
                bail!("{}: no poses to time", args.poses.display());
            }
            let mut count = 0u64;
            let start = Instant::now();
            for _ in 0..reps {
                for p in &poses {
                    count += u64::from(overlaps(&a, &b, std::hint::black_box(p)));
                }
            }
            let ns = start.elapsed().as_secs_f64() * 1e9 / (reps as f64 * poses.len() as f64);
            std::hint::black_box(count);
            println!("{ns:.2}");
        }
    }
    Ok(ExitCode::SUCCESS)
}
