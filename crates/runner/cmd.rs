//! The subcommands, one module each. They are peers: a command module
//! imports the shared modules (`input`, `seeds`, `render`, `output`,
//! `reference`, `data`), never another command.

pub mod billiards;
pub mod check;
pub mod convert;
pub mod lattice;
pub mod overlap;
pub mod run;
pub mod shape;
pub mod sweep;
pub mod verify;
