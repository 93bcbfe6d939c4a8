//! Pictures and plots: SVG documents of packings (ASC and billiards), the
//! sweep and lattice plots, and their rendering to PNG (resvg). `svg` is
//! the only writer of SVG markup; the others draw on its canvas.

pub mod axes;
pub mod disks;
pub mod lattice_plot;
pub mod packing;
pub mod plot;
pub mod svg;

use anyhow::{Result, anyhow};

/// Renders an SVG document to PNG bytes.
pub fn png(svg: &str) -> Result<Vec<u8>> {
    let mut options = resvg::usvg::Options::default();
    options.fontdb_mut().load_system_fonts();
    let tree =
        resvg::usvg::Tree::from_str(svg, &options).map_err(|e| anyhow!("cannot parse the SVG: {e}"))?;
    let size = tree.size().to_int_size();
    let mut pixmap =
        resvg::tiny_skia::Pixmap::new(size.width(), size.height()).ok_or_else(|| anyhow!("empty picture"))?;
    resvg::render(&tree, resvg::tiny_skia::Transform::default(), &mut pixmap.as_mut());
    pixmap.encode_png().map_err(|e| anyhow!("cannot encode the PNG: {e}"))
}
