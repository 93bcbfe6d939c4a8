#!/bin/sh
# Instructions (Ir) and simulated branch mispredictions (Bm) per call, for
# `overlaps` and for parry where it has the shape, on every pair and pose set
# of the overlap bench, under callgrind.
# Usage: crates/shapes/benches/counts.sh POSE_DIR [BIN]
# POSE_DIR is written on the first run and reused, so that A/B runs see the
# same poses.
set -eu
dir=$1
bin=${2:-$(cargo bench -p densest-shapes --bench counts --no-run 2>&1 | sed -n 's/.*(\(.*counts-[0-9a-f]*\)).*/\1/p')}
[ -f "$dir/names.txt" ] || { mkdir -p "$dir"; "$bin" gen "$dir" >"$dir/names.txt"; }
printf 'kind\tdensest Ir\tBm\tparry Ir\tBm\tpair\n'
while IFS="$(printf '\t')" read -r p name; do
  for kind in uniform near; do
    row="$kind"
    for who in densest parry; do
      out=$(mktemp)
      valgrind --tool=callgrind --branch-sim=yes --callgrind-out-file="$out" --toggle-collect='*run_batch*' \
        "$bin" run "$dir" "$p" "$kind" "$who" >/dev/null 2>&1 || true
      # events: Ir Bc Bcm Bi Bim
      row="$row\t$(sed -n 's/^summary: *//p' "$out" | awk '{ if ($1 > 0) printf "%.0f\t%.1f", $1 / 4096, ($3 + $5) / 4096; else printf "-\t-" }')"
      rm -f "$out"
    done
    printf '%b\t%s\n' "$row" "$name"
  done
done <"$dir/names.txt"
