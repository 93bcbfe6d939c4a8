"""Packings of growing disks in a container (densest-billiards):
``billiards`` and its result ``Billiards``."""

import json
import math

import numpy

from . import _densest
from ._asc import _read_back

CONTAINERS = ("torus", "strip", "hexagon", "square", "circle", "triangle")


class Billiards:
    """The best packing of a ``densest billiards`` run: disks in a torus,
    strip, periodic hexagon, or a hard-walled square, circle or triangle,
    with the run's search summary. Holds the JSON ``densest billiards``
    writes as ``best.json`` (``densest convert`` turns it into GSD)."""

    def __init__(self, data):
        if "best" not in data:  # a packing object by itself
            data = {"best": data}
        self._data = data
        self._grains = None

    @staticmethod
    def from_json(text):
        """A billiards result's text (``best.json``, or ``densest billiards --json``)."""
        data = json.loads(text)
        best = data.get("best", data)
        if best.get("container") not in CONTAINERS or "disks" not in best:
            raise ValueError("not a billiards packing (no container and disks)")
        return Billiards(data)

    def to_json(self):
        """The result's text, as ``densest billiards`` writes ``best.json``."""
        return json.dumps(self._data, indent=2)

    @property
    def _best(self):
        return self._data["best"]

    phi = property(lambda self: float(self._best["phi"]), doc="Packing fraction (disk area over container area).")
    n = property(lambda self: int(self._best["n"]), doc="Number of disks.")
    container = property(lambda self: self._best["container"], doc="Container name.")
    aspect = property(lambda self: self._best.get("aspect"), doc="Height over width (torus, strip), else None.")
    seed = property(lambda self: self._best.get("seed"), doc="The seed that found it.")
    rate = property(lambda self: self._best.get("rate"), doc="Its expansion rate E.")
    certified = property(lambda self: self._best.get("certified"),
                         doc="Whether the contact LP certifies it jammed (None: not polished).")
    contacts = property(lambda self: int(self._best["contacts"]), doc="Number of contacts.")
    grains = property(lambda self: dict(self._best["grains"]), doc="Grain statistics (crystalline fraction, ...).")
    crystalline_fraction = property(lambda self: float(self._best["grains"]["crystalline_fraction"]),
                                    doc="Fraction of the disks with enough neighbours and |ψ6| above threshold.")
    confidence = property(lambda self: dict(self._data.get("confidence") or {}),
                          doc="Distinct packings, seeds at the best, runs.")
    runs = property(lambda self: list(self._data.get("runs") or []), doc="Every seed's result.")
    reference = property(lambda self: self._data.get("reference"), doc="The best known φ, when given.")
    interrupted = property(lambda self: bool(self._data.get("interrupted", False)), doc="Stopped early.")
    grain_definition = property(lambda self: dict(self._data.get("grain_definition") or {}),
                                doc="The thresholds of the grain analysis.")

    @property
    def positions(self):
        """(N, 2) array of centres, container coordinates."""
        return numpy.array([[d["x"], d["y"]] for d in self._best["disks"]], dtype=float).reshape(-1, 2)

    @property
    def radii(self):
        """(N,) array of radii."""
        return numpy.array([d["r"] for d in self._best["disks"]], dtype=float)

    @property
    def radius(self):
        """The disks' radius (with an enlarged disk: the others')."""
        return float(self.radii.min())

    @property
    def rattlers(self):
        """Indices of the disks that carry no load."""
        return numpy.array(self._best.get("rattler_ids", []), dtype=int)

    @property
    def box(self):
        """The container: ``origin``, ``basis`` (2×2, rows; the periodic
        cell or the parallelogram covering the walls), ``periodic`` per
        basis row, and ``area``."""
        origin, basis, periodic, area = _densest.container_frame(self.container, self.aspect)
        return {"origin": numpy.array(origin), "basis": numpy.array(basis), "periodic": tuple(periodic),
                "area": area}

    def _grain_analysis(self):
        if self._grains is None:
            disks = [(d["x"], d["y"], d["r"]) for d in self._best["disks"]]
            self._grains = _densest.disk_grains(self.container, self.aspect, disks)
        return self._grains

    @property
    def psi6(self):
        """(N,) complex array: each disk's ψ6 over its neighbours (centres
        within ``grain_definition['neighbour_cutoff']`` contact distances)."""
        return numpy.array([complex(re, im) for re, im in self._grain_analysis()[0]])

    @property
    def crystalline(self):
        """(N,) bool array: the disks counted crystalline."""
        return numpy.array(self._grain_analysis()[2], dtype=bool)

    def to_hoomd(self):
        """``(shape, frame)``: the first type's HOOMD ``Sphere`` dictionary
        and the ``gsd.hoomd.Frame`` of :meth:`to_gsd`'s file (all types'
        shapes are ``frame.particles.type_shapes``)."""
        return _read_back(self.to_gsd)

    def to_gsd(self, path):
        """Writes the packing as the one-frame GSD file ``densest billiards
        --gsd`` writes (HOOMD schema, Lz = 0; the container's periodic cell,
        or its extent plus a diameter along walls; ``Sphere`` shapes, one
        type per diameter; box and positions scaled out by the smallest
        factor found that leaves the float32 values overlap-free,
        ``log/densest/scale``; the exact values and this result's JSON
        under ``log/densest/``)."""
        _densest.write_disks_gsd(str(path), self.to_json())

    def _outline(self):
        """The container's boundary as SVG markup (y up, flipped later)."""
        c = self.container
        if c == "circle":
            return '<circle cx="0" cy="0" r="1"/>'
        if c == "hexagon":
            pts = [(math.cos(math.radians(30 + 60 * k)), math.sin(math.radians(30 + 60 * k))) for k in range(6)]
        elif c == "triangle":
            pts = [(0, 0), (1, 0), (0.5, math.sqrt(3) / 2)]
        else:
            (ax, ay), (bx, by) = self.box["basis"]
            o = self.box["origin"]
            pts = [tuple(o), (o[0] + ax, o[1] + ay), (o[0] + ax + bx, o[1] + ay + by), (o[0] + bx, o[1] + by)]
        return '<polygon points="' + " ".join(f"{x:.6f},{y:.6f}" for x, y in pts) + '"/>'

    def _repr_svg_(self):
        box = self.box
        (ax, ay), (bx, by) = box["basis"]
        pa, pb = box["periodic"]
        shifts = [(i * ax + j * bx, i * ay + j * by)
                  for i in ((-1, 0, 1) if pa else (0,)) for j in ((-1, 0, 1) if pb else (0,))]
        circles = "".join(f'<circle cx="{x + dx:.6f}" cy="{y + dy:.6f}" r="{r:.6f}"/>'
                          for (x, y), r in zip(self.positions, self.radii) for dx, dy in shifts)
        outline = self._outline()
        lo = numpy.minimum(box["origin"], box["origin"] + box["basis"].sum(axis=0)) - 0.05
        hi = numpy.maximum(box["origin"], box["origin"] + box["basis"].sum(axis=0)) + 0.05
        if self.container == "hexagon":
            lo, hi = numpy.array([-1.05, -1.05]), numpy.array([1.05, 1.05])
        w = hi - lo
        sw = w.max() / 400
        return (f'<svg xmlns="http://www.w3.org/2000/svg" width="320" viewBox="{lo[0]:.6f} {-hi[1]:.6f} '
                f'{w[0]:.6f} {w[1]:.6f}"><defs><clipPath id="c">{outline}</clipPath></defs>'
                f'<g transform="scale(1,-1)"><g clip-path="url(#c)" fill="#8ab" stroke="#234" '
                f'stroke-width="{sw:.6f}">{circles}</g><g fill="none" stroke="#c33" stroke-width="{2 * sw:.6f}">'
                f'{outline}</g></g></svg>')

    def __repr__(self):
        return (f"<densest.Billiards φ={self.phi:.12f} n={self.n} {self.container}"
                f"{' interrupted' if self.interrupted else ''}>")


