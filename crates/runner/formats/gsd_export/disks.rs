//! GSD export of a growing-disk packing (`densest billiards --gsd`,
//! `densest convert` of a billiards JSON).
//!
//! The box is the container's periodic cell along its periodic directions
//! (the torus, the strip's width, the hexagon's triangular lattice, `xy`
//! tilted) and the container's extent plus one largest diameter along the
//! others, so that no disk meets another's periodic image across a wall;
//! the origin is the frame's centre. The disks are `Sphere` shapes of their
//! diameter (one type per diameter). As for polygons, the box and positions
//! (not the diameters) are scaled out by the smallest factor found that
//! leaves the float32 values overlap-free — disk pairs under HOOMD's
//! periodic box and disks against the container's walls scaled alike —
//! recorded in `log/densest/scale`; the exact values, the container and the
//! run's JSON are kept under `log/densest/`.

use super::{overlap_free_scale, padded, write_atomic_gsd};
use anyhow::{Result, bail};
use densest_billiards::{Container, Disk, Frame};
use densest_shapes::CONTACT_TOLERANCE;
use hoomd_gsd::file_layer::GsdFile;
use std::path::Path;

/// The float32 values of a disk frame, and where the container's walls lie
/// in its coordinates.
struct DiskFrame {
    /// `[Lx, Ly, 0, xy, 0, 0]`.
    box_: [f32; 6],
    /// Centres.
    position: Vec<[f32; 3]>,
    /// Diameters.
    diameter: Vec<f32>,
    /// The box's scale.
    scale: f64,
    /// The frame centre in container coordinates (subtracted, then scaled).
    centre: [f64; 2],
}

impl DiskFrame {
    /// Overlapping disk pairs (minimum images in the periodic box) and disks
    /// crossing a hard wall, from the float32 values in f64, touching
    /// allowed within [`CONTACT_TOLERANCE`] of the larger radius.
    fn overlaps(&self, container: Container) -> usize {
        let [lx, ly, _, xy, _, _] = self.box_.map(f64::from);
        let frame = Frame { origin: [0.0, 0.0], basis: [[lx, 0.0], [xy * ly, ly]], periodic: [true, true] };
        let p: Vec<[f64; 2]> = self.position.iter().map(|q| [f64::from(q[0]), f64::from(q[1])]).collect();
        let r: Vec<f64> = self.diameter.iter().map(|&d| 0.5 * f64::from(d)).collect();
        let mut count = 0;
        for i in 0..p.len() {
            for j in i + 1..p.len() {
                let d = frame.min_image([p[j][0] - p[i][0], p[j][1] - p[i][1]]);
                let reach = r[i] + r[j] - CONTACT_TOLERANCE * r[i].max(r[j]);
                count += usize::from(d[0] * d[0] + d[1] * d[1] < reach * reach);
            }
        }
        let (s, c) = (self.scale, self.centre);
        for (q, &ri) in p.iter().zip(&r) {
            let inside = ri * (1.0 - CONTACT_TOLERANCE);
            let x = [q[0] + s * c[0], q[1] + s * c[1]];
            let off_wall = container
                .walls()
                .iter()
                .any(|w| w.normal[0] * x[0] + w.normal[1] * x[1] - s * w.offset < inside);
            let off_circle = container.circle_radius().is_some_and(|rc| x[0].hypot(x[1]) > s * rc - inside);
            count += usize::from(off_wall || off_circle);
        }
        count
    }
}

/// Writes the disks of a billiards packing in `container` to `path` as a
/// one-frame GSD file; `json` (the run's JSON) is kept in
/// `log/densest/billiards_json`.
pub fn write_disks(path: &Path, container: Container, disks: &[Disk], phi: f64, json: &str) -> Result<()> {
    write_disk_frames(path, container, disks, phi, json, None)
}

/// One configuration a billiards search visited, for a trajectory.
pub struct DiskTrajectoryFrame {
    /// The disks (centres in the container's frame, radii).
    pub disks: Vec<Disk>,
    /// Their density.
    pub phi: f64,
    /// Collisions of the seed's search so far (all its runs).
    pub collisions: u64,
    /// The run of the seed's search (1: the random start, then the restarts).
    pub run: u64,
}

/// The growth of one seed's disks: configurations it visited, in order,
/// and the collisions of its whole search.
pub struct DiskTrajectory {
    /// The frames before the final packing.
    pub frames: Vec<DiskTrajectoryFrame>,
    /// Collisions of the whole search (the final packing's step).
    pub collisions: u64,
    /// Runs of the whole search.
    pub runs: u64,
}

