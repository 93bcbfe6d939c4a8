"""Writes the records table of runs/records/README.md from records.csv.

Run by regenerate.sh after it gathers records.csv; by hand:
    python3 runs/records/table.py
The table replaces the lines between the README's `<!-- records table -->`
and `<!-- end records table -->` markers.
"""
import csv
import math
import pathlib
import re
import sys

HERE = pathlib.Path(__file__).resolve().parent
BEGIN, END = "<!-- records table -->", "<!-- end records table -->"
REUELAUX_K = 1 / math.sqrt(3)


def shape_name(family, param, value):
    v = float(value)
    if family == "regular_polygon":
        return f"regular {int(v)}-gon"
    if family == "fat_cross":
        return "fat cross w = " + ("1/3" if abs(v - 1 / 3) < 1e-9 else value)
    if family == "curved_triangle" and param == "k_prime":
        return f"concave curved triangle k′ = {value}"
    if family == "curved_triangle":
        if abs(v - REUELAUX_K) < 1e-12:
            return "Reuleaux triangle k = 1/√3"
        return f"curved triangle k = {value}"
    if family == "moon":
        kind = "crescent" if v < 0 else ("half-disk" if v == 0 else "gibbous moon")
        return f"{kind} k = {value}"
    return f"{family} {param} = {value}"


def short_source(source):
    """`AJT 2012, Table II` from the seed tables' long form (the CSV has `;`
    for the commas inside a field); a quoted phrase in parentheses is dropped."""
    s = source.replace("Atkinson-Jiao-Torquato 2012 (PRE 86; 031302; arXiv text 001)", "AJT 2012")
    s = re.sub(r"\s*\('[^)]*'\)$", "", s)
    return s.replace("; ", ", ")


def rows(records):
    for r in records:
        published = r["published_phi"]
        ahead = f"{float(r['phi']) - float(published):+.2e}" if published else ""
        structure = f"{r['primitive_basis']} {r['group']}" + (" certified" if r["certified"] == "true" else "")
        yield "| " + " | ".join([
            shape_name(r["family"], r["param"], r["value"]),
            f"{float(r['phi']):.10f}",
            r["basis"],
            structure,
            f"{float(published):.10f}".rstrip("0") if published else "",
            short_source(r["published_source"]) if published else "",
            ahead,
            f"{float(r['seconds']):.0f}",
        ]) + " |"


def main():
    with open(HERE / "records.csv", newline="") as f:
        records = list(csv.DictReader(f))
    table = [
        f"{len(records)} records.",
        "",
        "| shape | φ | N | structure | published φ | source | found − published | wall s |",
        "|---|---|---|---|---|---|---|---|",
        *rows(records),
    ]
    readme = HERE / "README.md"
    text = readme.read_text()
    if BEGIN not in text or END not in text:
        sys.exit(f"{readme}: no {BEGIN} … {END} markers to write the table between")
    head, rest = text.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    tmp = readme.with_suffix(".md.tmp")
    tmp.write_text(head + BEGIN + "\n" + "\n".join(table) + "\n" + END + tail)
    tmp.replace(readme)
    print(f"wrote the table of {len(records)} records into {readme}")


if __name__ == "__main__":
    main()
