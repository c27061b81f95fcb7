#!/usr/bin/env python3
"""The F-100 engine model of seed 003 (NASA CR-174797), Table 4-1, extracted from
the seed text into testdata/f100/model.json.

Usage:  python3 testdata/gen/f100.py PATH
where PATH is the text of NASA CR-174797 (Weiss, Pattipati, Willsky, Eterno &
Crawford 1985; docs/papers.md), extracted from the scanned report with its
Table 4-1 as printed; the committed testdata/f100/*.json are the source of truth.

The nominal matrices A (4x4), B (4x5), C (5x4), D (5x5) and the element standard
deviations DEL_A ... DEL_D are read between the "--- X (..) ---" markers of Table 4-1
(seed text lines 254-318). Table 4-1 is the canonical copy: Fig. C-2 (DESIGN's
input echo) differs in 17 entries by OCR digit confusions, and the p = 0 parity
vector of Table 4-2 matches only with Table 4-1's D (docs/papers/seed003.md R19).
D(1,2) is printed "0.0000000E-00" and read as 0.
"""
import json
import os
import re
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
if len(sys.argv) != 2:
    sys.exit(__doc__)
SEED = sys.argv[1]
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
                "Table 4-1 is canonical; Fig. C-2 differs by OCR digit confusions in 17 entries (docs/papers/seed003.md R19)",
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
        # Table 5-1 footer (seed lines 727-737): y_scaled = Y_physical / S_y, u_scaled = U / S_u.
        "scale_outputs": [1e4, 1.5e4, 550.0, 130.0, 1600.0],
        "scale_controls": [1.5e4, 5.0, 50.0, 10.0, 1.0],
        # Fig. C-2 (DESIGN's sample input, seed lines 3301-3306).  R is read
        # [1.96E-06, 6.49E-07, 1.5E-06, 4.86E-07, 1.82E-06]: R(1) printed 1.94E-04 is its
        # annotation "14 RPM", (14/1E4)^2 = 1.96E-06 (13.93 RPM gives 1.94E-06; docs/papers/seed003.md R1), and
        # R(5) printed 1.92E-06 is read 1.82E-06 (an 8/9 OCR confusion): with these two,
        # Table 5-5 (no random part) reproduces to 0.04 % and the Riccati gain of Table 5-2
        # to 0.2 %, against 2.3 % and 3.4 % with 1.94E-06 and 1.92E-06 (cargo xtask
        # reproduce seed003-table5-5, seed003-table5-2).
        "design_inputs": {
            "q": [5.343e-4, 1e-8, 1e-8, 1e-8, 1e-8],
            "r": [1.96e-6, 6.49e-7, 1.5e-6, 4.86e-7, 1.82e-6],
            "r_printed": [1.94e-4, 6.49e-7, 1.5e-6, 4.86e-7, 1.92e-6],
            "bias_sizes": [5.0e-3, 3.3333333e-3, 5.4545455e-3, 2.3076923e-2, 5.0e-3],
            "ensemble_size": 20,
            "true_model": False,
            "seed0_vax": 239457,
        },
        # Table 5-6 (seed lines 938-949), physical units.
        "base_points": {
            "x": [8900.0, 11700.0, 186.0, 139.0], "x_units": ["rpm", "rpm", "degF", "degF"],
            "u": [8000.0, 3.0, -25.0, 3.0, 0.0], "u_units": ["PPH", "ft^2", "deg", "deg", "%"],
            "y": [8900.0, 11700.0, 284.0, 42.5, 1343.0], "y_units": ["rpm", "rpm", "PSI", "PSI", "degF"],
            "bias_sizes": [50.0, 50.0, 3.0, 3.0, 8.0],
        },
    }
    out = os.path.join(ROOT, "testdata", "f100", "model.json")
    with open(out, "w") as fh:
        json.dump(doc, fh, indent=1)
        fh.write("\n")
    print("wrote", out)
    write_pla(lines)


def write_pla(lines):
    """Table A-2-1 (seed lines 1769-1777): continuous-time A (4x4) and C (5x4) of the
    F-100 at PLA 60/65/70 deg.  Each tab-separated group is a COLUMN (Fortran
    column-major print; docs/papers/seed003.md R20); "-4,827" is read -4.827."""
    start = next(i for i, l in enumerate(lines) if l.startswith("TABLE A-2-1."))
    rows = [l for l in lines[start:start + 10] if re.match(r"^(\d\d\S*)?\t", l)]
    assert len(rows) == 6, rows
    points = []
    for k, pla in enumerate((60, 65, 70)):
        mats = []
        for line in rows[2 * k:2 * k + 2]:
            groups = [g for g in line.split("\t")[1:] if re.search(r"\d", g)]
            cols = [[float(x.replace(",", ".")) for x in g.split()] for g in groups]
            mats.append([list(r) for r in zip(*cols)])
        a, c = mats
        assert len(a) == 4 and all(len(r) == 4 for r in a) and len(c) == 5 and all(len(r) == 4 for r in c)
        points.append({"pla_deg": pla, "a": a, "c": c, "lines": [lines.index(r) + 1 for r in rows[2 * k:2 * k + 2]]})
    doc = {
        "provenance": {
            "source": "seed 003 Appendix A, Table A-2-1 (Example 2.3)",
            "generator": "testdata/gen/f100.py",
            "readings": [
                "each printed group is a column (column-major): (A-I)/0.02 of Table 4-1 matches this reading (docs/papers/seed003.md R20)",
                "continuous-time matrices (eigenvalues in rad/s); no sample time is given in Appendix A",
                "A65(1,1) printed -4,827, read -4.827",
                "the text says PLA 60/65/75, the table 60/65/70; the table is used",
            ],
        },
        "states": ["N1", "N2", "TT410", "TT4.510"],
        "outputs": ["N1", "N2", "PT4", "PT6", "FTIT"],
        "points": points,
        # Table A-2-2 (seed lines 1798-1806): the published G (rows = parity vectors over
        # [Y(k-2); Y(k-1); Y(k)]), shown beside the computed one, not asserted.
        "table_a_2_2": [[float(x) for x in l.split("\t")[1:]] for l in lines if re.match(r"^[1-5]\.\t", l)],
    }
    assert len(doc["table_a_2_2"]) == 5 and all(len(r) == 15 for r in doc["table_a_2_2"])
    out = os.path.join(ROOT, "testdata", "f100", "pla.json")
    with open(out, "w") as fh:
        json.dump(doc, fh, indent=1)
        fh.write("\n")
    print("wrote", out)


if __name__ == "__main__":
    main()
