//! GSD export of a packing (HOOMD schema, via the `hoomd-gsd` crate), so
//! OVITO, HOOMD-blue and the `gsd` Python package open densest packings.
//!
//! GSD's HOOMD schema stores float32 values and a box whose first vector
//! lies along x, so the packing is rotated rigidly (and its lattice vectors
//! swapped if they are left-handed) before writing; a 2D box has `Lz = 0`.
//! Rounding to float32 can make touching particles overlap, so the box and
//! positions (not the shape) are scaled out by the smallest factor found
//! that leaves the float32 values overlap-free under the exact predicate
//! (or with no more overlaps than the exact values, for a packing written
//! with its overlaps: rounding is undone, an overlap never scaled away),
//! `log/densest/scale` (1 when rounding made no overlap; the overlapping
//! pairs the unscaled float32 values would have are
//! `log/densest/unscaled_float32_overlaps`). The shape goes
//! into `particles/type_shapes` as a polygon, arcs sampled for display only.
//! Beside the float32 chunks the exact, unscaled f64 values are kept under
//! `log/`: `log/densest/box_f64` (the rotated lattice rows), `position_f64`,
//! `theta_f64`, the rotation applied, and the whole packing JSON.
//!
//! A trajectory ([`write_trajectory`]) is several such frames, the final
//! packing last: each frame has its own box, rotation and scale, and the
//! dimensions, type and shape are written in the first frame only (the
//! HOOMD schema's readers take them from there).

use crate::formats::atomic_file::write_atomic_with;
use crate::formats::gsd_frame::Float32Frame;
use crate::formats::packing_json::PackingJson;
use anyhow::{Result, anyhow, bail};
use densest_asc::{Neighbourhood, Packing, Phase};
use densest_shapes::{Edge, Motion, Shape, Vec2, overlaps};
use hoomd_gsd::file_layer::GsdFile;
use std::f64::consts::PI;
use std::path::Path;

mod disks;
pub use disks::{DiskTrajectory, DiskTrajectoryFrame, billiards_packing, write_disk_trajectory, write_disks};

/// Width of one `particles/type_shapes` row (a null-padded JSON string).
const SHAPE_ROW: usize = 65_536;

/// Largest angle between display samples of an arc, radians.
const ARC_STEP: f64 = PI / 36.0;

/// Largest distance between an arc and its display chords, relative to the
/// circumradius.
const ARC_SAGITTA: f64 = 2e-5;

/// The shape's outline as a display polygon: vertices in boundary order,
/// arcs sampled every ≤ 5° and within 2e-5 circumradii, each spike drawn
/// out and back.
pub fn display_polygon(shape: &Shape) -> Vec<[f64; 2]> {
    let mut out: Vec<[f64; 2]> = Vec::new();
    let tol = ARC_SAGITTA * shape.circumradius();
    for edge in shape.boundary() {
        match edge {
            Edge::Arc(a) => {
                let step = if tol < a.radius { 2.0 * (1.0 - tol / a.radius).acos() } else { ARC_STEP };
                let n = (a.sweep.abs() / step.min(ARC_STEP)).ceil().max(1.0) as usize;
                let start = (a.from.y - a.center.y).atan2(a.from.x - a.center.x);
                for i in 0..n {
                    let t = start + a.sweep * i as f64 / n as f64;
                    out.push([a.center.x + a.radius * t.cos(), a.center.y + a.radius * t.sin()]);
                }
            }
            e => {
                let p = e.from();
                out.push([p.x, p.y]);
            }
        }
        for spike in shape.spikes() {
            let p = edge.to();
            if (spike.from - p).norm() <= 1e-12 * shape.circumradius() {
                out.push([p.x, p.y]);
                out.push([spike.to.x, spike.to.y]);
            }
        }
    }
    out
}

/// Writes `json` (a packing file's content) of `shape` to `path` as a
/// one-frame GSD file, atomically (a temporary file, then a rename). The
/// box and positions are scaled out by [`overlap_free_scale`] so that the
/// float32 values themselves are overlap-free under the exact predicate.
pub fn write(path: &Path, json: &PackingJson, shape: &Shape) -> Result<()> {
    write_frames(path, json, shape, None)
}

/// One packing a search visited, for a trajectory.
pub struct TrajectoryFrame {
    /// The packing.
    pub packing: Packing,
    /// Cycles of the search so far (all phases).
    pub cycle: u64,
    /// The part of the schedule it was taken in.
    pub phase: Phase,
}

