//! Event-driven growing-disk packings (being built).
