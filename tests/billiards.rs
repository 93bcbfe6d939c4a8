//! Integration tests of `densest billiards`.
