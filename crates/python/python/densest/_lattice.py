"""The densest packing of one aligned body per site of a fixed lattice
(densest-lattice, after Ras, Schilling & Weigel 2011): ``lattice`` and its
results ``LatticePacking`` (one aspect ratio) and ``LatticeCurve`` (a
sweep)."""

import json
import math
import os
from fractions import Fraction

import numpy

from . import _densest
from ._asc import Packing, Shape

BODIES = ("ellipse", "rectangle", "spheroid")


class LatticePacking:
    """One body per lattice site, all in the best orientation and scaled
    until they touch: φ, the scale ``s`` of the body, the orientation (ω,
    radians, of the body's x axis to the lattice's x axis; for a spheroid
    the unit symmetry axis) and the lattice vectors at which bodies touch.
    Holds the JSON ``densest lattice --json`` prints for one aspect ratio."""

    def __init__(self, data, shape=None):
        self._data = data
        self._shape = shape

    @staticmethod
    def from_json(text, shape=None):
        """A point's text (``densest lattice --json``); ``shape`` is the
        Shape of a shape-file body."""
        return LatticePacking(json.loads(text), shape)

    def to_json(self):
        """The point's text, as ``densest lattice --json`` prints it."""
        return json.dumps(self._data, indent=2)

    phi = property(lambda self: float(self._data["phi"]), doc="Packing fraction.")
    scale = property(lambda self: float(self._data["scale"]), doc="Largest scale of the body that fits.")
    aspect = property(lambda self: self._data.get("aspect"), doc="Aspect ratio X (None for a Shape).")
    body = property(lambda self: self._data.get("shape"), doc="The body's name (ellipse, ..., or the Shape's).")
    lattice_name = property(lambda self: self._data.get("lattice"), doc="square, hexagonal, sc, bcc or fcc.")
    kind = property(lambda self: self._data.get("kind"), doc="max or min for an extremum of a sweep, else None.")

    @property
    def orientation(self):
        """ω in radians (planar bodies) or the spheroid's unit axis (3,)."""
        o = self._data["orientation"]
        return numpy.array(o, dtype=float) if isinstance(o, list) else float(o)

    @property
    def contacts(self):
        """(K, d) array of the lattice vectors at which the bodies touch."""
        v = self._data["contact_vectors"]
        return numpy.array(v, dtype=float).reshape(len(v), -1)

    @property
    def basis(self):
        """The lattice's basis vectors as rows (before scaling)."""
        return numpy.array(_densest.lattice_basis(self.lattice_name))

    @property
    def lattice(self):
        """The lattice of the unit body: basis rows divided by the scale
        (2×2, rows λ1 and λ2, or 3×3)."""
        return self.basis / self.scale

    def packing(self):
        """The packing of a Shape body as a :class:`densest.Packing`: one
        particle per cell at the origin at angle ω, lattice
        :attr:`lattice` (``densest verify`` accepts its ``to_json()``)."""
        if self._shape is None:
            raise ValueError(f"{self.body}: only a Shape body gives a densest.Packing")
        lat = self.lattice
        data = {
            "format": "densest-packing",
            "format_version": 1,
            "phi": self._shape.area / abs(numpy.linalg.det(lat)),
            "basis": 1,
            "lattice": lat.tolist(),
            "particles": [{"x": 0.0, "y": 0.0, "theta": self.orientation}],
            "shape": json.loads(self._shape._rust.shape_json()),
        }
        return Packing(data, self._shape)

    def _outline(self):
        """The scaled, rotated body's outline (M, 2), planar bodies only."""
        s, w = self.scale, self.orientation
        if self.body == "ellipse":
            t = numpy.linspace(0, 2 * math.pi, 121)[:-1]
            pts = numpy.stack([self.aspect * numpy.cos(t), numpy.sin(t)], axis=1)
        elif self.body == "rectangle":
            hx = 0.5 * self.aspect
            pts = numpy.array([[-hx, -0.5], [hx, -0.5], [hx, 0.5], [-hx, 0.5]])
        else:
            pts = self._shape.outline(1e-3)
        c, sn = math.cos(w), math.sin(w)
        return s * pts @ numpy.array([[c, sn], [-sn, c]])

    def _repr_svg_(self):
        if isinstance(self._data["orientation"], list) or (self.body not in BODIES and self._shape is None):
            return None  # no picture of spheroids, nor of a Shape body read back without its Shape
        outline = self._outline()
        (ax, ay), (bx, by) = self.basis
        polys = []
        for i in range(-2, 3):
            for j in range(-2, 3):
                ox, oy = i * ax + j * bx, i * ay + j * by
                polys.append(" ".join(f"{ox + x:.5f},{-(oy + y):.5f}" for x, y in outline))
        r = 1.6 * max(math.hypot(ax, ay), math.hypot(bx, by))
        cell = f"0,0 {ax:.5f},{-ay:.5f} {ax + bx:.5f},{-(ay + by):.5f} {bx:.5f},{-by:.5f}"
        return (f'<svg xmlns="http://www.w3.org/2000/svg" width="320" viewBox="{-r} {-r} {2 * r} {2 * r}">'
                + "".join(f'<polygon points="{p}" fill="#8ab" stroke="#234" stroke-width="{r / 300:.5f}"/>'
                          for p in polys)
                + f'<polygon points="{cell}" fill="none" stroke="#c33" stroke-width="{r / 150:.5f}"/></svg>')

    def __repr__(self):
        x = "" if self.aspect is None else f" X={self.aspect:g}"
        return f"<densest.LatticePacking {self.body} on {self.lattice_name}{x} φ={self.phi:.12f}>"


