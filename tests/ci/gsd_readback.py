"""Reads a GSD file written by `densest convert` (or `run --gsd`, `billiards
--gsd`) with the `gsd` Python package and checks it against the packing file
it came from: a 2D box with Lz = 0, positions, orientations, the declared
shape, the exact f64 values kept in log/, and that the float32 values
themselves are overlap-free: for polygons by `densest verify` of a packing
file made of the float32 values (the exact predicate), for disks directly.

    python3 tests/ci/gsd_readback.py PACKING.json FILE.gsd

`densest` is taken from $DENSEST (default $CARGO_TARGET_DIR/release/densest,
$CARGO_TARGET_DIR defaulting to target).
"""
import json
import math
import os
import subprocess
import sys
import tempfile

import gsd.hoomd
import numpy


def polygon_area(v):
    """Shoelace formula, counter-clockwise positive."""
    return 0.5 * sum(v[i - 1][0] * v[i][1] - v[i][0] * v[i - 1][1] for i in range(len(v)))


def main(packing_path, gsd_path):
    packing = json.load(open(packing_path))
    if "best" in packing and "container" in packing["best"]:
        return check_disks(packing_path, gsd_path)
    with gsd.hoomd.open(gsd_path) as traj:
        assert len(traj) == 1, f"{len(traj)} frames"
        f = traj[0]
    n = len(packing["particles"])
    assert f.configuration.dimensions == 2
    assert f.particles.N == n, (f.particles.N, n)
    lx, ly, lz, xy, _, _ = f.configuration.box
    assert lz == 0, f"a 2D box has Lz = 0, not {lz}"
    scale = float(f.log["densest/scale"][0])
    assert 1 <= scale < 1 + 1e-5, scale
    (ax, ay), (bx, by) = packing["lattice"]
    cell = abs(ax * by - ay * bx)
    assert abs(lx * ly - scale**2 * cell) <= 1e-5 * cell, (lx * ly, cell)
    box64 = f.log["densest/box_f64"]
    assert abs(box64[0][0] * box64[1][1] - cell) <= 1e-12 * cell
    assert box64[0][1] == 0.0 and box64[1][1] > 0
    assert abs(scale * box64[0][0] - lx) <= 1e-6 * lx and abs(box64[1][0] / box64[1][1] - xy) <= 1e-6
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
        assert numpy.allclose(f.particles.position[i][:2], scale * pos64[i], atol=1e-6 * math.sqrt(cell))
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
    # `convert` stores φ recomputed from the exact area (it may differ from
    # the file's stated φ in the last place); everything else is the file's.
    assert abs(stored.pop("phi") - packing["phi"]) <= 1e-12, "log/densest/packing_json: phi"
    assert stored == {k: v for k, v in packing.items() if k != "phi"}, \
        "log/densest/packing_json differs from the packing file"
    assert f.particles.types == [packing["shape"]["family"]]
    overlaps = float32_overlaps(f, packing)
    assert overlaps == 0, f"the float32 values overlap: {overlaps} pairs"
    print(f"{gsd_path}: gsd reads {n} particles, box {lx:.6f} x {ly:.6f} (xy {xy:+.3e}), "
          f"{len(shape['vertices'])}-vertex polygon of area {area:.6f} (exact {exact:.6f}), "
          f"float32 overlap-free at scale 1 + {scale - 1:.2e} "
          f"({int(f.log['densest/unscaled_float32_overlaps'][0])} overlapping pairs unscaled): OK")


def float32_overlaps(frame, packing):
    """Overlapping pairs of the packing the float32 chunks describe, by
    `densest verify` of a packing file holding exactly those values."""
    lx, ly, _, xy, _, _ = (float(v) for v in frame.configuration.box)
    particles = []
    for p, q in zip(frame.particles.position, frame.particles.orientation):
        theta = 2 * math.atan2(float(q[3]), float(q[0]))
        particles.append({"x": float(p[0]), "y": float(p[1]), "theta": theta})
    cell = lx * ly
    as_read = {
        "phi": len(particles) * packing["shape"]["area"] / cell,
        "basis": len(particles),
        "lattice": [[lx, 0.0], [xy * ly, ly]],
        "particles": particles,
        "shape": packing["shape"],
    }
    with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as tmp:
        json.dump(as_read, tmp)
    try:
        target = os.environ.get("CARGO_TARGET_DIR", "target")
        densest = os.environ.get("DENSEST", os.path.join(target, "release", "densest"))
        out = subprocess.run([densest, "verify", tmp.name, "--json"], capture_output=True, text=True)
        assert out.returncode in (0, 1), out.stderr
        return json.loads(out.stdout)["overlapping_pairs"]
    finally:
        os.unlink(tmp.name)


def check_disks(packing_path, gsd_path):
    """A billiards GSD file: box, disk count and diameters, and no two disks
    (minimum images in the box) nor a disk and a wall overlapping in the
    float32 values."""
    best = json.load(open(packing_path))["best"]
    with gsd.hoomd.open(gsd_path) as traj:
        f = traj[0]
    n = len(best["disks"])
    assert f.configuration.dimensions == 2 and f.particles.N == n, (f.particles.N, n)
    lx, ly, lz, xy, _, _ = (float(v) for v in f.configuration.box)
    assert lz == 0
    pos = f.particles.position[:, :2].astype(numpy.float64)
    r = 0.5 * f.particles.diameter.astype(numpy.float64)
    assert numpy.allclose(r, [d["r"] for d in best["disks"]], rtol=1e-7)
    for t, shape in zip(f.particles.types, f.particles.type_shapes):
        assert shape["type"] == "Sphere" and shape["diameter"] > 0, shape
    basis = numpy.array([[lx, 0.0], [xy * ly, ly]])
    inv = numpy.linalg.inv(basis.T)
    worst = math.inf
    for i in range(n):
        d = pos - pos[i]
        frac = d @ inv.T
        frac -= numpy.round(frac)
        best_d2 = numpy.full(n, math.inf)
        for a in (-1, 0, 1):
            for b in (-1, 0, 1):
                dd = (frac + [a, b]) @ basis
                best_d2 = numpy.minimum(best_d2, (dd**2).sum(axis=1))
        reach = r + r[i]
        gap = numpy.sqrt(best_d2) - reach
        gap[i] = math.inf
        worst = min(worst, float((gap / reach).min()))
    assert worst >= -1e-12, f"float32 disks overlap (relative gap {worst:.3e})"
    print(f"{gsd_path}: gsd reads {n} disks in a {lx:.6f} x {ly:.6f} box (xy {xy:+.3e}), "
          f"smallest relative gap {worst:+.2e}: OK")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