/// The compression of one seed: packings it visited, in order, and the
/// cycles its whole search ran.
pub struct Trajectory {
    /// The frames before the final packing.
    pub frames: Vec<TrajectoryFrame>,
    /// Cycles of the whole search (the final packing's `log/densest/cycle`).
    pub cycles: u64,
}

/// Writes `trajectory`'s frames, then `json`'s packing as the last frame
/// (the frame [`write`] writes alone), to `path` as one GSD file,
/// atomically. Every frame has its own box, rotation and overlap-free
/// scale, its `configuration/step` and `log/densest/cycle` are the
/// search's cycles so far, `log/densest/phase` names the part of the
/// schedule, and `log/densest/phi` is its density; `log/densest/packing_json`
/// is `null` in every frame but the last.
pub fn write_trajectory(
    path: &Path,
    json: &PackingJson,
    shape: &Shape,
    trajectory: &Trajectory,
) -> Result<()> {
    write_frames(path, json, shape, Some(trajectory))
}

/// [`write`] (`trajectory` `None`) or [`write_trajectory`].
fn write_frames(
    path: &Path,
    json: &PackingJson,
    shape: &Shape,
    trajectory: Option<&Trajectory>,
) -> Result<()> {
    let name = path.display().to_string();
    let [a, b] = json.lattice.map(|r| Vec2::new(r[0], r[1]));
    let last =
        PolygonFrame::new([a, b], json.particles.iter().map(|p| (Vec2::new(p.x, p.y), p.theta)), shape)
            .map_err(|e| anyhow!("{name}: {e}"))?;
    let frames = trajectory.map_or(&[][..], |t| &t.frames[..]);
    let visited = frames
        .iter()
        .map(|t| {
            let p = &t.packing;
            let l = p.lattice;
            let lattice = [Vec2::new(l[(0, 0)], l[(1, 0)]), Vec2::new(l[(0, 1)], l[(1, 1)])];
            PolygonFrame::new(lattice, (0..p.len()).map(|i| (p.position(i), p.angle[i])), shape)
                .map_err(|e| anyhow!("{name}: the trajectory's frame at cycle {}: {e}", t.cycle))
        })
        .collect::<Result<Vec<_>>>()?;
    let vertices = display_polygon(shape);
    let type_shape = serde_json::json!({"type": "Polygon", "rounding_radius": 0.0, "vertices": vertices});
    let shape_text = type_shape.to_string();
    if shape_text.len() >= SHAPE_ROW {
        bail!("{name}: the shape's display polygon is too long for a type_shapes row");
    }
    let packing_text = serde_json::to_string(json)?;
    write_atomic_gsd(path, |f| {
        for (k, (frame, t)) in visited.iter().zip(frames).enumerate() {
            if k == 0 {
                write_type_chunks(f, &json.shape.family, &shape_text)?;
            }
            frame.write_chunks(f, t.cycle, t.packing.density(shape.area()))?;
            f.write_scalars("log/densest/cycle", [t.cycle])?;
            f.write_string("log/densest/phase", phase_name(t.phase))?;
            // gsd.hoomd cannot read a frame that lacks a string log chunk
            // another frame has (nor an empty one), so every frame has the
            // packing JSON: `null` before the last one.
            f.write_string("log/densest/packing_json", "null")?;
            f.end_frame()?;
        }
        if visited.is_empty() {
            write_type_chunks(f, &json.shape.family, &shape_text)?;
        }
        let cycles = trajectory.map_or(0, |t| t.cycles);
        last.write_chunks(f, cycles, json.phi)?;
        if trajectory.is_some() {
            f.write_scalars("log/densest/cycle", [cycles])?;
            f.write_string("log/densest/phase", "final")?;
        }
        f.write_string("log/densest/packing_json", &packing_text)?;
        f.end_frame()?;
        Ok(())
    })
}

/// The chunks of the first frame that every later one inherits: the
/// dimensions and the particle type with its shape.
fn write_type_chunks(f: &mut GsdFile, family: &str, shape_text: &str) -> Result<()> {
    f.write_scalars("configuration/dimensions", [2u8])?;
    f.write_arrays("particles/types", [padded::<64>(family)?])?;
    f.write_arrays("particles/type_shapes", [padded::<SHAPE_ROW>(shape_text)?])?;
    Ok(())
}

/// The name of a schedule part in `log/densest/phase`.
fn phase_name(phase: Phase) -> &'static str {
    match phase {
        Phase::Quench => "quench",
        Phase::Main => "main",
        Phase::FineTune => "fine_tune",
        Phase::Polish => "polish",
    }
}

