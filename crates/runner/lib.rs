//! The file formats of `densest`, shared by the `densest` command and the
//! `densest` Python package (crates/python): shape files, packing JSON,
//! GSD frames read and written, and container names. The command adds
//! what only it needs (the copies of files compiled into it, flags,
//! progress); this library only parses, builds and writes files.

pub mod formats;
