//! The file formats (docs/FILES.md).
//!
//! - [`atomic_file`]: files replaced atomically, through links, never over
//!   a directory, device or FIFO.
//! - [`shape_file`]: shape files (TOML, or JSON with HOOMD's keys) and the
//!   written form of edges.
//! - [`solid_file`]: 3D shape files (solids), told apart by their family.
//! - [`packing_json`]: the packing file (JSON): fields, writer, reader's
//!   checks, and the packing it describes.
//! - [`gsd_frame`]: GSD frames read as packings; [`gsd_export`]: packings
//!   and disk packings written as GSD (HOOMD schema, float32 overlap-free).
//! - [`billiards_json`]: the billiards result file.
//! - [`lattice_json`]: a point of a fixed-lattice curve as JSON.
//! - [`containers`]: the names of the billiards containers.

pub mod atomic_file;
pub mod billiards_json;
pub mod containers;
pub mod gsd_export;
pub mod gsd_frame;
pub mod lattice_json;
pub mod packing_json;
pub mod shape_file;
pub mod solid_file;
