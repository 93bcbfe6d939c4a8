//! The packing JSON format (DESIGN §5): self-contained, so anyone can
//! re-check a packing with nothing but the file.

use crate::formats::shape_file::{EdgeSpec, edge_from_spec, edge_to_spec};
use anyhow::{Result, anyhow, bail};
use densest_asc::{Packing, Structure, StructureTolerances, structure};
use densest_shapes::{CONTACT_TOLERANCE, Edge, Shape, Vec2};
use nalgebra::Matrix2;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// One particle: centroid and angle.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParticleJson {
    /// Centroid x.
    pub x: f64,
    /// Centroid y.
    pub y: f64,
    /// Angle, radians.
    pub theta: f64,
}

/// The shape as stored in a packing file.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShapeJson {
    /// Family name (or `custom`).
    pub family: String,
    /// Family parameters.
    pub params: serde_json::Map<String, serde_json::Value>,
    /// Exact area.
    pub area: f64,
    /// Boundary edges then spikes, body frame.
    pub edges: Vec<EdgeSpec>,
}

impl ShapeJson {
    /// The stored form of `shape`, of family `family` with `params`.
    pub fn new(shape: &Shape, family: &str, params: &[(String, f64)]) -> ShapeJson {
        ShapeJson {
            family: family.to_string(),
            params: params.iter().map(|(k, v)| (k.clone(), serde_json::json!(v))).collect(),
            area: shape.area(),
            edges: shape.edges().map(|e| edge_to_spec(&e)).collect(),
        }
    }

    /// Rebuilds the shape from the stored edges (checked like any custom
    /// shape; `name` names the file in errors).
    pub fn to_shape(&self, name: &str) -> Result<Shape> {
        let mut boundary = Vec::new();
        let mut spikes = Vec::new();
        for spec in &self.edges {
            match edge_from_spec(spec) {
                Edge::Spike(s) => spikes.push(s),
                e => boundary.push(e),
            }
        }
        Shape::new(self.family.clone(), boundary, spikes).map_err(|e| anyhow!("{name}: shape.edges: {e}"))
    }
}

/// How the edges of one shape differ from another's.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EdgeDifference {
    /// The shapes have these many edges (spikes included).
    Count(usize, usize),
    /// Edge `k` (in boundary order, then the spikes) differs.
    Edge(usize),
}

/// Where the edges of `a` differ from those of `b` by more than 1e-9 of
/// `b`'s circumradius (ends, length and first moment), or `None` when they
/// are the same edges in the same order.
pub fn edge_difference(a: &Shape, b: &Shape) -> Option<EdgeDifference> {
    let (ea, eb): (Vec<_>, Vec<_>) = (a.edges().collect(), b.edges().collect());
    if ea.len() != eb.len() {
        return Some(EdgeDifference::Count(ea.len(), eb.len()));
    }
    let tol = 1e-9 * b.circumradius();
    let near = |p: Vec2, q: Vec2| (p - q).norm() <= tol;
    ea.iter()
        .zip(&eb)
        .position(|(e, f)| {
            !(near(e.from(), f.from())
                && near(e.to(), f.to())
                && (e.length() - f.length()).abs() <= tol
                && near(e.first_moment_term(), f.first_moment_term()))
        })
        .map(EdgeDifference::Edge)
}

/// What a packing is ([`densest_asc::structure`] with the default
/// tolerances), as stored in a packing file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StructureJson {
    /// Particles in the smallest cell that generates the same packing.
    pub primitive_basis: usize,
    /// Plane group of the set of placed shapes (`p1`, `p2`, `pg`, `p2gg`, ...).
    pub group: String,
    /// Whether the packing is invariant under a point inversion.
    pub centrally_symmetric_basis: bool,
    /// Whether the shape is convex.
    pub convex: bool,
    /// Whether the shape equals its point reflection.
    pub centrally_symmetric_particle: bool,
    /// Mean number of contacts per particle.
    pub contacts_per_particle: f64,
    /// Particles touching fewer than three others.
    pub rattlers: usize,
    /// Whether the polishing linear program proves the packing jammed to
    /// first order.
    pub certified: bool,
    /// That linear program's optimum (0 when jammed; `null` if it could not
    /// be solved).
    pub residual: Option<f64>,
}

