//! `densest overlap A.toml B.toml --poses FILE [--bench R]`, for two 2D
//! shapes (poses `dx,dy,dtheta`) or two solids (poses
//! `dx,dy,dz,qw,qx,qy,qz`).

use crate::input::shape_file::{AnyShape, load_any_shape};
use anyhow::{Context, Result, anyhow, bail};
use clap::Args;
use densest_shapes::Pose;
use densest_solids::Pose as SolidPose;
use nalgebra::{Quaternion, Translation3, UnitQuaternion};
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
    /// File with one pose per line: B's centroid in A's frame and B's turn
    /// relative to A, `dx,dy,dtheta` (2D shapes) or `dx,dy,dz,qw,qx,qy,qz`
    /// (solids; the quaternion is normalised).
    #[arg(long)]
    poses: PathBuf,
    /// Repeat the batch R times and print ns per test instead of the answers.
    #[arg(long, value_name = "R")]
    bench: Option<u64>,
}

/// The numbers of each pose line of a pose file, with their 1-based line
/// numbers: `names.len()` finite numbers separated by commas per line;
/// blank lines and `#` comments are skipped. `what` says, in an error,
/// which shapes the poses are for.
fn read_pose_lines(path: &Path, names: &[&str], what: &str) -> Result<Vec<(usize, Vec<f64>)>> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("{}: cannot read the pose file", path.display()))?;
    let mut lines = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        if fields.len() != names.len() {
            bail!(
                "{}: line {}: expected {}{what}, found {} fields",
                path.display(),
                i + 1,
                names.join(","),
                fields.len()
            );
        }
        let numbers = fields
            .iter()
            .zip(names)
            .map(|(text, name)| {
                text.parse::<f64>().ok().filter(|x| x.is_finite()).ok_or_else(|| {
                    anyhow!("{}: line {}: {name} = {text:?} is not a finite number", path.display(), i + 1)
                })
            })
            .collect::<Result<Vec<f64>>>()?;
        lines.push((i + 1, numbers));
    }
    Ok(lines)
}

/// Reads a 2D pose file: `dx,dy,dtheta` per line.
pub fn read_poses(path: &Path) -> Result<Vec<Pose>> {
    let lines = read_pose_lines(path, &["dx", "dy", "dtheta"], "")?;
    Ok(lines.into_iter().map(|(_, v)| Pose::new(v[0], v[1], v[2])).collect())
}

/// Reads a 3D pose file: `dx,dy,dz,qw,qx,qy,qz` per line, B's centroid in
/// A's frame and the quaternion turning B relative to A, normalised; a zero
/// quaternion is refused with its line.
pub fn read_solid_poses(path: &Path) -> Result<Vec<SolidPose>> {
    let lines = read_pose_lines(path, &["dx", "dy", "dz", "qw", "qx", "qy", "qz"], " (poses of solids)")?;
    lines
        .into_iter()
        .map(|(line, v)| {
            let q = Quaternion::new(v[3], v[4], v[5], v[6]);
            // Scaled first, so that tiny but non-zero quaternions normalise.
            let largest = q.coords.amax();
            if largest == 0.0 {
                bail!("{}: line {line}: the quaternion qw,qx,qy,qz is zero", path.display());
            }
            let rotation = UnitQuaternion::from_quaternion(q / largest);
            Ok(SolidPose::from_parts(Translation3::new(v[0], v[1], v[2]), rotation))
        })
        .collect()
}

/// Prints 1/0 per pose, or the time per test with `--bench`.
pub fn run(args: OverlapArgs) -> Result<ExitCode> {
    let a = load_any_shape(&args.a, &[])?;
    let b = load_any_shape(&args.b, &[])?;
    match (&a, &b) {
        (AnyShape::Plane(a), AnyShape::Plane(b)) => {
            let poses = read_poses(&args.poses)?;
            answer(&args, &poses, |p| densest_shapes::overlaps(&a.shape, &b.shape, p))
        }
        (AnyShape::Space(a), AnyShape::Space(b)) => {
            let poses = read_solid_poses(&args.poses)?;
            answer(&args, &poses, |p| densest_solids::overlaps(&a.solid, &b.solid, p))
        }
        (AnyShape::Plane(_), AnyShape::Space(_)) | (AnyShape::Space(_), AnyShape::Plane(_)) => {
            let dim = |s: &AnyShape| if matches!(s, AnyShape::Plane(_)) { "2D" } else { "3D" };
            bail!(
                "{} is a {} shape and {} a {} one: overlap needs two shapes of one dimension",
                args.a.display(),
                dim(&a),
                args.b.display(),
                dim(&b)
            )
        }
    }
}

/// Prints `1` or `0` per pose, or with `--bench R` the batch repeated R
/// times and the nanoseconds per test.
fn answer<P>(args: &OverlapArgs, poses: &[P], overlaps: impl Fn(&P) -> bool) -> Result<ExitCode> {
    match args.bench {
        None => {
            let lines: String = poses.iter().map(|p| if overlaps(p) { "1\n" } else { "0\n" }).collect();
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
                for p in poses {
                    count += u64::from(overlaps(std::hint::black_box(p)));
                }
            }
            let ns = start.elapsed().as_secs_f64() * 1e9 / (reps as f64 * poses.len() as f64);
            std::hint::black_box(count);
            println!("{ns:.2}");
        }
    }
    Ok(ExitCode::SUCCESS)
}
