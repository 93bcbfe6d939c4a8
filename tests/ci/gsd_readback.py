"""Reads a GSD file written by `densest convert` with the `gsd` Python package
and checks it against the packing file it came from: box, positions,
orientations, the declared shape, and the exact f64 values kept in log/.

    python3 tests/ci/gsd_readback.py PACKING.json FILE.gsd
"""
import json
import math
import sys

import gsd.hoomd
import numpy


def polygon_area(v):
    """Shoelace formula, counter-clockwise positive."""
    return 0.5 * sum(v[i - 1][0] * v[i][1] - v[i][0] * v[i - 1][1] for i in range(len(v)))


def main(packing_path, gsd_path):
    packing = json.load(open(packing_path))
    with gsd.hoomd.open(gsd_path) as traj:
        assert len(traj) == 1, f"{len(traj)} frames"
        f = traj[0]
    n = len(packing["particles"])
    assert f.configuration.dimensions == 2
    assert f.particles.N == n, (f.particles.N, n)
    lx, ly, _, xy, _, _ = f.configuration.box
    (ax, ay), (bx, by) = packing["lattice"]
    cell = abs(ax * by - ay * bx)
    assert abs(lx * ly - cell) <= 1e-5 * cell, (lx * ly, cell)
    box64 = f.log["densest/box_f64"]
    assert abs(box64[0][0] * box64[1][1] - cell) <= 1e-12 * cell
    assert box64[0][1] == 0.0 and box64[1][1] > 0
    assert abs(box64[0][0] - lx) <= 1e-6 * lx and abs(box64[1][0] / box64[1][1] - xy) <= 1e-6
    rotation = float(f.log["densest/rotation"][0])
    c, s = math.cos(rotation), math.sin(rotation)
    a1 = numpy.array(box64[0])
    a2 = numpy.array(box64[1])
    basis = numpy.array([a1, a2]).T
    pos64 = f.log["densest/position_f64"]
    theta64 = f.log["densest/theta_f64"]
    for i, p in enumerate(packing["particles"]):
        # The GSD position is the rotated original one, moved by a lattice vector.
        q = numpy.array([c * p["x"] - s * p["y"], s * p["x"] + c * p["y"]])
        shift = numpy.linalg.solve(basis, pos64[i] - q)
        assert numpy.allclose(shift, numpy.round(shift), atol=1e-9), shift
        assert numpy.allclose(f.particles.position[i][:2], pos64[i], atol=1e-5 * math.sqrt(cell))
        for k in (0, 1):
            frac = numpy.linalg.solve(basis, pos64[i])[k]
            assert -0.5 - 1e-9 <= frac < 0.5 + 1e-9, frac
        assert abs(theta64[i] - (p["theta"] + rotation)) <= 1e-12
        qw, qx, qy, qz = f.particles.orientation[i]
        assert qx == 0 and qy == 0
        angle = 2 * math.atan2(qz, qw)
        assert abs(math.remainder(angle - theta64[i], 2 * math.pi)) <= 1e-5, (angle, theta64[i])
    shape = f.particles.type_shapes[0]
    assert shape["type"] == "Polygon", shape
    area = polygon_area(shape["vertices"])
    exact = packing["shape"]["area"]
    assert abs(area - exact) <= 0.01 * exact, (area, exact)
    stored = json.loads(f.log["densest/packing_json"])
    assert stored == packing, "log/densest/packing_json differs from the packing file"
    assert f.particles.types == [packing["shape"]["family"]]
    print(f"{gsd_path}: gsd reads {n} particles, box {lx:.6f} x {ly:.6f} (xy {xy:+.3e}), "
          f"{len(shape['vertices'])}-vertex polygon of area {area:.6f} (exact {exact:.6f}): OK")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
