//! Fixed-lattice packing fractions (being built).