class LatticeCurve:
    """A sweep of aspect ratios: φ(X) and the orientation at every point,
    and the local maxima and minima refined by golden-section search. Holds
    the JSON ``densest lattice --aspect-range ... --json`` prints (without
    the paths of the files the command writes)."""

    def __init__(self, data):
        self._data = data

    @staticmethod
    def from_json(text):
        """A sweep's text."""
        return LatticeCurve(json.loads(text))

    def to_json(self):
        """The sweep's text."""
        return json.dumps(self._data)

    body = property(lambda self: self._data.get("shape"), doc="The body's name.")
    lattice_name = property(lambda self: self._data.get("lattice"), doc="The lattice's name.")

    @property
    def points(self):
        """Every point of the sweep, in order of X."""
        return [LatticePacking({**p, "shape": self.body, "lattice": self.lattice_name}) for p in self._data["points"]]

    @property
    def singular(self):
        """The refined extrema (``.kind`` is ``max`` or ``min``), in order of X."""
        return [LatticePacking({**p, "shape": self.body, "lattice": self.lattice_name})
                for p in self._data["singular"]]

    @property
    def aspects(self):
        """(M,) array of the aspect ratios."""
        return numpy.array([p["aspect"] for p in self._data["points"]], dtype=float)

    @property
    def phi(self):
        """(M,) array of φ."""
        return numpy.array([p["phi"] for p in self._data["points"]], dtype=float)

    @property
    def best(self):
        """The densest point: the largest refined maximum or sampled point."""
        every = self._data["points"] + [p for p in self._data["singular"] if p["kind"] == "max"]
        return LatticePacking({**max(every, key=lambda p: p["phi"]), "shape": self.body,
                               "lattice": self.lattice_name})

    def _repr_svg_(self):
        x, y = self.aspects, self.phi
        log = x[0] > 0 and x[-1] / x[0] > 50
        u = numpy.log(x) if log else x
        lo, hi = y.min(), y.max()
        span = (hi - lo) or 1.0

        def at(ux, yv):
            return 10 + 300 * (ux - u[0]) / (u[-1] - u[0]), 190 - 180 * (yv - lo) / span

        line = " ".join("{:.2f},{:.2f}".format(*at(a, b)) for a, b in zip(u, y))
        dots = "".join('<circle cx="{:.2f}" cy="{:.2f}" r="3" fill="{}"/>'.format(
            *at(math.log(p["aspect"]) if log else p["aspect"], p["phi"]),
            "#c33" if p["kind"] == "max" else "#36c") for p in self._data["singular"])
        return (f'<svg xmlns="http://www.w3.org/2000/svg" width="320" height="200">'
                f'<polyline points="{line}" fill="none" stroke="#234"/>{dots}</svg>')

    def __repr__(self):
        return (f"<densest.LatticeCurve {self.body} on {self.lattice_name}: {len(self._data['points'])} points, "
                f"{len(self._data['singular'])} extrema, max φ {self.best.phi:.12f}>")


def _number(x):
    """A positive number from a number or text such as ``1/2``."""
    return float(Fraction(x)) if isinstance(x, str) else float(x)


def lattice(shape, lattice, aspect=None, aspect_range=None, spacing=None, progress=None):
    """The densest packing of one copy of ``shape`` per site of ``lattice``
    (``square``, ``hexagonal``; ``sc``, ``bcc``, ``fcc`` for the spheroid),
    all copies in one orientation: as ``densest lattice --shape ...
    --lattice ...``. ``shape`` is ``ellipse`` (semi-axes X and 1),
    ``rectangle`` (sides X and 1), ``spheroid`` (semi-axis X along its
    axis, 1 across), a convex centrally symmetric :class:`Shape`, or a
    shape file's path. With ``aspect=X`` (not for a Shape) it returns a
    :class:`LatticePacking`; with ``aspect_range=(A, B, N)`` (or
    ``"A:B:N"``) a :class:`LatticeCurve` of N ratios from A to B,
    ``spacing`` ``linear`` or ``log`` (default: log for spheroids, linear in
    2D), whose points run in parallel with the GIL released and
    ``progress(info)`` (done, total, stage: 0 points, 1 extrema) about five
    times a second; returning False stops the sweep (KeyboardInterrupt)."""
    name = None
    if isinstance(shape, (str, os.PathLike)) and str(shape) not in BODIES:
        name = str(shape)
        shape = Shape.from_file(shape)
    body = shape._rust if isinstance(shape, Shape) else shape
    if aspect_range is not None:
        if aspect is not None:
            raise ValueError("give aspect or aspect_range, not both")
        if isinstance(aspect_range, str):
            aspect_range = aspect_range.split(":")
            if len(aspect_range) != 3:
                raise ValueError("aspect_range: A:B:N")
        a, b, n = aspect_range
        text = _densest.lattice_sweep(body, lattice, _number(a), _number(b), int(n), spacing, name, progress)
        return LatticeCurve(json.loads(text))
    if spacing is not None:
        raise ValueError("spacing applies to a sweep (aspect_range)")
    x = None if aspect is None else _number(aspect)
    text = _densest.lattice_point(body, lattice, x, name)
    return LatticePacking(json.loads(text), shape if isinstance(shape, Shape) else None)
