"""pytest tests of the densest Python package (`pip install .` at the
repository root) with the tools of the field: coxeter for the shape, gsd
for the file, freud for the order parameter, OVITO for the import.

The tests that compare with the `densest` command find it at $DENSEST
(default $CARGO_TARGET_DIR/release/densest, target/ by default) and are
skipped without it.
"""
import json
import math
import os
import pathlib
import subprocess

import numpy
import pytest

import densest

ROOT = pathlib.Path(__file__).resolve().parents[2]
PENTAGON_PHI = (5 - math.sqrt(5)) / 3  # the double lattice (Kuperberg & Kuperberg)


def densest_binary():
    target = os.environ.get("CARGO_TARGET_DIR", str(ROOT / "target"))
    path = pathlib.Path(os.environ.get("DENSEST", os.path.join(target, "release", "densest")))
    if not path.exists():
        pytest.skip(f"no densest binary at {path} (build it with cargo build --release)")
    return str(path)


def float32_packing(frame, shape):
    """The packing exactly as the float32 chunks of a GSD frame give it."""
    lx, ly, lz, xy = (float(v) for v in frame.configuration.box[:4])
    assert lz == 0
    particles = [
        {"x": float(p[0]), "y": float(p[1]), "theta": 2 * math.atan2(float(q[3]), float(q[0]))}
        for p, q in zip(frame.particles.position, frame.particles.orientation)
    ]
    shape_json = json.loads(shape._rust.shape_json())
    data = {
        "phi": len(particles) * shape.area / (lx * ly),
        "basis": len(particles),
        "lattice": [[lx, 0.0], [xy * ly, ly]],
        "particles": particles,
        "shape": shape_json,
    }
    return densest.Packing(data, shape)


@pytest.fixture(scope="module")
def coxeter_pentagon_packing():
    coxeter = pytest.importorskip("coxeter")
    pentagon = coxeter.families.RegularNGonFamily.get_shape(5)
    shape = densest.Shape.polygon(pentagon)
    assert abs(shape.area - pentagon.area) < 1e-12 * pentagon.area
    return densest.run(shape, basis=2, seeds=2)


def test_a_coxeter_pentagon_packs_at_the_double_lattice(coxeter_pentagon_packing):
    p = coxeter_pentagon_packing
    assert abs(p.phi - PENTAGON_PHI) < 1e-9, p.phi
    assert p.lattice.shape == (2, 2) and p.positions.shape == (2, 2) and p.angles.shape == (2,)
    cell = abs(numpy.linalg.det(p.lattice))
    assert abs(p.basis * p.shape.area / cell - p.phi) < 1e-12
    assert p.overlapping_pairs() == 0
    assert p.structure["primitive_basis"] == 2
    assert "<svg" in p._repr_svg_() and "<svg" in p.shape._repr_svg_()


def test_its_gsd_reads_with_gsd_hoomd_and_the_float32_values_do_not_overlap(coxeter_pentagon_packing, tmp_path):
    gsd_hoomd = pytest.importorskip("gsd.hoomd")
    p = coxeter_pentagon_packing
    path = tmp_path / "pentagon.gsd"
    p.to_gsd(path)
    with gsd_hoomd.open(str(path)) as traj:
        frame = traj[0]
    assert frame.configuration.dimensions == 2 and frame.particles.N == 2
    assert frame.configuration.box[2] == 0, "Lz = 0 for 2D"
    scale = float(frame.log["densest/scale"][0])
    assert 1 <= scale < 1 + 1e-5
    read = float32_packing(frame, p.shape)
    assert read.overlapping_pairs() == 0, "float32 values overlap"
    # φ of the float32 values: the exact one divided by the scale squared.
    assert abs(read.phi - p.phi / scale**2) < 1e-6
    assert frame.particles.type_shapes[0]["type"] == "Polygon"
    assert json.loads(frame.log["densest/packing_json"])["phi"] == p.phi
    unscaled = int(frame.log["densest/unscaled_float32_overlaps"][0])
    assert (scale == 1) == (unscaled == 0), (scale, unscaled)


def test_the_pentagon_record_overlaps_in_float32_until_scaled_out(tmp_path):
    gsd_hoomd = pytest.importorskip("gsd.hoomd")
    p = densest.Packing.from_json((ROOT / "runs/records/polygons/workspace/sides5_N1-6/best.json").read_text())
    path = tmp_path / "record.gsd"
    p.to_gsd(path)
    with gsd_hoomd.open(str(path)) as traj:
        frame = traj[0]
    # As the densest command finds (tests/gsd.rs): 6 pairs unscaled, none scaled.
    assert int(frame.log["densest/unscaled_float32_overlaps"][0]) == 6
    assert 1 < float(frame.log["densest/scale"][0]) < 1 + 1e-6
    assert float32_packing(frame, p.shape).overlapping_pairs() == 0