/// Writes `trajectory`'s frames, then the packing (`disks`, `phi`, `json`)
/// as the last frame (the frame [`write_disks`] writes alone), to `path`
/// as one GSD file. Every frame has its own box, scale, diameters and
/// types; its `configuration/step` and `log/densest/collisions` are the
/// search's collisions so far and `log/densest/run` its run;
/// `log/densest/billiards_json` is `null` in every frame but the last.
pub fn write_disk_trajectory(
    path: &Path,
    container: Container,
    disks: &[Disk],
    phi: f64,
    json: &str,
    trajectory: &DiskTrajectory,
) -> Result<()> {
    write_disk_frames(path, container, disks, phi, json, Some(trajectory))
}

/// [`write_disks`] (`trajectory` `None`) or [`write_disk_trajectory`].
fn write_disk_frames(
    path: &Path,
    container: Container,
    disks: &[Disk],
    phi: f64,
    json: &str,
    trajectory: Option<&DiskTrajectory>,
) -> Result<()> {
    let name = path.display().to_string();
    let last = ExactDisks::new(container, disks).map_err(|e| anyhow::anyhow!("{name}: {e}"))?;
    let frames = trajectory.map_or(&[][..], |t| &t.frames[..]);
    let visited = frames
        .iter()
        .map(|t| {
            ExactDisks::new(container, &t.disks).map_err(|e| {
                anyhow::anyhow!("{name}: the trajectory's frame at {} collisions: {e}", t.collisions)
            })
        })
        .collect::<Result<Vec<_>>>()?;
    write_atomic_gsd(path, |f| {
        f.write_scalars("configuration/dimensions", [2u8])?;
        for (frame, t) in visited.iter().zip(frames) {
            frame.write_chunks(f, t.collisions, t.phi)?;
            f.write_scalars("log/densest/collisions", [t.collisions])?;
            f.write_scalars("log/densest/run", [t.run])?;
            // gsd.hoomd cannot read a frame that lacks a string log chunk
            // another frame has (nor an empty one).
            f.write_string("log/densest/billiards_json", "null")?;
            f.end_frame()?;
        }
        let collisions = trajectory.map_or(0, |t| t.collisions);
        last.write_chunks(f, collisions, phi)?;
        if let Some(t) = trajectory {
            f.write_scalars("log/densest/collisions", [collisions])?;
            f.write_scalars("log/densest/run", [t.runs])?;
        }
        f.write_string("log/densest/billiards_json", json)?;
        f.end_frame()?;
        Ok(())
    })
}

/// One configuration of disks as a GSD frame: the exact values and the
/// float32 ones at their overlap-free scale.
struct ExactDisks {
    container: Container,
    /// `Lx`, `Ly` and the tilt `xy` of the unscaled box.
    lx: f64,
    ly: f64,
    xy: f64,
    /// Centres relative to the frame centre, wrapped into the box.
    positions: Vec<[f64; 2]>,
    radii: Vec<f64>,
    /// Overlapping pairs of the unscaled float32 values.
    unscaled: usize,
    /// The float32 values at the overlap-free scale.
    float32: DiskFrame,
}

impl ExactDisks {
    /// The frame of `disks` in `container`.
    fn new(container: Container, disks: &[Disk]) -> Result<ExactDisks> {
        if disks.is_empty() {
            bail!("the packing holds no disk");
        }
        let frame = container.frame();
        let [a, b] = frame.basis;
        let largest = disks.iter().map(|d| 2.0 * d.r).fold(0.0, f64::max);
        let lx = a[0] + if frame.periodic[0] { 0.0 } else { largest };
        let ly = b[1] + if frame.periodic[1] { 0.0 } else { largest };
        let xy = b[0] / b[1];
        let centre = [frame.origin[0] + 0.5 * (a[0] + b[0]), frame.origin[1] + 0.5 * (a[1] + b[1])];
        let positions: Vec<[f64; 2]> = disks
            .iter()
            .map(|d| {
                let p = frame.wrap([d.x, d.y]);
                let q = [p[0] - centre[0], p[1] - centre[1]];
                // Fractional coordinates in the box, wrapped to [-1/2, 1/2).
                let f2 = q[1] / ly;
                let f1 = (q[0] - f2 * xy * ly) / lx;
                let (f1, f2) = (f1 - (f1 + 0.5).floor(), f2 - (f2 + 0.5).floor());
                [f1 * lx + f2 * xy * ly, f2 * ly]
            })
            .collect();
        let diameter: Vec<f32> = disks.iter().map(|d| (2.0 * d.r) as f32).collect();
        let frame_at = |scale: f64| DiskFrame {
            box_: [scale * lx, scale * ly, 0.0, xy, 0.0, 0.0].map(|v| v as f32),
            position: positions.iter().map(|p| [(scale * p[0]) as f32, (scale * p[1]) as f32, 0.0]).collect(),
            diameter: diameter.clone(),
            scale,
            centre,
        };
        let (scale, unscaled) = overlap_free_scale(0, |s| frame_at(s).overlaps(container))?;
        let radii = disks.iter().map(|d| d.r).collect();
        let float32 = frame_at(scale);
        Ok(ExactDisks { container, lx, ly, xy, positions, radii, unscaled, float32 })
    }

