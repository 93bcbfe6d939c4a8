"""Shapes, periodic packings and the ASC search (densest-asc): ``Shape``,
``Packing`` and ``run``."""

import json
import math

import numpy

from . import _densest


class Shape:
    """A hard particle: a closed boundary of segments and circular arcs,
    centred on its area centroid (its exact area, radii, perimeter)."""

    def __init__(self, rust):
        self._rust = rust

    @staticmethod
    def family(name, **params):
        """A shape of a family: ``regular_polygon`` (sides), ``fat_cross``
        (w), ``curved_triangle`` (k), ``moon`` (k), ``spheropolygon``
        (vertices, sweep_radius)."""
        if name == "spheropolygon":
            return Shape.spheropolygon(params.pop("vertices"), params.pop("sweep_radius"), **params)
        return Shape(_densest.RustShape.family(name, [(k, float(v)) for k, v in params.items()]))

    @staticmethod
    def polygon(vertices, bulges=None):
        """The polygon through ``vertices`` (counter-clockwise ``[[x, y],
        ...]``, or anything with a ``.vertices`` such as a coxeter
        ``ConvexPolygon`` or ``Polygon``; a z column of zeros is dropped),
        each edge straight or, with ``bulges``, an arc of bulge tan(θ/4)."""
        return Shape(_densest.RustShape.polygon(_plane_points(vertices), bulges))

    @staticmethod
    def spheropolygon(vertices, sweep_radius):
        """Every point within ``sweep_radius`` of the convex polygon
        ``vertices`` (HOOMD's ConvexSpheropolygon), bounded exactly by
        segments and arcs."""
        return Shape(_densest.RustShape.spheropolygon(_plane_points(vertices), float(sweep_radius)))

    @staticmethod
    def from_hoomd(shape):
        """A shape from a HOOMD shape dictionary (``Polygon``,
        ``ConvexPolygon``, ``SimplePolygon``, ``ConvexSpheropolygon``,
        ``Sphere``/``Disk``)."""
        kind = shape.get("type")
        radius = shape.get("sweep_radius", shape.get("rounding_radius", 0.0))
        if kind in ("Sphere", "Disk"):
            return Shape.spheropolygon([[0.0, 0.0]], 0.5 * float(shape["diameter"]))
        if kind not in ("Polygon", "ConvexPolygon", "SimplePolygon", "ConvexSpheropolygon"):
            raise ValueError(f"type {kind!r}: not a 2D shape densest reads")
        if kind == "ConvexSpheropolygon" or radius:
            return Shape.spheropolygon(shape["vertices"], radius)
        return Shape.polygon(shape["vertices"])

    @staticmethod
    def from_file(path):
        """A shape file: TOML as ``densest shape`` reads it (the families,
        ``spheropolygon``, ``custom`` with vertices or edges), a JSON HOOMD
        shape dictionary, or a packing file (its shape)."""
        path = str(path)
        with open(path, "rb") as f:
            raw = f.read()
        text = raw.decode()
        if text.lstrip().startswith("{"):
            data = json.loads(text)
            if "shape" in data and "edges" in data["shape"]:
                return Shape(_densest.RustShape.from_packing_shape(json.dumps(data["shape"])))
            return Shape.from_hoomd(data)
        try:
            import tomllib
        except ImportError:  # Python < 3.11
            import tomli as tomllib

        data = tomllib.loads(text)
        family = data.get("family")
        if family == "spheropolygon":
            return Shape.spheropolygon(data["vertices"], data["sweep_radius"])
        if family == "custom":
            if "edges" in data:
                return Shape(_densest.RustShape.from_packing_shape(json.dumps({"edges": data["edges"]})))
            vertices = data["vertices"]
            bulges = data.get("bulges")
            if bulges is None and any(isinstance(v, dict) for v in vertices):
                bulges = [v.get("bulge", 0.0) if isinstance(v, dict) else 0.0 for v in vertices]
            points = [v["at"] if isinstance(v, dict) else v for v in vertices]
            if data.get("spikes"):
                raise ValueError(f"{path}: spikes: build spiked shapes with the densest command")
            return Shape.polygon(points, bulges)
        params = {k: v for k, v in data.items() if k in ("sides", "w", "k")}
        if family == "curved_triangle" and "k_prime" in data:
            raise ValueError(f"{path}: k_prime: give k in Python")
        return Shape.family(family, **params)

    area = property(lambda self: self._rust.area, doc="Exact area.")
    circumradius = property(lambda self: self._rust.circumradius, doc="Largest centroid-boundary distance.")
    inradius = property(lambda self: self._rust.inradius, doc="Largest disk about the centroid inside.")
    perimeter = property(lambda self: self._rust.perimeter, doc="Exact perimeter.")
    convex = property(lambda self: self._rust.convex, doc="Whether the shape is convex.")
    family_name = property(lambda self: self._rust.family_name, doc="Family name (custom for polygons).")

    def outline(self, tolerance=2e-5):
        """The boundary as an (M, 2) array for display, arcs sampled within
        ``tolerance`` circumradii."""
        return numpy.array(self._rust.outline(tolerance))

    def to_hoomd(self):
        """The shape as GSD's ``type_shapes`` entry (a display polygon)."""
        return {"type": "Polygon", "rounding_radius": 0.0, "vertices": self.outline().tolist()}

    def _repr_svg_(self):
        v = self.outline(1e-3)
        r = 1.05 * self.circumradius
        path = " ".join(f"{x:.5f},{-y:.5f}" for x, y in v)
        return (f'<svg xmlns="http://www.w3.org/2000/svg" width="160" height="160" viewBox="{-r} {-r} {2 * r} {2 * r}">'
                f'<polygon points="{path}" fill="#8ab" stroke="#234" stroke-width="{r / 80}"/></svg>')

    def __repr__(self):
        return f"<densest.Shape {self.family_name} area={self.area:.6g}>"