def test_the_python_search_is_the_command_s_search():
    binary = densest_binary()
    out = subprocess.run([binary, "run", "shapes/pentagon.toml", "--basis", "2", "--seeds", "2", "--json",
                          "--out", "target/pytest-run"], cwd=ROOT, capture_output=True, text=True, check=True)
    cli = json.loads(out.stdout)["best"]
    py = densest.run(densest.Shape.from_file(ROOT / "shapes/pentagon.toml"), basis=2, seeds=2)
    assert py.phi == cli["phi"] and py.seed == cli["seed"]
    assert numpy.array_equal(py.lattice, numpy.array(cli["lattice"]))


def test_shape_files_read_as_the_command_reads_them():
    binary = densest_binary()
    for path in sorted((ROOT / "shapes").glob("*.toml")):  # spiked shapes and k_prime included
        out = subprocess.run([binary, "shape", str(path), "--json"], capture_output=True, text=True, check=True)
        report = json.loads(out.stdout)
        if report.get("dim") == 3:
            continue  # a solid: the Python package reads 2D shape files only so far
        shape = densest.Shape.from_file(path)
        assert shape.area == report["area"], path
    out = subprocess.run([binary, "shape", "shapes/moon.toml", "--set", "k=0.3", "--json"], cwd=ROOT,
                         capture_output=True, text=True, check=True)
    assert densest.Shape.from_file(ROOT / "shapes/moon.toml", k=0.3).area == json.loads(out.stdout)["area"]


def test_a_packing_file_round_trips_and_keeps_unknown_keys():
    text = (ROOT / "runs/records/polygons/workspace/sides5_N1-6/best.json").read_text()
    data = json.loads(text)
    data["note"] = "kept"
    p = densest.Packing.from_json(json.dumps(data))
    assert p.overlapping_pairs() == 0 and abs(p.phi - PENTAGON_PHI) < 1e-9
    assert json.loads(p.to_json())["note"] == "kept"
    with pytest.raises(ValueError):
        densest.Packing.from_json(json.dumps({**data, "format": "other"}))


def test_hoomd_shapes_and_spheropolygons():
    square = [[-1, -1], [1, -1], [1, 1], [-1, 1]]
    s = densest.Shape.from_hoomd({"type": "ConvexSpheropolygon", "vertices": square, "sweep_radius": 0.25})
    assert abs(s.area - (4 + 8 * 0.25 + math.pi * 0.0625)) < 1e-12
    disk = densest.Shape.from_hoomd({"type": "Sphere", "diameter": 2.0})
    assert abs(disk.area - math.pi) < 1e-12
    with pytest.raises(ValueError, match="convex"):
        densest.Shape.spheropolygon([[0, 0], [2, 0], [1, 0.5], [2, 1], [0, 1]], 0.1)


def test_progress_reaches_the_callback_and_false_stops_the_search():
    calls = []

    def progress(info):
        calls.append(info)
        return False

    p = densest.run(densest.Shape.family("regular_polygon", sides=7), basis=3, seeds=1, progress=progress)
    assert calls and {"basis", "seed", "phi", "best_phi", "cycle"} <= set(calls[0])
    assert p.interrupted and p.overlapping_pairs() == 0


def test_freud_hexatic_on_a_billiards_gsd_gives_densest_s_crystalline_fraction(tmp_path):
    freud = pytest.importorskip("freud")
    gsd_hoomd = pytest.importorskip("gsd.hoomd")
    binary = densest_binary()
    gsd_path = tmp_path / "torus.gsd"
    subprocess.run([binary, "billiards", "--container", "torus", "--n", "400", "--seeds", "1",
                    "--out", str(tmp_path), "--gsd", str(gsd_path)], check=True, capture_output=True)
    result = json.loads((tmp_path / "best.json").read_text())
    definition = result["grain_definition"]
    with gsd_hoomd.open(str(gsd_path)) as traj:
        frame = traj[0]
    assert frame.configuration.box[2] == 0
    box = freud.box.Box.from_box(frame.configuration.box, dimensions=2)
    points = frame.particles.position
    scale = float(frame.log["densest/scale"][0])
    diameter = float(frame.particles.diameter[0])
    r_max = definition["neighbour_cutoff"] * diameter * scale
    nlist = freud.locality.AABBQuery(box, points).query(
        points, {"r_max": r_max, "exclude_ii": True}).toNeighborList()
    hexatic = freud.order.Hexatic(k=6)
    hexatic.compute((box, points), neighbors=nlist)
    counts = nlist.neighbor_counts
    crystalline = (counts >= definition["min_neighbours"]) & (
        numpy.abs(hexatic.particle_order) > definition["psi6_threshold"])
    assert crystalline.mean() == pytest.approx(result["best"]["grains"]["crystalline_fraction"], abs=1e-12)