/// One packing as a GSD frame: turned so that its first lattice vector
/// lies along +x, the exact values and the float32 ones scaled out to be
/// overlap-free.
struct PolygonFrame {
    /// The turned lattice vectors (`a` along +x, `b` above it).
    a: Vec2,
    b: Vec2,
    /// The turn applied, radians.
    rotation: f64,
    /// Centroids in the turned box, wrapped to it.
    positions: Vec<[f64; 2]>,
    /// Angles after the turn.
    thetas: Vec<f64>,
    /// The scale of the float32 values, and the overlapping pairs without it.
    scale: f64,
    unscaled_overlaps: usize,
    /// The float32 values at that scale.
    float32: Float32Frame,
}

impl PolygonFrame {
    /// The frame of the packing with lattice vectors `lattice` and
    /// particles `(centroid, angle)`.
    fn new(
        lattice: [Vec2; 2],
        particles: impl Iterator<Item = (Vec2, f64)>,
        shape: &Shape,
    ) -> Result<PolygonFrame> {
        let [mut a, mut b] = lattice;
        if a.perp(&b) < 0.0 {
            std::mem::swap(&mut a, &mut b);
        }
        // Rotate so that a lies along +x; b then has positive y.
        let rotation = -a.y.atan2(a.x);
        let turn = Motion::from_angle(rotation, Vec2::zeros());
        let rot = |v: Vec2| turn.rotate(v);
        let (a, b) = (Vec2::new(a.norm(), 0.0), rot(b));
        let (lx, ly) = (a.x, b.y);
        if !(lx > 0.0 && ly > 0.0) {
            bail!("the packing's lattice has no area");
        }
        let xy = b.x / ly;
        let mut positions = Vec::new();
        let mut thetas = Vec::new();
        for (p, theta) in particles {
            // Fractional coordinates in the rotated box, wrapped to [-1/2, 1/2).
            let q = rot(p);
            let f2 = q.y / ly;
            let f1 = (q.x - f2 * b.x) / lx;
            let (f1, f2) = (f1 - (f1 + 0.5).floor(), f2 - (f2 + 0.5).floor());
            positions.push([f1 * lx + f2 * b.x, f2 * ly]);
            thetas.push(theta + rotation);
        }
        let frame_at = |scale: f64| Float32Frame {
            box_: [scale * lx, scale * ly, 0.0, xy, 0.0, 0.0].map(|v| v as f32),
            position: positions.iter().map(|p| [(scale * p[0]) as f32, (scale * p[1]) as f32, 0.0]).collect(),
            orientation: thetas
                .iter()
                .map(|t| [(t / 2.0).cos() as f32, 0.0, 0.0, (t / 2.0).sin() as f32])
                .collect(),
        };
        let exact = exact_overlaps([a, b], &positions, &thetas, shape);
        let (scale, unscaled_overlaps) =
            overlap_free_scale(exact, |s| overlapping_pairs(shape, &frame_at(s)))?;
        let float32 = frame_at(scale);
        Ok(PolygonFrame { a, b, rotation, positions, thetas, scale, unscaled_overlaps, float32 })
    }

    /// Writes the chunks every frame has its own of: the step, box,
    /// particles and the exact values with density `phi`.
    fn write_chunks(&self, f: &mut GsdFile, step: u64, phi: f64) -> Result<()> {
        let n = u32::try_from(self.positions.len()).map_err(|_| anyhow!("too many particles"))?;
        let (a, b) = (self.a, self.b);
        f.write_scalars("configuration/step", [step])?;
        f.write_scalars("configuration/box", self.float32.box_)?;
        f.write_scalars("particles/N", [n])?;
        f.write_scalars("particles/typeid", self.positions.iter().map(|_| 0u32))?;
        f.write_arrays("particles/position", self.float32.position.iter().copied())?;
        f.write_arrays("particles/orientation", self.float32.orientation.iter().copied())?;
        f.write_arrays("log/densest/box_f64", [[a.x, a.y], [b.x, b.y]])?;
        f.write_arrays("log/densest/position_f64", self.positions.iter().copied())?;
        f.write_scalars("log/densest/theta_f64", self.thetas.iter().copied())?;
        f.write_scalars("log/densest/rotation", [self.rotation])?;
        f.write_scalars("log/densest/scale", [self.scale])?;
        f.write_scalars("log/densest/unscaled_float32_overlaps", [self.unscaled_overlaps as u64])?;
        f.write_scalars("log/densest/phi", [phi])?;
        Ok(())
    }
}

