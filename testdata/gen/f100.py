#!/usr/bin/env python3
"""The F-100 engine model of seed 003 (NASA CR-174797), Table 4-1, extracted from
the seed text into testdata/f100/model.json.

Usage:  python3 testdata/gen/f100.py [path/to/003_507e26eca991e210.txt]
(default: ../shared/seeds/ relative to the repository root).

The nominal matrices A (4x4), B (4x5), C (5x4), D (5x5) and the element standard
deviations DEL_A ... DEL_D are read between the "--- X (..) ---" markers of Table 4-1
(seed text lines 254-318). Table 4-1 is the canonical copy: Fig. C-2 (DESIGN's
input echo) differs in 17 entries by OCR digit confusions, and the p = 0 parity
vector of Table 4-2 matches only with Table 4-1's D (shared/seeds/NOTES-003.md, 4.2).
D(1,2) is printed "0.0000000E-00" and read as 0.
"""
import json
import os
import re
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
SEED = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "..", "shared", "seeds", "003_507e26eca991e210.txt")
SHAPES = {"A": (4, 4), "B": (4, 5), "C": (5, 4), "D": (5, 5),
          "DEL A": (4, 4), "DEL B": (4, 5), "DEL C": (5, 4), "DEL D": (5, 5)}


def main():
    lines = open(SEED, encoding="utf-8").read().splitlines()
    start = next(i for i, l in enumerate(lines) if l.startswith("TABLE 4-1. DETAILS OF F-100 ENGINE MODEL"))
    mats, current, first_line = {}, None, {}
    for i in range(start, start + 80):
        m = re.match(r"^-+\s*(DEL [ABCD]|[ABCD]) \(", lines[i])
        if m:
            current = m.group(1)
            mats[current] = []
            first_line[current] = i + 1
            continue
        if current and re.match(r"^\s*-?\d", lines[i]):
            row = [float(x) for x in lines[i].split()]
            mats[current].append(row)
    for name, (r, c) in SHAPES.items():
        rows = mats[name]
        assert len(rows) == r and all(len(x) == c for x in rows), (name, rows)
    doc = {
        "provenance": {
            "source": "seed 003 (Weiss, Pattipati, Willsky, Eterno, Crawford, NASA CR-174797, 1985), Table 4-1",
            "seed_file": os.path.basename(SEED),
            "lines": {k: first_line[k] for k in SHAPES},
            "generator": "testdata/gen/f100.py",
            "readings": [
                "Table 4-1 is canonical; Fig. C-2 differs by OCR digit confusions in 17 entries (NOTES-003 4.2)",
                "D(1,2) printed 0.0000000E-00, read as 0",
            ],
        },
        "operating_point": "PLA = 83 deg, M = 0.6, h = 10,000 ft (the report's wording)",
        "dt": 0.02,
        "states": ["N1", "N2", "Tt4", "Tt4.5"],
        "controls": ["WF", "AJ", "FGV", "SVA", "BLC"],
        "outputs": ["N1", "N2", "PT4", "PT6", "FTIT"],
        "a": mats["A"], "b": mats["B"], "c": mats["C"], "d": mats["D"],
        "del_a": mats["DEL A"], "del_b": mats["DEL B"], "del_c": mats["DEL C"], "del_d": mats["DEL D"],
    }
    out = os.path.join(ROOT, "testdata", "f100", "model.json")
    with open(out, "w") as fh:
        json.dump(doc, fh, indent=1)
        fh.write("\n")
    print("wrote", out)


if __name__ == "__main__":
    main()