def billiards(container, n=None, seeds=None, first_seed=None, rate=None, aspect=None, stop=None, window=None,
              max_collisions=None, hex=None, shrink=None, enlarge=None, restarts=None, shake=None, polish=True,
              reference_phi=None, progress=None):
    """Packs ``n`` disks that grow until they jam in ``container`` (torus,
    strip, hexagon, square, circle, triangle), from seeds ``first_seed``
    (default 0) on: the same options, defaults and seeds as ``densest
    billiards --container ... --n ... --seeds ... --seed ...`` (up to 64
    disks: 16 seeds on the rate ladder, 3 restarts each; else one seed at
    E = 0.001), so the same seed gives the same packing. Options as the
    command's flags: ``rate`` (E), ``aspect`` (torus, strip), ``stop``,
    ``window``, ``max_collisions``, ``hex`` ("ROWSxPER_ROW" or "K"),
    ``shrink``, ``enlarge`` (λ), ``restarts``, ``shake``, ``polish``
    (False is ``--no-polish``), ``reference_phi``. Seeds run in parallel
    with the GIL released; ``progress(info)`` is called about five times a
    second with the latest window's report (seed, run, runs, phi,
    collisions, pressure, seeds_done, seeds); returning False stops every
    seed where it is, as Ctrl-C does."""
    text = _densest.billiards(container, n=n, seeds=seeds, first_seed=first_seed, rate=rate, aspect=aspect,
                              stop=stop, window=window, max_collisions=max_collisions, hex=hex, shrink=shrink,
                              enlarge=enlarge, restarts=restarts, shake=shake, polish=polish,
                              reference_phi=reference_phi, callback=progress)
    return Billiards(json.loads(text))
