//! [`Shape`]: a checked, centred boundary with its exact properties and the
//! data the overlap test needs, built in one pass: the outline is checked
//! and centred ([`Outline`]), its properties computed ([`Properties`]), the
//! overlap test's data chosen from them ([`Body`]), and the shape made with
//! every field final.

use crate::edge::{Edge, Segment, Vec2};
use crate::error::ShapeError;
use crate::outline::Outline;
use crate::overlap::{Body, Collider};
use crate::properties::Properties;

/// A hard particle: a closed counter-clockwise boundary of segments and arcs
/// (plus optional spikes), with its area centroid at the origin.
#[derive(Clone, Debug)]
pub struct Shape {
    label: String,
    spikes: Vec<Segment>,
    area: f64,
    properties: Properties,
    /// What the overlap test reads (the boundary among it).
    pub(crate) body: Body,
}

impl Shape {
    /// Checks a boundary against the contract (at most [`crate::MAX_EDGES`]
    /// edges and [`crate::MAX_SPIKES`] spikes; closed, finite, no zero-length
    /// edge, arcs consistent with their circles, simple, counter-clockwise;
    /// spikes attached and pointing outward; finite properties; area not
    /// lost to rounding; circumradius at most [`crate::MAX_SCALE_SPREAD`]
    /// times the shortest edge or spike), shifts it so that its area
    /// centroid is the origin and computes its properties.
    pub fn new(
        label: impl Into<String>,
        boundary: Vec<Edge>,
        spikes: Vec<Segment>,
    ) -> Result<Shape, ShapeError> {
        Shape::build(label.into(), Outline::new(boundary, spikes, None)?)
    }

    /// Like [`Shape::new`] for a polygon that is the union of the given convex
    /// pieces (counter-clockwise vertex lists, in the same frame as the
    /// boundary); the overlap test then works piece by piece.
    pub fn with_convex_pieces(
        label: impl Into<String>,
        boundary: Vec<Edge>,
        pieces: Vec<Vec<Vec2>>,
    ) -> Result<Shape, ShapeError> {
        Shape::build(label.into(), Outline::new(boundary, Vec::new(), Some(pieces))?)
    }

    fn build(label: String, outline: Outline) -> Result<Shape, ShapeError> {
        let properties = Properties::of(&outline)?;
        let Outline { region, spikes, pieces, area, .. } = outline;
        let body = Body::new(region, &spikes, pieces, area, &properties);
        Ok(Shape { label, spikes, area, properties, body })
    }

    /// The same shape under another label.
    pub fn with_label(mut self, label: impl Into<String>) -> Shape {
        self.label = label.into();
        self
    }

    /// A short description (family and parameter, or the file's name).
    pub fn label(&self) -> &str {
        &self.label
    }
    /// Boundary edges in counter-clockwise order, centroid at the origin.
    pub fn boundary(&self) -> &[Edge] {
        self.body.solid.region.boundary()
    }
    /// Spikes (zero-width hard segments), centroid frame.
    pub fn spikes(&self) -> &[Segment] {
        &self.spikes
    }
    /// Every edge, boundary then spikes (spikes as [`Edge::Spike`]).
    pub fn edges(&self) -> impl Iterator<Item = Edge> + '_ {
        self.body.solid.edges.iter().map(|(e, _, _)| *e)
    }
    /// Exact area.
    pub fn area(&self) -> f64 {
        self.area
    }
    /// Exact perimeter of the boundary (spikes not included).
    pub fn perimeter(&self) -> f64 {
        self.properties.perimeter
    }
    /// Largest distance from the centroid to any point of the shape,
    /// spikes included.
    pub fn circumradius(&self) -> f64 {
        self.properties.circumradius
    }
    /// Radius of the largest disk about the centroid inside the shape (zero
    /// when the centroid lies outside it).
    pub fn inradius(&self) -> f64 {
        self.properties.inradius
    }
    /// Whether the shape is convex (spiked shapes never are).
    pub fn is_convex(&self) -> bool {
        self.properties.convex
    }
    /// Whether the shape equals its reflection through the centroid.
    pub fn is_centrally_symmetric(&self) -> bool {
        self.properties.centrally_symmetric
    }
    /// Whether the area centroid, recomputed from the stored boundary, is the
    /// origin (to rounding error).
    pub fn centroid_is_origin(&self) -> bool {
        let m: Vec2 = self.boundary().iter().map(Edge::first_moment_term).sum();
        (m / self.area).norm() <= 1e-12 * self.properties.circumradius
    }

    /// Which overlap method applies.
    pub fn collider(&self) -> &Collider {
        &self.body.collider
    }

    /// Whether `p` (body frame) lies inside the boundary. Exact for points off
    /// the boundary; points on it may go either way.
    pub fn contains(&self, p: Vec2) -> bool {
        self.body.solid.region.contains(p)
    }

    /// Distance from `p` (body frame) to the boundary, spikes not included.
    pub fn boundary_distance(&self, p: Vec2) -> f64 {
        self.body.solid.region.boundary_distance(p)
    }
}