impl StructureJson {
    /// The structure of a packing of `shape`.
    pub fn of(shape: &Shape, packing: &Packing) -> StructureJson {
        StructureJson::from(&structure(shape, packing, &StructureTolerances::default()))
    }
}

impl From<&Structure> for StructureJson {
    fn from(s: &Structure) -> StructureJson {
        StructureJson {
            primitive_basis: s.primitive_basis,
            group: s.group.name().to_string(),
            centrally_symmetric_basis: s.centrally_symmetric_basis,
            convex: s.convex,
            centrally_symmetric_particle: s.centrally_symmetric_particle,
            contacts_per_particle: s.contacts_per_particle,
            rattlers: s.rattlers,
            certified: s.certified,
            residual: Some(s.residual).filter(|r| r.is_finite()),
        }
    }
}

/// The `format` of a packing file.
pub const FORMAT: &str = "densest-packing";

/// The version of the packing-file format this build writes and the
/// newest it reads (docs/FILES.md).
pub const FORMAT_VERSION: u32 = 1;

/// A packing file (docs/FILES.md documents every field). Keys it does not
/// know are kept in [`PackingJson::extra`] and written back.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct PackingJson {
    /// Always [`FORMAT`] (absent in files written before it was stored).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub format: Option<String>,
    /// The format's version, [`FORMAT_VERSION`] (absent in older files).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub format_version: Option<u32>,
    /// Version of `densest` that wrote the file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub densest_version: Option<String>,
    /// Packing fraction.
    pub phi: f64,
    /// Seed that produced it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
    /// Particles per cell.
    pub basis: usize,
    /// Rows are λ1 and λ2.
    pub lattice: [[f64; 2]; 2],
    /// Particles.
    pub particles: Vec<ParticleJson>,
    /// The shape.
    pub shape: ShapeJson,
    /// What the packing is (absent in files written before it was stored).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub structure: Option<StructureJson>,
    /// Set when the run was stopped before it finished.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub interrupted: bool,
    /// The settings of the run that found the packing (basis sizes, seeds,
    /// schedule), when the command records them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub settings: Option<serde_json::Value>,
    /// Keys this version does not know (a user's `note`, fields of a newer
    /// minor version), kept as they were.
    #[serde(flatten)]
    pub extra: serde_json::Map<String, serde_json::Value>,
}

impl PackingJson {
    /// Describes a packing of `shape`, with its structure.
    pub fn new(
        packing: &Packing,
        shape: &Shape,
        family: &str,
        params: &[(String, f64)],
        seed: Option<u64>,
    ) -> PackingJson {
        let l = packing.lattice;
        PackingJson {
            format: Some(FORMAT.to_string()),
            format_version: Some(FORMAT_VERSION),
            densest_version: Some(env!("CARGO_PKG_VERSION").to_string()),
            phi: packing.density(shape.area()),
            seed,
            basis: packing.len(),
            lattice: [[l[(0, 0)], l[(1, 0)]], [l[(0, 1)], l[(1, 1)]]],
            particles: (0..packing.len())
                .map(|i| {
                    let p = packing.position(i);
                    ParticleJson { x: p.x, y: p.y, theta: packing.angle[i] }
                })
                .collect(),
            shape: ShapeJson::new(shape, family, params),
            structure: Some(StructureJson::of(shape, packing)),
            interrupted: false,
            settings: None,
            extra: serde_json::Map::new(),
        }
    }

