//! A point of a fixed-lattice curve as `densest lattice --json` writes it
//! (one point, or each of a sweep's `points` and `singular`).

use densest_lattice::{CurvePoint, Orientation};
use serde_json::{Value, json};

/// The JSON object of a point: aspect, φ, scale, contacts and their
/// lattice vectors, and the orientation (ω in radians and degrees, or the
/// spheroid's axis with its polar and azimuthal angles in degrees).
pub fn point_json(p: &CurvePoint) -> Value {
    let mut v = json!({
        "aspect": p.aspect,
        "phi": p.phi,
        "scale": p.scale,
        "contacts": p.contacts.len(),
        "contact_vectors": p.contacts,
    });
    match p.orientation {
        Orientation::Angle(w) => {
            v["orientation"] = json!(w);
            v["orientation_deg"] = json!(w.to_degrees());
        }
        Orientation::Axis(a) => {
            v["orientation"] = json!(a);
            v["axis_polar_deg"] = json!(a[2].clamp(-1.0, 1.0).acos().to_degrees());
            v["axis_azimuth_deg"] = json!(a[1].atan2(a[0]).to_degrees());
        }
    }
    v
}

/// The JSON of a single point (`densest lattice --json`,
/// `densest.lattice(aspect=…)`): [`point_json`] with the body's and the
/// lattice's names, `aspect` null for a body without one, and the seconds
/// the point took.
pub fn single_point_json(
    p: &CurvePoint,
    body: &str,
    lattice: &str,
    has_aspect: bool,
    elapsed_s: f64,
) -> Value {
    let mut v = point_json(p);
    v["shape"] = json!(body);
    v["lattice"] = json!(lattice);
    if !has_aspect {
        v["aspect"] = Value::Null;
    }
    v["elapsed_s"] = json!(elapsed_s);
    v
}
