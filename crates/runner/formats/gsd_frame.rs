//! GSD frames (HOOMD schema) read as packings: a file densest wrote gives
//! back its exact packing (`log/densest/packing_json`); any other 2D frame
//! is read from its float32 box, positions and orientations (the shape then
//! comes from the run that starts from it: `hoomd-gsd` reads string arrays
//! only at a width known when compiling, so `particles/type_shapes` of
//! other writers is not read).
//!
//! [`Float32Frame`] is also what the GSD writer checks: the packing exactly
//! as a reader of the float32 chunks sees it (HOOMD, freud, OVITO).

use crate::formats::packing_json::PackingJson;
use anyhow::{Context, Result, anyhow, bail};
use densest_asc::Packing;
use densest_shapes::Vec2;
use hoomd_gsd::file_layer::{GsdFile, Mode};
use nalgebra::Matrix2;
use std::io::Read;
use std::path::Path;

/// The first eight bytes of every GSD file.
const MAGIC: [u8; 8] = 0x65df_65df_65df_65df_u64.to_le_bytes();

/// Whether the file on the disk is a GSD file (by its magic number).
pub fn is_gsd(path: &Path) -> bool {
    let mut head = [0u8; 8];
    std::fs::File::open(path).and_then(|mut f| f.read_exact(&mut head)).is_ok() && head == MAGIC
}

/// The float32 configuration of a 2D frame: HOOMD's box
/// `[Lx, Ly, Lz, xy, xz, yz]`, positions and orientation quaternions.
#[derive(Debug, Clone, PartialEq)]
pub struct Float32Frame {
    /// `configuration/box`.
    pub box_: [f32; 6],
    /// `particles/position`.
    pub position: Vec<[f32; 3]>,
    /// `particles/orientation` (`w, x, y, z`; a turn θ about z is
    /// `(cos θ/2, 0, 0, sin θ/2)`).
    pub orientation: Vec<[f32; 4]>,
}

impl Float32Frame {
    /// The lattice of the box: columns `(Lx, 0)` and `(xy·Ly, Ly)`, in f64.
    pub fn lattice(&self) -> Matrix2<f64> {
        let [lx, ly, _, xy, _, _] = self.box_.map(f64::from);
        Matrix2::new(lx, xy * ly, 0.0, ly)
    }

    /// The angle of each particle about z, `2·atan2(z, w)`, in f64.
    pub fn angles(&self) -> Vec<f64> {
        self.orientation.iter().map(|q| 2.0 * f64::from(q[3]).atan2(f64::from(q[0]))).collect()
    }

    /// The periodic packing these values describe (positions taken as the
    /// particles' centroids), computed in f64 from the float32 values.
    pub fn to_packing(&self) -> Result<Packing> {
        let lattice = self.lattice();
        let inv = lattice
            .try_inverse()
            .filter(|_| lattice.determinant().abs() > 0.0)
            .ok_or_else(|| anyhow!("configuration/box has no area"))?;
        let frac = self
            .position
            .iter()
            .map(|p| densest_asc::wrap_unit(inv * Vec2::new(f64::from(p[0]), f64::from(p[1]))))
            .collect();
        Ok(Packing { lattice, frac, angle: self.angles() })
    }
}

/// Reads one chunk of `frame`, falling back to frame 0 as the HOOMD schema
/// says for chunks a frame leaves out.
fn scalars<T: hoomd_gsd::file_layer::Type>(f: &GsdFile, frame: u64, name: &str) -> Result<Vec<T>> {
    let at = if f.find_chunk(frame, name).is_some() { frame } else { 0 };
    Ok(f.iter_scalars(at, name).map_err(|e| anyhow!("{e}"))?.collect())
}

/// Like [`scalars`] for an `N × M` chunk.
fn arrays<T: hoomd_gsd::file_layer::Type, const M: usize>(
    f: &GsdFile,
    frame: u64,
    name: &str,
) -> Result<Vec<[T; M]>> {
    let at = if f.find_chunk(frame, name).is_some() { frame } else { 0 };
    Ok(f.iter_arrays(at, name).map_err(|e| anyhow!("{e}"))?.collect())
}

