# Writes coxeter_solids.txt: `pip install coxeter`, then `python3 coxeter_solids.py`.
import coxeter
from coxeter.families import PlatonicFamily, ArchimedeanFamily
names = {'Snub Cuboctahedron': 'snub_cube', 'Snub Icosidodecahedron': 'snub_dodecahedron'}
lines = ["# The 5 Platonic and 13 Archimedean solids' vertices as coxeter %s (PyPI) gives them:" % coxeter.__version__,
         "# coxeter.families.PlatonicFamily / ArchimedeanFamily .get_shape(name).vertices, each line",
         "# `our_name: vertices = [[x, y, z], ...]` (repr of the float64 values, coxeter's own scale).",
         "# Written by `python3 coxeter_solids.py` (beside it) with coxeter installed; read by tests/coxeter.rs."]
for fam in (PlatonicFamily, ArchimedeanFamily):
    for name in sorted(fam.data.keys()):
        shape = fam.get_shape(name)
        ours = names.get(name, name.lower().replace(' ', '_'))
        vs = ", ".join("[%s]" % ", ".join(repr(float(c)) for c in v) for v in shape.vertices)
        lines.append("%s: vertices = [%s]" % (ours, vs))
open('/work/wt-solids/crates/solids/tests/data/coxeter_solids.txt', 'w').write("\n".join(lines) + "\n")
