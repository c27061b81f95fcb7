#!/usr/bin/env python3
"""The published parity tables of seed 003 (NASA CR-174797), extracted from the
seed text into testdata/seed003/published.json, each vector in fdcert's window
ordering [y(k-p) .. y(k), u(k-p) .. u(k)] with the line numbers it came from.

Usage:  python3 testdata/gen/seed003_tables.py PATH
where PATH is the text of NASA CR-174797 (Weiss, Pattipati, Willsky, Eterno &
Crawford 1985; docs/papers.md) extracted from the scanned report; the committed
testdata/seed003/published.json is the source of truth.

Tables: 4-2 (left null space of M_p, p = 0, 1), 4-3 (robust redundancy, the 10
smallest eigenvalues of C0 over p = 0, 1), 4-4 (robust detection, p = 0, 1),
5-1 (= the p = 0 rows of 4-4; FTIT of check 1 printed 0.4456 there, 0.4465 in
Table 4-4), and the quoted largest eigenvalues of C0 (5.62 for p = 0, 8.60 for
p = 1; seed line 368).

Layouts: in Tables 4-2 and 4-4 a p = 1 check takes two lines (k-1, then k); in
Table 4-3 each cell of a p = 1 check holds two numbers (k-1, k).  The
underlining of Table 4-4 (<u>..</u>) is dropped.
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
NO = NC = 5


def numbers(cells):
    return [float(re.sub(r"</?u>", "", c)) for c in cells]


def window_vector(p, lines_of_numbers):
    """lines_of_numbers[k] = the 10 coefficients (5 sensors, 5 controls) at sample k-p+k."""
    y = [x for row in lines_of_numbers for x in row[:NO]]
    u = [x for row in lines_of_numbers for x in row[NO:]]
    assert len(y) == (p + 1) * NO and len(u) == (p + 1) * NC
    return y + u


def find(lines, prefix):
    return next(i for i, l in enumerate(lines) if l.startswith(prefix))


def table_4_2(lines):
    start = find(lines, "TABLE 4-2.")
    rows, i = [], start
    while i < start + 30:
        cells = lines[i].split("\t")
        if cells[0] in ("0", "1") and len(cells) == 11:
            p = int(cells[0])
            block = [numbers(cells[1:])]
            if p == 1:
                block.append(numbers(lines[i + 1].split("\t")[1:]))
            rows.append({"p": p, "w": window_vector(p, block), "line": i + 1})
            i += p + 1
        else:
            i += 1
    assert [r["p"] for r in rows] == [1, 1, 0, 1, 1, 1, 1], rows
    return rows


def table_4_3(lines):
    start = find(lines, "TABLE 4-3.")
    rows = []
    for i in range(start, start + 20):
        cells = lines[i].split("\t")
        if cells[0] in ("0", "1") and len(cells) == 12 and "E" in cells[1]:
            p = int(cells[0])
            per_cell = [c.split() for c in cells[2:]]
            assert all(len(c) == p + 1 for c in per_cell), (i, per_cell)
            block = [[float(c[k]) for c in per_cell] for k in range(p + 1)]
            rows.append({"p": p, "metric": float(cells[1]), "w": window_vector(p, block), "line": i + 1})
    assert len(rows) == 10
    return rows


def detection_table(lines, prefix, expected):
    start = find(lines, prefix)
    rows, i = [], start
    while i < start + 25 and len(rows) < expected:
        cells = lines[i].split("\t")
        if len(cells) == 13 and cells[0] in "12345" and cells[1] in ("0", "1"):
            p = int(cells[1])
            block = [numbers(cells[3:])]
            if p == 1:
                block.append(numbers(lines[i + 1].split("\t")[3:]))
            rows.append({"sensor": int(cells[0]), "p": p, "metric": float(cells[2]), "w": window_vector(p, block),
                         "line": i + 1})
            i += p + 1
        else:
            i += 1
    assert len(rows) == expected
    return rows


def distance_table(lines, prefix):
    """Rows 1+, 1-, 2+, ... 5-; row j+/- holds B against no failure (column 0) and the
    positive failures of sensors 1 .. j-1.  "3.731+00" (Table 5-5) lost its E."""
    start = find(lines, prefix)
    rows, i = [], start + 1
    while len(rows) < 10:
        found = re.findall(r"-?\d+\.\d+E?[+-]\d\d", lines[i])
        if found:
            values = [float(x if "E" in x else x[:-3] + "E" + x[-3:]) for x in found]
            sensor, sign = len(rows) // 2 + 1, "+" if len(rows) % 2 == 0 else "-"
            assert len(values) == sensor, (i, lines[i])
            rows.append({"sensor": sensor, "sign": sign, "values": values, "line": i + 1})
        i += 1
    return rows


def table_5_8(lines):
    start = find(lines, "TABLE 5-8.")
    models, i = [], start + 1
    while len(models) < 5:
        cells = lines[i].split("\t")
        if cells[0] in ("N1", "N2", "PT4", "PT6", "FTIT"):
            rows = [numbers(cells[2:])] + [numbers(lines[i + r].split("\t")[2:]) for r in range(1, 6)]
            assert all(len(r) == 6 for r in rows), (i, rows)
            models.append({"sensor": cells[0], "metric": float(cells[1]), "ar": [r[0] for r in rows],
                           "ma": [r[1:] for r in rows], "line": i + 1})
            i += 6
        else:
            i += 1
    return models


def gain(lines):
    start = find(lines, "TABLE 5-2.")
    rows = [numbers(l.split("\t")) for l in lines[start:start + 8] if re.match(r"^-?\d\.\d+E", l)]
    assert len(rows) == 4 and all(len(r) == 5 for r in rows)
    return {"k": rows, "line": start + 1, "continuous_eigenvalues": [-40.0, -6.0, -2.0, -0.8]}


def main():
    lines = open(SEED, encoding="utf-8").read().splitlines()
    doc = {
        "provenance": {
            "source": "seed 003 (NASA CR-174797) Tables 4-2, 4-3, 4-4, 5-1 and line 368",
            "seed_file": os.path.basename(SEED),
            "generator": "testdata/gen/seed003_tables.py",
            "ordering": "window [y(k-p)..y(k), u(k-p)..u(k)], y = [N1, N2, PT4, PT6, FTIT], u = [WF, AJ, FGV, SVA, BLC]",
        },
        "table_4_2": table_4_2(lines),
        "table_4_3": table_4_3(lines),
        "table_4_4": detection_table(lines, "TABLE 4-4.", 10),
        "table_5_1": detection_table(lines, "TABLE 5-1", 5),
        "table_5_2": gain(lines),
        "table_5_3": distance_table(lines, "TABLE 5-3."),
        "table_5_4": distance_table(lines, "TABLE 5-4."),
        "table_5_5": distance_table(lines, "TABLE 5-5."),
        "table_5_7": distance_table(lines, "TABLE 5-7."),
        "table_5_8": table_5_8(lines),
        # Sec. 5.2 (seed line 811): the expected KF residual (x 1000, scaled) under a 50 rpm N1 bias.
        "kf_mean_n1_bias_x1000": {"values": [4.1, -0.4, -0.3, -0.2, 1.5], "line": find(lines, "With no sensor noise and measurable") + 1},
        "largest_eigenvalues": {"p0": 5.62, "p1": 8.60, "line": find(lines, "Table 4-3 shows the 10 best") + 1},
        # OCR damage found by the unit-norm test (every printed check is a unit vector) and
        # the readings used; index = position in the window vector above.
        "readings": [
            {"table": "table_4_3", "row": 5, "index": 8, "printed": 0.9921, "read": 0.0,
             "why": "PT6(k) of check 6: with 0.9921 the vector has norm 1.409; with the entry near 0 it is 1.0000 "
                    "(the value itself is lost; 0 is within 0.01 of it)"},
            {"table": "table_4_3", "row": 9, "index": 4, "printed": 0.264, "read": 0.0264,
             "why": "FTIT of check 10 is printed with three decimals; 0.0264 restores the unit norm (1.0339 -> 1.0000)"},
            {"table": "table_5_1", "row": 0, "index": 4, "printed": 0.4456, "read": 0.4465,
             "why": "Table 4-4 prints 0.4465 for the same check; with 0.4456 the norm is 0.9996, with 0.4465 1.0000"},
        ],
        "unreadable": [
            {"table": "table_4_2", "rows": [0, 5],
             "why": "rows 1 and 6 repeat values (-0.1272 twice in row 1 and again in row 6, 0.0352 twice) and row 1 "
                    "has norm 0.883; no line recombination places them in the null space"},
        ],
    }
    out = os.path.join(ROOT, "testdata", "seed003", "published.json")
    with open(out, "w") as fh:
        json.dump(doc, fh, indent=1)
        fh.write("\n")
    for name in ("table_4_2", "table_4_3", "table_4_4", "table_5_1"):
        norms = [round(sum(x * x for x in r["w"]) ** 0.5, 4) for r in doc[name]]
        print(name, "vector norms", norms)
    print("wrote", out)


if __name__ == "__main__":
    main()
