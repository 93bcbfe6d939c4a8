//! The touching tolerance: how close two bodies must come to count as
//! touching rather than apart or overlapping, in the plane and in space.

/// Touching tolerance, relative to the larger circumradius of the pair.
///
/// Two bodies whose boundaries interpenetrate by less than this (times the
/// size) count as touching, not overlapping; two whose boundaries are
/// closer than this count as in contact once a packing is polished to
/// jamming. It sits a few thousand ulps above the rounding error of the
/// closed-form overlap tests for unit-size bodies (about 1e-15 per
/// operation) so that exactly jammed contacts are accepted, and far below
/// the 1e-9 gaps that the optimizers resolve. It is also the contact
/// criterion `d(1 + 1e-12)` of the polished billiards packings (as in
/// Lubachevsky, Graham & Stillinger 1997), whose polish closes every
/// contact to ~1e-13.
pub const CONTACT_TOLERANCE: f64 = 1e-12;