def _plane_points(vertices):
    """``[[x, y], ...]`` from a list, an array with a z column of zeros, or
    an object with ``.vertices`` (coxeter)."""
    vertices = getattr(vertices, "vertices", vertices)
    a = numpy.asarray(vertices, dtype=float)
    if a.ndim != 2 or a.shape[1] not in (2, 3):
        raise ValueError("vertices: expected [[x, y], ...]")
    if a.shape[1] == 3:
        if numpy.any(a[:, 2] != 0):
            raise ValueError("vertices: a 2D shape has z = 0")
        a = a[:, :2]
    return [tuple(p) for p in a.tolist()]


class Packing:
    """A periodic packing: the lattice (rows λ1, λ2), the particles'
    centroids and angles (radians), its density and structure."""

    def __init__(self, data, shape=None, runs=None):
        self._data = data
        self.shape = shape or Shape(_densest.RustShape.from_packing_shape(json.dumps(data["shape"])))
        self.runs = runs or []

    @staticmethod
    def from_json(text):
        """A packing file's text (docs/FILES.md); unknown keys are kept."""
        data = json.loads(text)
        if data.get("format", "densest-packing") != "densest-packing":
            raise ValueError(f"format = {data['format']!r}: not a densest packing file")
        return Packing(data)

    def to_json(self):
        """The packing file's text."""
        return json.dumps(self._data, indent=2)

    phi = property(lambda self: float(self._data["phi"]), doc="Packing fraction.")
    basis = property(lambda self: int(self._data["basis"]), doc="Particles per cell.")
    seed = property(lambda self: self._data.get("seed"), doc="The seed that found it.")
    interrupted = property(lambda self: bool(self._data.get("interrupted", False)), doc="Stopped early.")

    @property
    def lattice(self):
        """2×2 array, rows λ1 and λ2."""
        return numpy.array(self._data["lattice"], dtype=float)

    @property
    def positions(self):
        """(N, 2) array of centroids."""
        return numpy.array([[p["x"], p["y"]] for p in self._data["particles"]], dtype=float)

    @property
    def angles(self):
        """(N,) array of angles, radians."""
        return numpy.array([p["theta"] for p in self._data["particles"]], dtype=float)

    @property
    def structure(self):
        """What the packing is: primitive basis, plane group, contacts, ..."""
        s = self._data.get("structure")
        if s is None:
            s = json.loads(_densest.packing_structure(self.shape._rust, self._data["lattice"],
                                                      [tuple(p) for p in self.positions], list(self.angles)))
        return dict(s)

    def overlapping_pairs(self):
        """Pairs that overlap under the exact predicate (0 for a valid packing)."""
        return _densest.overlapping_pairs(self.shape._rust, self._data["lattice"],
                                          [tuple(p) for p in self.positions], list(self.angles))

    def to_hoomd(self):
        """``(shape, frame)``: the HOOMD shape dictionary and a one-frame
        ``gsd.hoomd.Frame`` as ``densest convert`` writes it (Lz = 0, box and
        positions scaled out by the smallest factor found that leaves the
        float32 values overlap-free, ``log['densest/scale']``)."""
        import gsd.hoomd

        (ax, ay), (bx, by) = self.lattice
        if ax * by - ay * bx < 0:
            (ax, ay), (bx, by) = (bx, by), (ax, ay)
        rotation = -math.atan2(ay, ax)
        c, s = math.cos(rotation), math.sin(rotation)
        lx = math.hypot(ax, ay)
        bx, by = c * bx - s * by, s * bx + c * by
        ly, xy = by, bx / by
        positions = []
        for x, y in self.positions:
            qx, qy = c * x - s * y, s * x + c * y
            f2 = qy / ly
            f1 = (qx - f2 * bx) / lx
            f1, f2 = f1 - math.floor(f1 + 0.5), f2 - math.floor(f2 + 0.5)
            positions.append((f1 * lx + f2 * bx, f2 * ly))
        positions = numpy.array(positions)
        thetas = self.angles + rotation
        quats = numpy.zeros((len(thetas), 4), dtype=numpy.float32)
        quats[:, 0] = numpy.cos(thetas / 2)
        quats[:, 3] = numpy.sin(thetas / 2)

        def float32_at(scale):
            box = numpy.array([scale * lx, scale * ly, 0, xy, 0, 0], dtype=numpy.float32)
            pos = numpy.zeros((len(positions), 3), dtype=numpy.float32)
            pos[:, :2] = scale * positions
            return box, pos

        def overlaps(scale):
            box, pos = float32_at(scale)
            blx, bly, _, bxy = (float(v) for v in box[:4])
            angles = [2 * math.atan2(float(q[3]), float(q[0])) for q in quats]
            return _densest.overlapping_pairs(self.shape._rust, [[blx, 0.0], [bxy * bly, bly]],
                                              [(float(p[0]), float(p[1])) for p in pos], angles)

        unscaled = overlaps(1.0)
        scale = _overlap_free_scale(overlaps, unscaled)
        box, pos = float32_at(scale)
        shape = self.shape.to_hoomd()
        frame = gsd.hoomd.Frame()
        frame.configuration.step = 0
        frame.configuration.dimensions = 2
        frame.configuration.box = box
        frame.particles.N = len(pos)
        frame.particles.types = [self.shape.family_name]
        frame.particles.type_shapes = [shape]
        frame.particles.typeid = numpy.zeros(len(pos), dtype=numpy.uint32)
        frame.particles.position = pos
        frame.particles.orientation = quats
        frame.log = {
            "densest/box_f64": numpy.array([[lx, 0.0], [bx, by]]),
            "densest/position_f64": positions,
            "densest/theta_f64": thetas,
            "densest/rotation": numpy.array([rotation]),
            "densest/scale": numpy.array([scale]),
            "densest/unscaled_float32_overlaps": numpy.array([unscaled], dtype=numpy.uint64),
            "densest/phi": numpy.array([self.phi]),
            "densest/packing_json": json.dumps(self._data),
        }
        return shape, frame

    def to_gsd(self, path):
        """Writes :meth:`to_hoomd`'s frame as a one-frame GSD file."""
        import gsd.hoomd

        _, frame = self.to_hoomd()
        with gsd.hoomd.open(str(path), "w") as f:
            f.append(frame)

    def _repr_svg_(self):
        outline = self.shape.outline(1e-3)
        (ax, ay), (bx, by) = self.lattice
        pos, ang = self.positions, self.angles
        pts = []
        for i in (-1, 0, 1):
            for j in (-1, 0, 1):
                for (x, y), t in zip(pos, ang):
                    c, s = math.cos(t), math.sin(t)
                    ox, oy = x + i * ax + j * bx, y + i * ay + j * by
                    pts.append([(ox + c * u - s * v, oy + s * u + c * v) for u, v in outline])
        every = numpy.concatenate([numpy.array(p) for p in pts])
        lo, hi = every.min(axis=0), every.max(axis=0)
        w = hi - lo
        polys = "".join(
            f'<polygon points="{" ".join(f"{u:.4f},{-v:.4f}" for u, v in p)}" fill="#8ab" stroke="#234" '
            f'stroke-width="{w.max() / 400:.5f}"/>' for p in pts)
        cell = f"0,0 {ax:.4f},{-ay:.4f} {ax + bx:.4f},{-(ay + by):.4f} {bx:.4f},{-by:.4f}"
        return (f'<svg xmlns="http://www.w3.org/2000/svg" width="320" viewBox="{lo[0]} {-hi[1]} {w[0]} {w[1]}">'
                f'{polys}<polygon points="{cell}" fill="none" stroke="#c33" stroke-width="{w.max() / 200:.5f}"/>'
                f'</svg>')

    def __repr__(self):
        s = self._data.get("structure") or {}
        return (f"<densest.Packing φ={self.phi:.10f} N={self.basis} {s.get('group', '?')}"
                f"{' interrupted' if self.interrupted else ''}>")