/// Reads the float32 configuration of `frame` (orientations default to the
/// identity when the frame has none, as in HOOMD).
pub fn float32_frame(f: &GsdFile, frame: u64) -> Result<Float32Frame> {
    let box_: Vec<f32> = scalars(f, frame, "configuration/box")?;
    let box_: [f32; 6] = box_.try_into().map_err(|_| anyhow!("configuration/box does not hold 6 numbers"))?;
    let dims: Vec<u8> = scalars(f, frame, "configuration/dimensions").unwrap_or_else(|_| vec![3]);
    if dims != [2] && box_[2] != 0.0 {
        bail!("the frame is not two-dimensional (configuration/dimensions is not 2 and Lz is not 0)");
    }
    if box_[4] != 0.0 || box_[5] != 0.0 {
        bail!("the box is tilted out of the plane (xz or yz is not 0)");
    }
    for (k, v) in ["Lx", "Ly", "Lz", "xy", "xz", "yz"].iter().zip(box_) {
        if !v.is_finite() {
            bail!("configuration/box: {k} = {v}: not a finite number");
        }
    }
    // HOOMD's schema: a frame without particles/N holds no particle.
    let n: Vec<u32> = scalars(f, frame, "particles/N").unwrap_or_default();
    let n = n.first().copied().unwrap_or(0) as usize;
    if n == 0 {
        bail!("the frame holds no particle (particles/N is 0 or absent)");
    }
    let position: Vec<[f32; 3]> = arrays(f, frame, "particles/position")?;
    if position.len() != n {
        bail!("particles/position holds {} rows but particles/N is {n}", position.len());
    }
    let orientation: Vec<[f32; 4]> =
        arrays(f, frame, "particles/orientation").unwrap_or_else(|_| vec![[1.0, 0.0, 0.0, 0.0]; n]);
    if orientation.len() != n {
        bail!("particles/orientation holds {} rows but particles/N is {n}", orientation.len());
    }
    for (i, p) in position.iter().enumerate() {
        if let Some(v) = p.iter().find(|v| !v.is_finite()) {
            bail!("particles/position[{i}] = {p:?}: {v} is not a finite number");
        }
    }
    for (i, q) in orientation.iter().enumerate() {
        let norm2: f32 = q.iter().map(|v| v * v).sum();
        if !norm2.is_finite() {
            bail!("particles/orientation[{i}] = {q:?}: not a finite quaternion");
        }
        // A turn about z is (cos θ/2, 0, 0, sin θ/2): the angle is read
        // from w and z, which must not both vanish.
        if q[0] == 0.0 && q[3] == 0.0 {
            bail!("particles/orientation[{i}] = {q:?}: no turn about z (w and z are both 0)");
        }
    }
    Ok(Float32Frame { box_, position, orientation })
}

/// What the last frame of a GSD file holds.
pub enum GsdPacking {
    /// The exact packing densest stored beside the float32 values
    /// (`log/densest/packing_json`).
    Exact(Box<PackingJson>),
    /// Only the float32 configuration (a file another program wrote): the
    /// positions are taken as the particles' area centroids and the shape
    /// must come from elsewhere.
    Float32(Float32Frame),
}

/// Reads the last frame of a GSD file.
pub fn read(path: &Path) -> Result<GsdPacking> {
    let name = path.display().to_string();
    let f = GsdFile::open(path, Mode::Read).map_err(|e| anyhow!("{name}: not a readable GSD file: {e}"))?;
    let frames = f.n_frames();
    if frames == 0 {
        bail!("{name}: the GSD file holds no frame");
    }
    let frame = frames - 1;
    if f.find_chunk(frame, "log/densest/packing_json").is_some() {
        let text = f.read_string(frame, "log/densest/packing_json").map_err(|e| anyhow!("{name}: {e}"))?;
        let json =
            serde_json::from_str(&text).map_err(|e| anyhow!("{name}: log/densest/packing_json: {e}"))?;
        return Ok(GsdPacking::Exact(Box::new(json)));
    }
    let frame32 = float32_frame(&f, frame).with_context(|| format!("{name}: frame {frame}"))?;
    let typeid: Vec<u32> = scalars(&f, frame, "particles/typeid").unwrap_or_default();
    if let Some((i, t)) = typeid.iter().enumerate().find(|&(_, &t)| t != 0) {
        bail!(
            "{name}: frame {frame}: particles/typeid[{i}] = {t}: more than one particle type (densest packs one shape)"
        );
    }
    Ok(GsdPacking::Float32(frame32))
}
