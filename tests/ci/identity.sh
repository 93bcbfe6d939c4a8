#!/usr/bin/env bash
# Runs one `densest` binary over the reference inputs and writes everything a
# before/after comparison needs into OUT:
#   OUT/run/T<threads>/<name>/best.json   every ASC run file in runs/ (not billiards_*,
#                                          sweep_*), --seeds 2, at 1 and 2 threads
#   OUT/billiards/<name>.json              the billiards reference cases, --seeds 2 --json
#   OUT/sweep/sweep.csv                    runs/sweep_ci_fat_cross.toml (and its points' best.json)
#   OUT/check.txt                          `densest check --quick` (timings cut off)
# Usage: tests/ci/identity.sh BIN OUT   (from the repository root)
# Compare two outputs with: tests/ci/identity.sh --compare OUT_A OUT_B
set -u
if [ "${1:-}" = "--compare" ]; then
    a=$2; b=$3; bad=0
    for f in $(cd "$a" && find . -name best.json -o -name check.txt | sort); do
        if cmp -s "$a/$f" "$b/$f"; then echo "same      $f"; else echo "DIFFERENT $f"; bad=1; fi
    done
    # The last two columns of sweep.csv are the wall and CPU time a point took.
    f=sweep/sweep.csv
    if cmp -s <(sed 's/,[^,]*,[^,]*$//' "$a/$f") <(sed 's/,[^,]*,[^,]*$//' "$b/$f"); then
        echo "same      $f (but the seconds columns)"
    else
        echo "DIFFERENT $f"; bad=1
    fi
    for f in $(cd "$a" && find billiards -name '*.json' | sort); do
        # Only the packing: timings differ from run to run.
        ja=$(jq -c '[.best.phi, .best.disks, [.runs[].phi]]' "$a/$f")
        jb=$(jq -c '[.best.phi, .best.disks, [.runs[].phi]]' "$b/$f")
        if [ "$ja" = "$jb" ]; then echo "same      $f (best disks, phi)"; else echo "DIFFERENT $f"; bad=1; fi
    done
    exit $bad
fi
bin=$(realpath "$1"); out=$2
mkdir -p "$out"
for threads in 1 2; do
    for f in runs/*.toml; do
        name=$(basename "$f" .toml)
        case $name in billiards_* | sweep_*) continue ;; esac
        RAYON_NUM_THREADS=$threads "$bin" run "$f" --seeds 2 --out "$out/run/T$threads/$name" >/dev/null \
            || echo "run $f failed" >&2
    done
done
for name in billiards_square_10 billiards_triangle_16 billiards_torus_56; do
    mkdir -p "$out/billiards"
    "$bin" billiards "runs/$name.toml" --seeds 2 --json >"$out/billiards/$name.json" || echo "billiards $name failed" >&2
done
rm -rf "$out/sweep.tmp"
"$bin" sweep runs/sweep_ci_fat_cross.toml --out "$out/sweep.tmp" >/dev/null || echo "sweep failed" >&2
mkdir -p "$out/sweep" && cp "$out/sweep.tmp/sweep.csv" "$out/sweep/sweep.csv"
# The seconds columns are the only ones that vary between runs.
"$bin" check --quick | awk '{ if (NF >= 7 && $1 != "case") { $6 = "-" } print }' >"$out/check.txt"