    /// Rebuilds the shape from the stored edges (checked like any custom
    /// shape) and the packing from the stored lattice and particles.
    pub fn to_packing(&self, name: &str) -> Result<(Shape, Packing)> {
        let shape = self.shape.to_shape(name)?;
        let [a, b] = self.lattice;
        if a.iter().chain(b.iter()).any(|x| !x.is_finite()) {
            bail!("{name}: lattice has a number that is not finite");
        }
        let lattice = Matrix2::new(a[0], b[0], a[1], b[1]);
        let squares = [a[0] * a[0] + a[1] * a[1], b[0] * b[0] + b[1] * b[1], lattice.determinant()];
        if squares.iter().any(|x| !x.is_finite()) {
            let most = a.iter().chain(b.iter()).fold(0.0f64, |m, x| m.max(x.abs()));
            bail!("{name}: lattice: a number as large as {most:e} makes the cell's area overflow f64");
        }
        let inv = lattice.try_inverse().filter(|_| lattice.determinant().abs() > 0.0);
        let Some(inv) = inv else { bail!("{name}: lattice vectors are parallel (zero cell area)") };
        if self.particles.is_empty() {
            bail!("{name}: particles: the cell holds no particle");
        }
        if self.particles.len() != self.basis {
            bail!("{name}: basis = {} but {} particles are listed", self.basis, self.particles.len());
        }
        let phi = self.particles.len() as f64 * shape.area() / lattice.determinant().abs();
        if phi > 1.0 + MAX_DENSITY_EXCESS {
            bail!("{name}: {}", DensityAboveOne(phi));
        }
        let mut frac = Vec::new();
        let mut angle = Vec::new();
        for (i, p) in self.particles.iter().enumerate() {
            for (key, v) in [("x", p.x), ("y", p.y), ("theta", p.theta)] {
                if !v.is_finite() {
                    bail!("{name}: particles[{i}].{key} = {v}: not a finite number");
                }
            }
            frac.push(densest_asc::wrap_unit(inv * Vec2::new(p.x, p.y)));
            angle.push(p.theta);
        }
        // The stored centroid frame must be the shape's own: rebuilding
        // re-centres it, so a shifted boundary would move every particle.
        let first = self.shape.edges.first().map(|e| edge_from_spec(e).from());
        let rebuilt = shape.boundary().first().map(|e| e.from());
        if let (Some(p), Some(q)) = (first, rebuilt)
            && (p - q).norm() > 1e-9 * shape.circumradius()
        {
            bail!("{name}: shape.edges are not centred on the area centroid (off by {:.3e})", (p - q).norm());
        }
        let packing = Packing { lattice, frac, angle };
        let images = images_within_reach(&packing, 2.0 * shape.circumradius());
        if images.is_nan() || images > MAX_IMAGES {
            bail!(
                "{name}: lattice: the cell is nearly degenerate: about {images:.1e} periodic images lie within \
                 two circumradii of a particle (at most {MAX_IMAGES:.0e}), so the particles must overlap their images"
            );
        }
        Ok((shape, packing))
    }
}

/// Rounding of a coordinate read from a file and carried through the
/// fractional coordinates into a pair's offset, in units in the last place
/// of the largest coordinate: a few roundings of each end of the offset.
const ROUNDING_ULPS: f64 = 4.0;

/// The rounding of a pair's offset in a packing whose coordinates reach
/// `extent` (largest lattice or position coordinate), relative to the
/// circumradius.
fn rounding(extent: f64, circumradius: f64) -> f64 {
    ROUNDING_ULPS * f64::EPSILON * extent / circumradius
}

/// Largest absolute coordinate of the lattice vectors and the particles.
fn extent(packing: &Packing) -> f64 {
    let lattice = packing.lattice.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    (0..packing.len()).map(|i| packing.position(i)).fold(lattice, |m, c| m.max(c.x.abs()).max(c.y.abs()))
}

/// Refuses a packing whose coordinates are too large for f64 to decide
/// overlap at [`CONTACT_TOLERANCE`] (`name` names the file): the search keeps its contacts within
/// half of it, so the re-check holds while the rounding of the file's
/// coordinates stays below the other half.
pub fn check_decidable(name: &str, shape: &Shape, packing: &Packing) -> Result<()> {
    let (extent, radius) = (extent(packing), shape.circumradius());
    let error = rounding(extent, radius);
    if error.is_nan() || error > 0.5 * CONTACT_TOLERANCE {
        let most = 0.5 * CONTACT_TOLERANCE / rounding(1.0, 1.0);
        bail!(
            "{name}: coordinates reach {extent:.3e} ({:.3e} circumradii), where f64 rounds a pair's offset by about \
             {error:.1e} circumradii, more than half the touching tolerance ({CONTACT_TOLERANCE:e} of the \
             circumradius), so overlap cannot be decided; densest reads coordinates up to {most:.0} circumradii",
            extent / radius
        );
    }
    Ok(())
}

/// How far above 1 the density of a packing may be before it is refused
/// as overlapping without a pair test: the rounding of N × area / |det Λ|.
pub const MAX_DENSITY_EXCESS: f64 = 1e-12;