def test_ovito_imports_the_crescent_and_a_billiards_packing(tmp_path):
    try:
        import ovito.io
    except ImportError:
        pytest.skip("OVITO is not installed (pip install ovito did not succeed here)")
    binary = densest_binary()
    crescent = tmp_path / "crescent.gsd"
    subprocess.run([binary, "convert", str(ROOT / "tests/inputs/crescent_k-0.5_N2.json"), "--gsd", str(crescent)],
                   check=True, capture_output=True)
    disks = tmp_path / "disks.gsd"
    subprocess.run([binary, "billiards", "--container", "hexagon", "--n", "60", "--seeds", "1",
                    "--gsd", str(disks)], check=True, capture_output=True)
    gsd_hoomd = pytest.importorskip("gsd.hoomd")
    for path, n in ((crescent, 2), (disks, 60)):
        data = ovito.io.import_file(str(path)).compute()
        assert data.particles.count == n
        assert data.cell.is2D
        with gsd_hoomd.open(str(path)) as traj:
            lx, ly, _, xy = (float(v) for v in traj[0].configuration.box[:4])
        cell = numpy.asarray(data.cell)
        assert numpy.allclose(cell[:2, 0], [lx, 0], atol=1e-6) and numpy.allclose(cell[:2, 1], [xy * ly, ly], atol=1e-6)
        types = data.particles.particle_types.types
        assert len(types) == 1 and types[0].shape is not None


# ---- densest.billiards and densest.lattice

def without_times(value):
    """A result's JSON without its run times (and the paths of files the command wrote)."""
    if isinstance(value, dict):
        return {k: without_times(v) for k, v in value.items() if k not in ("elapsed_s", "csv", "svg")}
    if isinstance(value, list):
        return [without_times(v) for v in value]
    return value


def best_known(container, n):
    try:
        import tomllib
    except ImportError:  # Python < 3.11
        import tomli as tomllib
    table = tomllib.loads((ROOT / "tests/billiards_best_known.toml").read_text())
    return next(e["phi"] for e in table[container] if e["n"] == n)


@pytest.mark.parametrize("n", [2, 3, 4, 5, 6])
def test_billiards_finds_the_best_known_packings_of_few_disks_in_the_square(n):
    b = densest.billiards("square", n=n)
    assert abs(b.phi - best_known("square", n)) < 1e-9, (n, b.phi)
    assert b.n == n and b.positions.shape == (n, 2) and b.radii.shape == (n,)
    # φ is the disks' area over the unit square's.
    assert abs(n * math.pi * b.radius**2 - b.phi) < 1e-12
    assert b.certified is True and b.confidence["seeds"] == 16
    # Centres inside the square by at least a radius (touching to rounding).
    assert numpy.all(b.positions >= b.radii[:, None] - 1e-12)
    assert numpy.all(b.positions <= 1 - b.radii[:, None] + 1e-12)


def test_billiards_is_the_command_s_billiards_and_convert_reads_its_json(tmp_path):
    binary = densest_binary()
    gsd_hoomd = pytest.importorskip("gsd.hoomd")
    args = ["--container", "torus", "--aspect", "0.8", "--n", "40", "--seeds", "3", "--seed", "5"]
    out = subprocess.run([binary, "billiards", *args, "--json"], capture_output=True, text=True, check=True)
    cli = json.loads(out.stdout)
    py = densest.billiards("torus", aspect=0.8, n=40, seeds=3, first_seed=5)
    assert without_times(json.loads(py.to_json())) == without_times(cli)
    assert py.phi == cli["best"]["phi"] and py.seed == cli["best"]["seed"]
    assert list(json.loads(py.to_json())) == list(cli), "the keys in the command's order"
    # `densest convert` takes the Python result's JSON; its GSD is the Python GSD.
    (tmp_path / "py.json").write_text(py.to_json())
    subprocess.run([binary, "convert", str(tmp_path / "py.json"), "--gsd", str(tmp_path / "cli.gsd")],
                   check=True, capture_output=True)
    py.to_gsd(tmp_path / "py.gsd")
    with gsd_hoomd.open(str(tmp_path / "cli.gsd")) as a, gsd_hoomd.open(str(tmp_path / "py.gsd")) as b:
        fa, fb = a[0], b[0]
    assert numpy.array_equal(fa.configuration.box, fb.configuration.box)
    assert numpy.array_equal(fa.particles.position, fb.particles.position)
    assert numpy.array_equal(fa.particles.diameter, fb.particles.diameter)
    assert fa.particles.type_shapes == fb.particles.type_shapes
    for key in ("densest/scale", "densest/position_f64", "densest/container_origin", "densest/phi"):
        assert numpy.array_equal(fa.log[key], fb.log[key]), key
    assert densest.Billiards.from_json(py.to_json()).phi == py.phi


