"""densest: densest packings of hard particles from Python — periodic
packings of shapes bounded by line segments and circular arcs (the
adaptive-shrinking-cell search), growing-disk packings in containers (the
billiards algorithm), and the densest packing of one aligned body per
lattice site.

    import densest
    pentagon = densest.Shape.family("regular_polygon", sides=5)
    packing = densest.run(pentagon, basis=2, seeds=2)
    packing.phi, packing.lattice, packing.positions, packing.angles
    packing.to_gsd("pentagon.gsd")          # HOOMD-blue can continue from it

    disks = densest.billiards("square", n=10, seeds=16)
    disks.phi, disks.positions, disks.radii, disks.to_gsd("disks.gsd")

    point = densest.lattice("ellipse", "hexagonal", aspect=2.0)
    curve = densest.lattice("rectangle", "square", aspect_range=(1, 4, 61))

Conventions (docs/FILES.md): lengths in the shape's own units, angles in
radians, lattice rows λ1 and λ2, positions the particles' area centroids.
Every search runs in Rust with the GIL released; Ctrl-C (or a progress
callback returning False) stops it and returns the best result so far
(marked ``interrupted``), except a lattice sweep, which raises
KeyboardInterrupt.
"""

from ._asc import Packing, Shape, run
from ._billiards import Billiards, billiards
from ._lattice import LatticeCurve, LatticePacking, lattice

__all__ = ["Shape", "Packing", "run", "Billiards", "billiards", "LatticePacking", "LatticeCurve", "lattice"]
