#!/usr/bin/env bash
# Regenerates runs/records: runs every records sweep (resuming one that was
# cut short), then gathers their CSVs into records.csv (and its table into
# README.md) and writes tests/check_records.toml. From anywhere:
#   bash runs/records/regenerate.sh
# DENSEST=path/to/densest uses that binary instead of building one;
# SWEEPS="polygons fat_crosses" runs only those sweeps (records.csv still
# gathers every sweep that has a sweep.csv).
set -euo pipefail
cd "$(dirname "$0")/../.."
if [ -z "${DENSEST:-}" ]; then
  cargo build --release --quiet
  DENSEST=target/release/densest
fi
ALL="polygons fat_crosses curved_triangles concave_triangles moons"
for name in ${SWEEPS:-$ALL}; do
  "$DENSEST" sweep "runs/records/$name.toml" --out "runs/records/$name"
done
GATHERED=""
for name in $ALL; do
  if [ -f "runs/records/$name/sweep.csv" ]; then GATHERED="$GATHERED $name"; fi
done
# records.csv: every sweep's rows under one header, packing paths from here.
out=runs/records/records.csv.tmp
first=1
for name in $GATHERED; do
  csv="runs/records/$name/sweep.csv"
  if [ $first = 1 ]; then
    head -n 1 "$csv" > "$out"
    first=0
  elif [ "$(head -n 1 "$csv")" != "$(head -n 1 "$out")" ]; then
    echo "$csv: its columns differ from the other sweeps' (are all sweeps over the same sizes?)" >&2
    exit 1
  fi
  tail -n +2 "$csv" | awk -F, -v OFS=, -v dir="$name" '{ $10 = dir "/" $10; print }' >> "$out"
done
mv "$out" runs/records/records.csv
echo "wrote runs/records/records.csv ($(($(wc -l < runs/records/records.csv) - 1)) records)"
python3 runs/records/table.py
# check.toml: every record as a `densest check` case that must reach it
# again (found φ at least the record's, to the CSV's 12 decimals; a record
# below its published value must stay within 5e-7 of it).
QUICK="record-polygons-sides8 record-fat_crosses-w0.55"
cases=tests/check_records.toml.tmp
{
  echo "# Written by runs/records/regenerate.sh from records.csv: every record as a"
  echo "# \`densest check\` case, run at its basis size N (with N's divisors, which"
  echo "# reproduces the N = 1…6 search's packing at N)."
  for name in $GATHERED; do
    # Paths relative to tests/, where the case file lies.
    shape=$(sed -n 's/^shape = "\.\.\/\.\.\/\(.*\)"$/..\/\1/p' "runs/records/$name.toml")
    if [ -z "$shape" ]; then
      # A sweep over a run file: that file.
      run=$(sed -n 's/^run = "\(.*\)"$/\1/p' "runs/records/$name.toml")
      shape=$(realpath -m --relative-to=tests "runs/records/$run")
    fi
    tail -n +2 "runs/records/$name/sweep.csv" | awk -F, -v sweep="$name" -v shape="$shape" -v quick=" $QUICK " '
      {
        case = "record-" sweep "-" $2 $3
        printf "\n[[case]]\nname = \"%s\"\nrun = \"%s\"\nset = { %s = %s }\nbasis = \"%s\"\nseeds = %s\n", case, shape, $2, $3, $5, $12
        if ($15 != "") printf "reference = \"%s\"\n", $15
        printf "kind = \"at_least\"\nfloor = %s\n", $4
        printf "tolerance = %s\n", ($8 != "" && $4 < $8) ? "5e-7" : "1e-12"
        if (index(quick, " " case " ")) print "quick = true"
      }'
  done
} > "$cases"
mv "$cases" tests/check_records.toml
echo "wrote tests/check_records.toml"