/// Overlapping pairs (each unordered pair of images once) of the exact
/// packing: lattice vectors `lattice`, centroids `positions`, angles
/// `thetas`.
fn exact_overlaps(lattice: [Vec2; 2], positions: &[[f64; 2]], thetas: &[f64], shape: &Shape) -> usize {
    let [a, b] = lattice;
    let matrix = nalgebra::Matrix2::new(a.x, b.x, a.y, b.y);
    let Some(inv) = matrix.try_inverse() else { return usize::MAX };
    let frac = positions.iter().map(|p| densest_asc::wrap_unit(inv * Vec2::new(p[0], p[1]))).collect();
    pairs_overlapping(&Packing { lattice: matrix, frac, angle: thetas.to_vec() }, shape)
}

/// Overlapping pairs (each unordered pair of images once) of the packing a
/// reader of `frame`'s float32 values sees, under the exact predicate.
pub fn overlapping_pairs(shape: &Shape, frame: &Float32Frame) -> usize {
    frame.to_packing().map_or(usize::MAX, |packing| pairs_overlapping(&packing, shape))
}

/// Overlapping pairs of `packing` (each unordered pair of images once).
fn pairs_overlapping(packing: &Packing, shape: &Shape) -> usize {
    let mut count = 0;
    Neighbourhood::new(packing, shape.circumradius()).for_each_pair(|_, _, pose| {
        count += usize::from(overlaps(shape, shape, &pose));
    });
    count
}

/// Steps of the scale search, relative: float32 rounds to 2⁻²⁴.
const SCALE_STEP: f64 = 1.0 / (1u64 << 24) as f64;

/// Largest scale tried (a packing that needs more is refused).
const MAX_SCALE: f64 = 1.0 + 1e-3;

/// Bisection steps between the last failing and the first overlap-free
/// scale.
const SCALE_BISECTIONS: usize = 12;

/// The smallest factor found by which the box and positions are scaled out
/// so that `overlaps(factor)`, the number of overlapping pairs of the
/// float32 values at that factor, is at most `exact`, the number the exact
/// values have (zero for a packing without overlaps): rounding to float32
/// is undone, but an overlap of the packing itself is kept, never scaled
/// away. The factor is 1 when it already is, else the first of
/// `1 + 2^k·2⁻²⁴` (k = 0, 1, ...) that is, narrowed by bisection from the
/// one before (keeping a good end). Also returns the overlapping pairs at
/// factor 1.
pub fn overlap_free_scale(exact: usize, mut overlaps: impl FnMut(f64) -> usize) -> Result<(f64, usize)> {
    let at_one = overlaps(1.0);
    if at_one <= exact {
        return Ok((1.0, at_one));
    }
    let (mut lo, mut hi) = (1.0, 1.0 + SCALE_STEP);
    while overlaps(hi) > exact {
        lo = hi;
        hi = 1.0 + 2.0 * (hi - 1.0);
        if hi > MAX_SCALE {
            bail!("the float32 values overlap ({at_one} pairs) however the box is scaled up to {MAX_SCALE}");
        }
    }
    for _ in 0..SCALE_BISECTIONS {
        let mid = 0.5 * (lo + hi);
        if overlaps(mid) <= exact { hi = mid } else { lo = mid }
    }
    Ok((hi, at_one))
}

/// Writes a HOOMD-schema GSD file through `frames` (which ends each frame
/// it writes) to `path` atomically, as [`write_atomic_with`] does: a
/// symbolic link is written through, a path that is not a regular file is
/// refused, errors name `path`.
fn write_atomic_gsd(path: &Path, frames: impl FnOnce(&mut GsdFile) -> Result<()>) -> Result<()> {
    write_atomic_with(path, |tmp| {
        let version = env!("CARGO_PKG_VERSION");
        let mut f = GsdFile::create(tmp, &format!("densest {version}"), "hoomd", (1, 4))?;
        frames(&mut f)?;
        f.sync_all()?;
        Ok(())
    })
}

/// A string as a null-padded row of `W` bytes (GSD's string-array layout).
fn padded<const W: usize>(text: &str) -> Result<[i8; W]> {
    let bytes = text.as_bytes();
    if bytes.len() >= W {
        bail!("{text:?} is longer than {} bytes", W - 1);
    }
    Ok(std::array::from_fn(|i| if i < bytes.len() { bytes[i] as i8 } else { 0 }))
}
