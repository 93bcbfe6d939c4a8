//! GSD export of a packing (HOOMD schema, via the `hoomd-gsd` crate), so
//! OVITO, HOOMD-blue and the `gsd` Python package open densest packings.
//!
//! GSD's HOOMD schema stores float32 values and a box whose first vector
//! lies along x, so the packing is rotated rigidly (and its lattice vectors
//! swapped if they are left-handed) before writing. The shape goes into
//! `particles/type_shapes` as a polygon, arcs sampled for display only.
//! Beside the float32 chunks the exact f64 values are kept under `log/`:
//! `log/densest/box_f64` (the rotated lattice rows), `position_f64`,
//! `theta_f64`, the rotation applied, and the whole packing JSON.

use crate::input::packing_file::PackingJson;
use anyhow::{Context, Result, anyhow, bail};
use densest_shapes::{Edge, Motion, Shape, Vec2};
use hoomd_gsd::file_layer::GsdFile;
use std::f64::consts::PI;
use std::path::Path;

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

/// Writes `packing` (a packing file's content) of `shape` to `path` as a
/// one-frame GSD file, atomically (a temporary file, then a rename).
pub fn write(path: &Path, json: &PackingJson, shape: &Shape) -> Result<()> {
    let name = path.display().to_string();
    let [mut a, mut b] = json.lattice.map(|r| Vec2::new(r[0], r[1]));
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
        bail!("{name}: the packing's lattice has no area");
    }
    let xy = b.x / ly;
    let mut positions = Vec::new();
    let mut thetas = Vec::new();
    for p in &json.particles {
        // Fractional coordinates in the rotated box, wrapped to [-1/2, 1/2).
        let q = rot(Vec2::new(p.x, p.y));
        let f2 = q.y / ly;
        let f1 = (q.x - f2 * b.x) / lx;
        let (f1, f2) = (f1 - (f1 + 0.5).floor(), f2 - (f2 + 0.5).floor());
        positions.push([f1 * lx + f2 * b.x, f2 * ly]);
        thetas.push(p.theta + rotation);
    }
    let vertices = display_polygon(shape);
    let type_shape = serde_json::json!({"type": "Polygon", "rounding_radius": 0.0, "vertices": vertices});
    let shape_text = type_shape.to_string();
    if shape_text.len() >= SHAPE_ROW {
        bail!("{name}: the shape's display polygon is too long for a type_shapes row");
    }
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).with_context(|| format!("{}: cannot create directory", dir.display()))?;
    let file_name = path.file_name().ok_or_else(|| anyhow!("{name}: not a file path"))?;
    let tmp = dir.join(format!(".{}.tmp{}", file_name.to_string_lossy(), std::process::id()));
    let gsd_err = |e: &dyn std::fmt::Display| anyhow!("{}: {e}", tmp.display());
    {
        let version = env!("CARGO_PKG_VERSION");
        let mut f =
            GsdFile::create(&tmp, &format!("densest {version}"), "hoomd", (1, 4)).map_err(|e| gsd_err(&e))?;
        let n = u32::try_from(positions.len()).map_err(|_| anyhow!("{name}: too many particles"))?;
        let f32s = |v: f64| v as f32;
        f.write_scalars("configuration/step", [0u64]).map_err(|e| gsd_err(&e))?;
        f.write_scalars("configuration/dimensions", [2u8]).map_err(|e| gsd_err(&e))?;
        f.write_scalars("configuration/box", [lx, ly, 1.0, xy, 0.0, 0.0].map(f32s))
            .map_err(|e| gsd_err(&e))?;
        f.write_scalars("particles/N", [n]).map_err(|e| gsd_err(&e))?;
        f.write_arrays("particles/types", [padded::<64>(&json.shape.family)?]).map_err(|e| gsd_err(&e))?;
        f.write_arrays("particles/type_shapes", [padded::<SHAPE_ROW>(&shape_text)?])
            .map_err(|e| gsd_err(&e))?;
        f.write_scalars("particles/typeid", positions.iter().map(|_| 0u32)).map_err(|e| gsd_err(&e))?;
        f.write_arrays("particles/position", positions.iter().map(|p| [f32s(p[0]), f32s(p[1]), 0.0]))
            .map_err(|e| gsd_err(&e))?;
        f.write_arrays(
            "particles/orientation",
            thetas.iter().map(|t| [f32s((t / 2.0).cos()), 0.0, 0.0, f32s((t / 2.0).sin())]),
        )
        .map_err(|e| gsd_err(&e))?;
        f.write_arrays("log/densest/box_f64", [[a.x, a.y], [b.x, b.y]]).map_err(|e| gsd_err(&e))?;
        f.write_arrays("log/densest/position_f64", positions.iter().copied()).map_err(|e| gsd_err(&e))?;
        f.write_scalars("log/densest/theta_f64", thetas.iter().copied()).map_err(|e| gsd_err(&e))?;
        f.write_scalars("log/densest/rotation", [rotation]).map_err(|e| gsd_err(&e))?;
        f.write_scalars("log/densest/phi", [json.phi]).map_err(|e| gsd_err(&e))?;
        f.write_string("log/densest/packing_json", &serde_json::to_string(json)?).map_err(|e| gsd_err(&e))?;
        f.end_frame().map_err(|e| gsd_err(&e))?;
        f.sync_all().map_err(|e| gsd_err(&e))?;
    }
    std::fs::rename(&tmp, path).with_context(|| format!("{name}: cannot rename into place"))?;
    Ok(())
}

/// A string as a null-padded row of `W` bytes (GSD's string-array layout).
fn padded<const W: usize>(text: &str) -> Result<[i8; W]> {
    let bytes = text.as_bytes();
    if bytes.len() >= W {
        bail!("{text:?} is longer than {} bytes", W - 1);
    }
    Ok(std::array::from_fn(|i| if i < bytes.len() { bytes[i] as i8 } else { 0 }))
}