def test_billiards_gsd_has_float32_disks_that_do_not_overlap(tmp_path):
    gsd_hoomd = pytest.importorskip("gsd.hoomd")
    b = densest.billiards("torus", n=300, seeds=1)
    path = tmp_path / "torus.gsd"
    b.to_gsd(path)
    with gsd_hoomd.open(str(path)) as traj:
        frame = traj[0]
    lx, ly, lz, xy = (float(v) for v in frame.configuration.box[:4])
    assert lz == 0 and xy == 0 and frame.particles.N == 300
    scale = float(frame.log["densest/scale"][0])
    assert abs(lx - scale) < 1e-6 and abs(ly - scale) < 1e-6, "the unit torus, scaled"
    # Every pair of float32 disks, minimum image, in f64: apart by the sum of radii.
    p = frame.particles.position[:, :2].astype(float)
    r = 0.5 * frame.particles.diameter.astype(float)
    d = p[:, None, :] - p[None, :, :]
    d[..., 0] -= lx * numpy.round(d[..., 0] / lx)
    d[..., 1] -= ly * numpy.round(d[..., 1] / ly)
    dist = numpy.hypot(d[..., 0], d[..., 1])
    reach = r[:, None] + r[None, :] - 1e-9 * r.max()
    numpy.fill_diagonal(dist, numpy.inf)
    assert numpy.all(dist >= reach), "float32 disks overlap"
    # φ of the float32 values: the exact one over the scale squared.
    assert abs(numpy.sum(math.pi * r**2) / (lx * ly) - b.phi / scale**2) < 1e-5


def test_freud_hexatic_on_a_python_billiards_gsd_gives_its_psi6_and_crystalline_fraction(tmp_path):
    freud = pytest.importorskip("freud")
    gsd_hoomd = pytest.importorskip("gsd.hoomd")
    b = densest.billiards("torus", n=400, seeds=1, first_seed=2)
    path = tmp_path / "torus.gsd"
    b.to_gsd(path)
    with gsd_hoomd.open(str(path)) as traj:
        frame = traj[0]
    definition = b.grain_definition
    box = freud.box.Box.from_box(frame.configuration.box, dimensions=2)
    points = frame.particles.position
    scale = float(frame.log["densest/scale"][0])
    r_max = definition["neighbour_cutoff"] * 2 * b.radius * scale
    nlist = freud.locality.AABBQuery(box, points).query(
        points, {"r_max": r_max, "exclude_ii": True}).toNeighborList()
    hexatic = freud.order.Hexatic(k=6)
    hexatic.compute((box, points), neighbors=nlist)
    assert numpy.allclose(numpy.abs(hexatic.particle_order), numpy.abs(b.psi6), atol=1e-4)
    crystalline = (nlist.neighbor_counts >= definition["min_neighbours"]) & (
        numpy.abs(hexatic.particle_order) > definition["psi6_threshold"])
    assert numpy.array_equal(crystalline, b.crystalline)
    assert crystalline.mean() == pytest.approx(b.crystalline_fraction, abs=1e-12)
    assert 0 < b.crystalline_fraction < 1


def test_billiards_progress_reaches_the_callback_and_false_stops_every_seed():
    calls = []

    def progress(info):
        calls.append(info)
        return False

    b = densest.billiards("torus", n=1000, seeds=2, progress=progress)
    assert calls and {"seed", "phi", "collisions", "seeds"} <= set(calls[0])
    assert b.interrupted and json.loads(b.to_json())["interrupted"] is True
    assert b._data["best"]["stop"] == "observer"


def test_billiards_refuses_bad_options():
    with pytest.raises(ValueError, match="unknown container"):
        densest.billiards("pentagon", n=3)
    with pytest.raises(ValueError, match="aspect"):
        densest.billiards("square", n=3, aspect=2.0)
    with pytest.raises(ValueError, match="rate"):
        densest.billiards("square", n=3, rate=-1.0)


