//! Convex polyhedra: built from vertices (the hull computed and validated),
//! with the quantities the overlap test needs precomputed.

pub mod families;
pub(crate) mod hull;
mod properties;

pub use hull::HULL_TOLERANCE;

use crate::Vec3;
use crate::error::SolidError;

/// An edge as the separating-axis test sees it: a vertex, the edge vector,
/// and the normals of its two faces, whose great-circle arc is the edge's
/// image on the Gauss map.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct EdgeArc {
    /// One end of the edge.
    pub start: Vec3,
    /// The other end minus `start`.
    pub vector: Vec3,
    /// The normal of one face at the edge.
    pub first: Vec3,
    /// The normal of the other face.
    pub second: Vec3,
    /// second × first (along the edge).
    pub second_x_first: Vec3,
}

/// A convex polyhedron with its volume centroid at the origin.
///
/// Faces are the hull's planar polygons (coplanar triangles merged), each a
/// list of vertex indices counter-clockwise seen from outside. The face
/// normals and offsets, the edges with their faces' normals and the vertex
/// graph are precomputed so that the overlap test never allocates.
#[derive(Clone, Debug, PartialEq)]
pub struct Polyhedron {
    vertices: Vec<Vec3>,
    faces: Vec<Vec<usize>>,
    normals: Vec<Vec3>,
    offsets: Vec<f64>,
    edges: Vec<[usize; 2]>,
    arcs: Vec<EdgeArc>,
    graph: Vec<usize>,
    volume: f64,
    surface_area: f64,
    circumradius: f64,
    inradius: f64,
    centrally_symmetric: bool,
}

impl Polyhedron {
    /// The convex polyhedron with these vertices, translated so that its
    /// volume centroid is at the origin (the scale is kept).
    ///
    /// Refused: fewer than four points, a non-finite coordinate, two points
    /// within [`HULL_TOLERANCE`] times the size of each other, all points in
    /// one plane, or a point that is not a corner of the hull.
    ///
    /// # Example
    /// ```
    /// use densest_solids::Polyhedron;
    /// let cube: Vec<[f64; 3]> = (0..8)
    ///     .map(|i| [(i & 1) as f64, (i >> 1 & 1) as f64, (i >> 2) as f64])
    ///     .collect();
    /// let p = Polyhedron::from_vertices(&cube).unwrap();
    /// assert_eq!(p.faces().len(), 6);
    /// assert!((p.volume() - 1.0).abs() < 1e-15);
    /// ```
    pub fn from_vertices(vertices: &[[f64; 3]]) -> Result<Self, SolidError> {
        let points: Vec<Vec3> = vertices.iter().map(|v| Vec3::from(*v)).collect();
        Self::from_points(points)
    }

    /// [`Polyhedron::from_vertices`] for vectors.
    pub(crate) fn from_points(points: Vec<Vec3>) -> Result<Self, SolidError> {
        let faces = hull::convex_hull(&points)?;
        Ok(properties::build(points, faces))
    }

    /// The same polyhedron scaled to unit circumradius.
    pub(crate) fn unit_circumradius(points: Vec<Vec3>) -> Result<Self, SolidError> {
        let polyhedron = Self::from_points(points)?;
        let scale = 1.0 / polyhedron.circumradius;
        Self::from_points(polyhedron.vertices.iter().map(|v| v * scale).collect())
    }

    /// The vertices, centroid at the origin.
    pub fn vertices(&self) -> &[Vec3] {
        &self.vertices
    }

    /// The faces: vertex indices, counter-clockwise seen from outside.
    pub fn faces(&self) -> &[Vec<usize>] {
        &self.faces
    }

    /// The outward unit normal of each face.
    pub fn face_normals(&self) -> &[Vec3] {
        &self.normals
    }

    /// The distance of each face's plane from the centroid.
    pub fn face_offsets(&self) -> &[f64] {
        &self.offsets
    }

    /// The edges, each as two vertex indices (smaller first).
    pub fn edges(&self) -> &[[usize; 2]] {
        &self.edges
    }

    /// The edges with their faces' normals, for the separating-axis test.
    pub(crate) fn arcs(&self) -> &[EdgeArc] {
        &self.arcs
    }

    /// The enclosed volume.
    pub fn volume(&self) -> f64 {
        self.volume
    }

    /// The total area of the faces.
    pub fn surface_area(&self) -> f64 {
        self.surface_area
    }

    /// The largest distance of a vertex from the centroid.
    pub fn circumradius(&self) -> f64 {
        self.circumradius
    }

    /// The radius of the largest ball about the centroid inside the solid.
    pub fn inradius(&self) -> f64 {
        self.inradius
    }

    /// Whether −v is a vertex for every vertex v (within the hull tolerance).
    pub fn is_centrally_symmetric(&self) -> bool {
        self.centrally_symmetric
    }

    /// The support point: a vertex maximising `n · v`.
    #[inline]
    pub fn support_point(&self, n: &Vec3) -> Vec3 {
        let mut best = self.vertices[0];
        let mut height = best.dot(n);
        for v in &self.vertices[1..] {
            let h = v.dot(n);
            if h > height {
                height = h;
                best = *v;
            }
        }
        best
    }

    /// The index of a vertex maximising `n · v`, by climbing the vertex
    /// graph from `start`: on a convex polytope a vertex that no neighbour
    /// improves on is a global maximum.
    #[inline]
    pub(crate) fn climb(&self, n: &Vec3, start: usize) -> usize {
        let mut best = start;
        let mut height = self.vertices[best].dot(n);
        loop {
            let here = best;
            for &j in &self.graph[self.graph[here]..self.graph[here + 1]] {
                let h = self.vertices[j].dot(n);
                if h > height {
                    height = h;
                    best = j;
                }
            }
            if best == here {
                return best;
            }
        }
    }

    /// How far `p` lies inside: the smallest distance from it to a face
    /// plane, negative outside.
    #[inline]
    pub(crate) fn depth(&self, p: &Vec3) -> f64 {
        self.normals
            .iter()
            .zip(&self.offsets)
            .map(|(n, offset)| offset - n.dot(p))
            .fold(f64::INFINITY, f64::min)
    }

    /// The lowest and highest value of `n · v` over the vertices.
    #[inline]
    pub(crate) fn extent(&self, n: &Vec3) -> (f64, f64) {
        let mut low = f64::INFINITY;
        let mut high = f64::NEG_INFINITY;
        for v in &self.vertices {
            let h = v.dot(n);
            low = low.min(h);
            high = high.max(h);
        }
        (low, high)
    }
}

#[cfg(test)]
mod tests {
    use super::families::Archimedean;
    use crate::Vec3;

    /// Climbing the vertex graph reaches the scan's maximum from every start.
    #[test]
    fn climbing_finds_the_support_vertex() {
        for solid in [Archimedean::TruncatedIcosahedron, Archimedean::SnubDodecahedron, Archimedean::SnubCube]
        {
            let p = solid.polyhedron();
            for k in 0..200 {
                let t = k as f64 * 0.731;
                let n = Vec3::new(t.sin() * (2.0 * t).cos(), t.cos(), (3.0 * t).sin() - 0.2);
                let best = p.support_point(&n).dot(&n);
                for start in 0..p.vertices().len() {
                    assert_eq!(p.vertices()[p.climb(&n, start)].dot(&n), best, "{solid:?} from {start}");
                }
            }
        }
    }
}