/// The reason a density above 1 is refused: the particles would cover more
/// than the cell, so some must overlap.
#[derive(Debug, Clone, Copy)]
pub struct DensityAboveOne(pub f64);

impl std::fmt::Display for DensityAboveOne {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "density (particles × area / cell area) = {:.6}: above 1, so the particles overlap (no pair was tested)",
            self.0
        )
    }
}

/// Most periodic images within reach of a particle that a packing file may
/// make the overlap checks visit (a dense packing has a few dozen).
pub const MAX_IMAGES: f64 = 1e6;

/// An upper bound on the number of lattice points within `reach` of the
/// origin, from the reduced basis: rows of points lie at least the cell's
/// smallest height apart, and points in a row at least that far too.
fn images_within_reach(packing: &Packing, reach: f64) -> f64 {
    let mut reduced = packing.clone();
    reduced.reduce();
    let longest = reduced.lattice.column(0).norm().max(reduced.lattice.column(1).norm());
    let height = reduced.lattice.determinant().abs() / longest;
    (2.0 * reach / height + 1.0).powi(2)
}

/// A packing file's JSON text (`path` names it in errors), refused when it
/// states another format or a newer version.
pub fn from_text(text: &str, path: &Path) -> Result<PackingJson> {
    let json: PackingJson = serde_json::from_str(text).map_err(|e| anyhow!("{}: {e}", path.display()))?;
    if let Some(format) = json.format.as_deref().filter(|f| *f != FORMAT) {
        bail!("{}: format = {format:?}: not a densest packing file (expected {FORMAT:?})", path.display());
    }
    if let Some(v) = json.format_version.filter(|&v| v > FORMAT_VERSION) {
        bail!(
            "{}: format_version = {v}: written by a newer densest (this one reads versions up to {FORMAT_VERSION})",
            path.display()
        );
    }
    Ok(json)
}

#[cfg(test)]
mod tests {
    use super::*;
    use densest_shapes::families;

    #[test]
    fn the_structure_is_stored_and_an_older_file_without_it_reads() {
        let square = families::fat_cross(1.0).unwrap();
        let lattice = Matrix2::new(2.0, 0.0, 0.0, 2.0);
        let one = Packing { lattice, frac: vec![Vec2::new(0.5, 0.5)], angle: vec![0.0] };
        let four = densest_asc::supercells(&one, 4).swap_remove(0);
        let json = PackingJson::new(&four, &square, "fat_cross", &[("w".into(), 1.0)], Some(1));
        let s = json.structure.clone().unwrap();
        assert_eq!((json.basis, s.primitive_basis, s.group.as_str()), (4, 1, "p4m"));
        assert!(s.certified && s.convex && s.centrally_symmetric_particle);
        let text = serde_json::to_string(&json).unwrap();
        let back: PackingJson = serde_json::from_str(&text).unwrap();
        assert_eq!(back.structure, Some(s));
        let mut old: serde_json::Value = serde_json::from_str(&text).unwrap();
        old.as_object_mut().unwrap().remove("structure");
        let old: PackingJson = serde_json::from_value(old).unwrap();
        assert!(old.structure.is_none());
        old.to_packing("old").unwrap();
    }

    #[test]
    fn the_format_is_stated_and_unknown_keys_are_kept() {
        let square = families::fat_cross(1.0).unwrap();
        let one = Packing {
            lattice: Matrix2::new(2.0, 0.0, 0.0, 2.0),
            frac: vec![Vec2::zeros()],
            angle: vec![0.0],
        };
        let json = PackingJson::new(&one, &square, "fat_cross", &[("w".into(), 1.0)], None);
        let mut value = serde_json::to_value(&json).unwrap();
        assert_eq!(value["format"], FORMAT);
        assert_eq!(value["format_version"], FORMAT_VERSION);
        assert_eq!(value["densest_version"], env!("CARGO_PKG_VERSION"));
        value["note"] = serde_json::json!("from the lab notebook, p. 12");
        let back: PackingJson = serde_json::from_value(value.clone()).unwrap();
        assert_eq!(back.extra["note"], "from the lab notebook, p. 12");
        assert_eq!(serde_json::to_value(&back).unwrap(), value, "written back unchanged");
        back.to_packing("noted").unwrap();
    }
}
