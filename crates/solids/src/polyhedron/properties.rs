//! Volume, centroid, areas, radii and symmetry of a hull, in closed form
//! (exact sums over the faces of the given vertices).

use super::hull::{HULL_TOLERANCE, newell};
use super::{EdgeArc, Polyhedron};
use crate::Vec3;

/// The polyhedron of a validated hull, recentred on its volume centroid.
pub(super) fn build(points: Vec<Vec3>, faces: Vec<Vec<usize>>) -> Polyhedron {
    let reference = points.iter().sum::<Vec3>() / points.len() as f64;
    let mut volume = 0.0;
    let mut moment = Vec3::zeros();
    for face in &faces {
        let p0 = points[face[0]] - reference;
        for k in 1..face.len() - 1 {
            let (p1, p2) = (points[face[k]] - reference, points[face[k + 1]] - reference);
            let v = p0.dot(&p1.cross(&p2)) / 6.0;
            volume += v;
            moment += v * (p0 + p1 + p2) / 4.0;
        }
    }
    let centroid = reference + moment / volume;
    let vertices: Vec<Vec3> = points.iter().map(|p| p - centroid).collect();

    let mut normals = Vec::with_capacity(faces.len());
    let mut offsets = Vec::with_capacity(faces.len());
    let mut surface_area = 0.0;
    for face in &faces {
        let twice_area = newell(&vertices, face);
        surface_area += twice_area.norm() / 2.0;
        let normal = twice_area.normalize();
        let centre = face.iter().map(|&i| vertices[i]).sum::<Vec3>() / face.len() as f64;
        normals.push(normal);
        offsets.push(normal.dot(&centre));
    }

    let mut edges: Vec<[usize; 2]> = faces
        .iter()
        .flat_map(|f| (0..f.len()).map(move |k| (f[k], f[(k + 1) % f.len()])))
        .filter(|(u, v)| u < v)
        .map(|(u, v)| [u, v])
        .collect();
    edges.sort_unstable();
    let faces_at = |u: usize, v: usize| {
        let holds =
            |f: &Vec<usize>, a: usize, b: usize| (0..f.len()).any(|k| f[k] == a && f[(k + 1) % f.len()] == b);
        let first = faces.iter().position(|f| holds(f, u, v));
        let second = faces.iter().position(|f| holds(f, v, u));
        (first.unwrap_or(0), second.unwrap_or(0))
    };
    let arcs = edges
        .iter()
        .map(|&[u, v]| {
            let (f, g) = faces_at(u, v);
            let (first, second) = (normals[f], normals[g]);
            EdgeArc {
                start: vertices[u],
                vector: vertices[v] - vertices[u],
                first,
                second,
                second_x_first: second.cross(&first),
            }
        })
        .collect();
    let graph = vertex_graph(vertices.len(), &edges);
    let circumradius = vertices.iter().map(|v| v.norm()).fold(0.0, f64::max);
    let inradius = offsets.iter().copied().fold(f64::INFINITY, f64::min);
    let tol = HULL_TOLERANCE * circumradius;
    let centrally_symmetric = vertices.iter().all(|v| vertices.iter().any(|w| (v + w).norm() <= tol));
    let volume = volume.abs();
    Polyhedron {
        vertices,
        faces,
        normals,
        offsets,
        edges,
        arcs,
        graph,
        volume,
        surface_area,
        circumradius,
        inradius,
        centrally_symmetric,
    }
}

/// The vertex graph in one array: entries 0..=n are where each vertex's
/// neighbour list starts (n + 1 offsets, the last one the end), followed by
/// the lists.
fn vertex_graph(n: usize, edges: &[[usize; 2]]) -> Vec<usize> {
    let mut graph = vec![0; n + 1 + 2 * edges.len()];
    for [u, v] in edges {
        graph[u + 1] += 1;
        graph[v + 1] += 1;
    }
    graph[0] = n + 1;
    for i in 0..n {
        graph[i + 1] += graph[i];
    }
    let mut filled: Vec<usize> = graph[..n].to_vec();
    for [u, v] in edges {
        graph[filled[*u]] = *v;
        filled[*u] += 1;
        graph[filled[*v]] = *u;
        filled[*v] += 1;
    }
    graph
}
