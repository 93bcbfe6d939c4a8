"""Shapes, periodic packings and the ASC search (densest-asc): ``Shape``,
``Packing`` and ``run``."""

import json
import math
import os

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
        ``Sphere``/``Disk``), read as ``densest`` reads a JSON shape file."""
        text = json.dumps(shape, default=lambda v: v.tolist() if hasattr(v, "tolist") else float(v))
        return Shape(_densest.RustShape.from_hoomd(text))

    @staticmethod
    def from_file(path, **sets):
        """A shape file as ``densest shape`` reads it: TOML (the families,
        ``spheropolygon``, ``custom`` with vertices or edges, spikes), a
        JSON HOOMD shape dictionary, or a packing file (its shape);
        ``sets`` override parameters as ``--set KEY=VALUE`` does."""
        path = str(path)
        with open(path, encoding="utf-8") as f:
            text = f.read()
        if text.lstrip().startswith("{"):
            data = json.loads(text)
            if isinstance(data.get("shape"), dict) and "edges" in data["shape"]:
                return Shape(_densest.RustShape.from_packing_shape(json.dumps(data["shape"])))
        return Shape(_densest.RustShape.from_file(path, [(k, float(v)) for k, v in sets.items()]))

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
        """The shape as GSD's ``type_shapes`` entry (the display polygon
        ``densest`` writes into GSD files)."""
        return {"type": "Polygon", "rounding_radius": 0.0, "vertices": [list(v) for v in self._rust.display_polygon()]}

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
        """``(shape, frame)``: the HOOMD shape dictionary and the
        ``gsd.hoomd.Frame`` of :meth:`to_gsd`'s file."""
        return _read_back(self.to_gsd)

    def to_gsd(self, path):
        """Writes the packing as the one-frame GSD file ``densest convert``
        writes (HOOMD schema, Lz = 0, the box and positions scaled out by
        the smallest factor found that leaves the float32 values
        overlap-free, ``log/densest/scale``; the exact values and the
        packing file under ``log/densest/``)."""
        _densest.write_packing_gsd(str(path), json.dumps(self._data))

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


def _read_back(write):
    """``(shape, frame)`` of the one-frame GSD file ``write(path)`` writes:
    its first type's shape dictionary and the frame, read with gsd.hoomd."""
    import tempfile

    import gsd.hoomd

    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "frame.gsd")
        write(path)
        with gsd.hoomd.open(path) as traj:
            frame = traj[0]
    return frame.particles.type_shapes[0], frame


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
