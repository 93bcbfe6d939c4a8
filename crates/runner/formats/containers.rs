//! Container names of billiards run files, flags and result JSON.

use anyhow::{Result, bail};
use densest_billiards::Container;

/// The container of a name and an optional aspect (torus and strip only).
pub fn parse_container(name: &str, aspect: Option<f64>) -> Result<Container> {
    let a = aspect.unwrap_or(1.0);
    let c = match name {
        "torus" => Container::Torus { aspect: a },
        "strip" => Container::Strip { aspect: aspect.unwrap_or(0.25) },
        "hexagon" => Container::Hexagon,
        "square" => Container::Square,
        "circle" => Container::Circle,
        "triangle" => Container::Triangle,
        other => bail!("unknown container {other:?}: use torus, strip, hexagon, square, circle or triangle"),
    };
    if aspect.is_some() && !matches!(c, Container::Torus { .. } | Container::Strip { .. }) {
        bail!("applies to the torus and the strip only, not the {name}");
    }
    Ok(c)
}