def _overlap_free_scale(overlaps, unscaled):
    """The smallest factor found that makes ``overlaps(factor)`` zero: 1, or
    the first of 1 + 2^k·2^-24 that is, narrowed by bisection (as the
    densest command's GSD writer)."""
    if unscaled == 0:
        return 1.0
    lo, hi = 1.0, 1.0 + 2.0**-24
    while overlaps(hi):
        lo, hi = hi, 1.0 + 2.0 * (hi - 1.0)
        if hi > 1.001:
            raise ValueError("the float32 values overlap however the box is scaled")
    for _ in range(12):
        mid = 0.5 * (lo + hi)
        if overlaps(mid):
            lo = mid
        else:
            hi = mid
    return hi


def run(shape, basis=(1, 2, 3, 4, 5, 6), seeds=4, first_seed=1, progress=None):
    """The densest packing of ``shape`` the ASC search finds over the basis
    sizes ``basis`` (an int or a list; every divisor runs too, each size
    quenching from supercells of its divisors' best) from seeds
    ``first_seed ...``: the same seeds, schedule and densities as ``densest
    run SHAPE.toml --basis ... --seeds ...``. ``progress(info)`` is called
    about five times a second with a dict (basis, seed, phi, best_phi,
    cycle, max_cycles, trial_moves); returning False stops the search."""
    if isinstance(basis, int):
        basis = [basis]
    text, runs = _densest.run(shape._rust, list(basis), int(seeds), int(first_seed), progress)
    return Packing(json.loads(text), shape, [dict(basis=n, seed=s, phi=p) for n, s, p in runs])
