#!/usr/bin/env bash
# Whole-command timings of `densest run SHAPE` with its defaults (4 seeds,
# N = 1…6) for the shapes of issue 14, one after another:
#   bash benches/run_defaults.sh [DENSEST] > benches/results/run_defaults.csv
# Columns: shape, set, wall_s, user_s, sys_s, phi, basis, group, certified,
# reference, reference_phi.
set -euo pipefail
cd "$(dirname "$0")/.."
densest=${1:-target/release/densest}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
echo "shape,set,wall_s,user_s,sys_s,phi,basis,group,certified,reference,reference_phi"
while read -r shape set; do
  args=(run "shapes/$shape.toml" --json --out "$out/run")
  [ "$set" != "-" ] && args+=(--set "$set")
  /usr/bin/time -f "%e %U %S" -o "$out/time" "$densest" "${args[@]}" > "$out/json"
  read -r wall user sys < "$out/time"
  python3 - "$out/json" "$shape" "$set" "$wall" "$user" "$sys" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
b = d["best"]
s = b.get("structure", {})
r = d.get("reference") or {}
print(",".join(str(x) for x in [sys.argv[2], sys.argv[3], sys.argv[4], sys.argv[5], sys.argv[6],
      f"{b['phi']:.12f}", b["basis"], s.get("group", ""), s.get("certified", ""), r.get("id", ""), r.get("phi", "")]))
PY
  rm -rf "$out/run"
done <<'LIST'
pentagon -
pentagon sides=7
octagon -
fat_cross w=0.3
fat_cross w=0.55
curved_triangle k=0.1
curved_triangle k=0.3
curved_triangle k=0.7
curved_triangle k=0.5773502691896258
moon k=0.5
crescent k=-0.5
LIST