    /// Writes the chunks of one frame but its dimensions: the step, box,
    /// types (one per distinct diameter, in order of first appearance),
    /// disks and the exact values with density `phi`.
    fn write_chunks(&self, f: &mut GsdFile, step: u64, phi: f64) -> Result<()> {
        let out = &self.float32;
        let mut kinds: Vec<f32> = Vec::new();
        let typeid: Vec<u32> = out
            .diameter
            .iter()
            .map(|d| {
                let k = kinds.iter().position(|k| k == d).unwrap_or_else(|| {
                    kinds.push(*d);
                    kinds.len() - 1
                });
                k as u32
            })
            .collect();
        let type_names: Vec<String> = (0..kinds.len())
            .map(|k| if kinds.len() == 1 { "disk".to_string() } else { format!("disk{k}") })
            .collect();
        let shapes: Vec<String> =
            kinds.iter().map(|d| serde_json::json!({"type": "Sphere", "diameter": d}).to_string()).collect();
        let (scale, centre) = (out.scale, out.centre);
        f.write_scalars("configuration/step", [step])?;
        f.write_scalars("configuration/box", out.box_)?;
        f.write_scalars("particles/N", [u32::try_from(self.positions.len())?])?;
        let rows: Vec<[i8; 64]> = type_names.iter().map(|t| padded::<64>(t)).collect::<Result<_>>()?;
        f.write_arrays("particles/types", rows)?;
        let rows: Vec<[i8; 256]> = shapes.iter().map(|t| padded::<256>(t)).collect::<Result<_>>()?;
        f.write_arrays("particles/type_shapes", rows)?;
        f.write_scalars("particles/typeid", typeid.iter().copied())?;
        f.write_arrays("particles/position", out.position.iter().copied())?;
        f.write_scalars("particles/diameter", out.diameter.iter().copied())?;
        f.write_string("log/densest/container", self.container.name())?;
        f.write_scalars("log/densest/box_f64", [self.lx, self.ly, self.xy])?;
        f.write_arrays("log/densest/position_f64", self.positions.iter().copied())?;
        f.write_scalars("log/densest/radius_f64", self.radii.iter().copied())?;
        f.write_arrays("log/densest/container_origin", [[-scale * centre[0], -scale * centre[1]]])?;
        f.write_scalars("log/densest/scale", [scale])?;
        f.write_scalars("log/densest/unscaled_float32_overlaps", [self.unscaled as u64])?;
        f.write_scalars("log/densest/phi", [phi])?;
        Ok(())
    }
}

/// The container, disks and φ of a billiards JSON (`densest billiards
/// --json`, `best.json`: its `best` packing, or a packing object itself);
/// `None` when the text is not one.
pub fn billiards_packing(value: &serde_json::Value) -> Option<Result<(Container, Vec<Disk>, f64)>> {
    let best = if value.get("best").is_some() { &value["best"] } else { value };
    let container = best.get("container")?.as_str()?;
    Some((|| {
        let aspect = best.get("aspect").and_then(|a| a.as_f64());
        let container = crate::formats::containers::parse_container(container, aspect)?;
        let disks = best["disks"]
            .as_array()
            .ok_or_else(|| anyhow::anyhow!("`disks` is not a list"))?
            .iter()
            .enumerate()
            .map(|(i, d)| {
                let num = |k: &str| {
                    d[k].as_f64()
                        .filter(|v| v.is_finite())
                        .ok_or_else(|| anyhow::anyhow!("disks[{i}].{k} is not a finite number"))
                };
                let r = num("r")?;
                if r <= 0.0 {
                    bail!("disks[{i}].r = {r} is not positive");
                }
                Ok(Disk { x: num("x")?, y: num("y")?, r })
            })
            .collect::<Result<Vec<_>>>()?;
        let phi = best["phi"].as_f64().ok_or_else(|| anyhow::anyhow!("`phi` is not a number"))?;
        Ok((container, disks, phi))
    })())
}