@pytest.mark.parametrize("body, lattice, phi", [
    ("ellipse", "hexagonal", math.pi / math.sqrt(12)),  # X = 1: disks on the triangular lattice
    ("rectangle", "square", 1.0),  # X = 1: squares tile the square lattice
    ("spheroid", "fcc", math.pi / math.sqrt(18)),  # X = 1: spheres on the fcc lattice
    ("spheroid", "sc", math.pi / 6),
])
def test_lattice_gives_the_known_densities_of_disks_squares_and_spheres(body, lattice, phi):
    p = densest.lattice(body, lattice, aspect=1)
    assert abs(p.phi - phi) < 1e-12, p.phi


def test_lattice_is_the_command_s_lattice():
    binary = densest_binary()
    for args, kwargs in (
        (["--shape", "ellipse", "--lattice", "hexagonal", "--aspect", "2.5"],
         dict(shape="ellipse", lattice="hexagonal", aspect=2.5)),
        (["--shape", "spheroid", "--lattice", "bcc", "--aspect", "1/3"],
         dict(shape="spheroid", lattice="bcc", aspect="1/3")),
        (["--shape", "shapes/octagon.toml", "--lattice", "square"],
         dict(shape="shapes/octagon.toml", lattice="square")),
        (["--shape", "rectangle", "--lattice", "hexagonal", "--aspect-range", "1:3:41", "--out", "target/pytest-lattice"],
         dict(shape="rectangle", lattice="hexagonal", aspect_range=(1, 3, 41))),
    ):
        out = subprocess.run([binary, "lattice", *args, "--json"], cwd=ROOT, capture_output=True, text=True,
                             check=True)
        cwd = os.getcwd()
        os.chdir(ROOT)
        try:
            py = densest.lattice(**kwargs)
        finally:
            os.chdir(cwd)
        assert without_times(json.loads(py.to_json())) == without_times(json.loads(out.stdout)), args


def test_a_shape_on_a_lattice_is_a_packing_densest_verify_accepts(tmp_path):
    octagon = densest.Shape.from_file(ROOT / "shapes/octagon.toml")
    p = densest.lattice(octagon, "hexagonal")
    assert p.aspect is None and p.lattice.shape == (2, 2)
    packing = p.packing()
    assert abs(packing.phi - p.phi) < 1e-14 and packing.overlapping_pairs() == 0
    # Scaled by a hair more, the octagons overlap: the scale is the largest.
    (a, b) = p.lattice / (1 + 1e-9)
    tighter = densest.Packing({**packing._data, "lattice": [list(a), list(b)]}, octagon)
    assert tighter.overlapping_pairs() > 0
    assert len(p.contacts) >= 2 and "<svg" in p._repr_svg_()
    binary = densest_binary()
    (tmp_path / "octagon.json").write_text(packing.to_json())
    out = subprocess.run([binary, "verify", str(tmp_path / "octagon.json"), "--json"], capture_output=True,
                         text=True)
    assert out.returncode == 0, out.stdout + out.stderr
    assert json.loads(out.stdout)["ok"] is True


def test_a_lattice_sweep_refines_its_extrema():
    curve = densest.lattice("rectangle", "square", aspect_range="1:4:31")
    assert len(curve.aspects) == 31 and curve.aspects[0] == 1 and curve.aspects[-1] == 4
    maxima = [p for p in curve.singular if p.kind == "max"]
    # Rectangles of sides X and 1 tile the square lattice at X = 2 and 3.
    assert any(abs(p.aspect - 2) < 1e-6 and abs(p.phi - 1) < 1e-6 for p in maxima), maxima
    assert curve.best.phi >= curve.phi.max()
    assert "<svg" in curve._repr_svg_()


def test_a_lattice_sweep_reports_progress_and_stops_on_false():
    calls = []

    def progress(info):
        calls.append(info)
        return False

    with pytest.raises(KeyboardInterrupt):
        densest.lattice("spheroid", "fcc", aspect_range=(0.01, 100, 20000), progress=progress)
    assert calls and calls[0]["total"] == 20000 and 0 < calls[0]["done"] < 20000


def test_the_gil_is_released_while_billiards_and_a_lattice_sweep_run():
    import threading
    import time

    for work in (lambda: densest.billiards("torus", n=200, seeds=1),
                 lambda: densest.lattice("spheroid", "fcc", aspect_range=(0.1, 10, 100))):
        thread = threading.Thread(target=work)
        start = time.monotonic()
        thread.start()
        naps = 0
        while thread.is_alive():
            time.sleep(0.001)
            naps += 1
        thread.join()
        elapsed = time.monotonic() - start
        # Holding the GIL, the call would keep this thread from waking until it returned.
        assert elapsed < 0.05 or naps > 20, (naps, elapsed)
        assert elapsed > 0.05, "too quick to tell"
