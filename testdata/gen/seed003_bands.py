#!/usr/bin/env python3
"""Independent check of the seed 003 ensemble bands (numpy generator and code, not
fdcert's): where the published p = 0 robust-detection metrics of Table 4-4 sit in
the distribution over 20 000 ensembles of NL = 20 models drawn by eq. (C-2), under
Table 4-1's data and under Fig. C-2's (whose D and DEL_D differ by OCR digits).

Usage:  python3 testdata/gen/seed003_bands.py   (writes testdata/seed003/bands_numpy.json; ~5 s)
"""
import json
import os

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
DRAWS, L, SEED = 20000, 20, 5
PUBLISHED = [4.487e-2, 2.231e-2, 2.266e-2, 8.543e-1, 4.391e-2]


def data():
    d = json.load(open(os.path.join(ROOT, "testdata", "f100", "model.json")))
    table = {k: np.array(d[k]) for k in ("c", "d", "del_c", "del_d")}
    fig = {k: v.copy() for k, v in table.items()}
    fig["d"][2, 1], fig["d"][3, 1], fig["d"][4, 1] = -0.4200363, -0.5317052, 0.5614369
    fig["del_d"][2, 3], fig["del_d"][3, 0], fig["del_d"][3, 1], fig["del_d"][3, 4] = 3.9286349e-3, 6.5492008e-3, 2.4839703e-2, 4.1060739e-2
    return {"table_4_1": table, "fig_c_2": fig}


def metrics(m, rng):
    """p = 0: N = [[C, D], [0, I]] only involves C and D."""
    out = np.empty((DRAWS, 5))
    for k in range(DRAWS):
        cs = m["c"] + m["del_c"] * rng.standard_normal((L,) + m["c"].shape)
        ds = m["d"] + m["del_d"] * rng.standard_normal((L,) + m["d"].shape)
        n = np.zeros((L, 10, 9))
        n[:, :5, :4], n[:, :5, 4:], n[:, 5:, 4:] = cs, ds, np.eye(5)
        c0 = np.einsum("lij,lkj->ik", n, n) / L
        for j in range(5):
            b = np.zeros(10)
            b[j] = 1.0
            w = np.linalg.solve(c0, b)
            w /= np.linalg.norm(w)
            out[k, j] = w @ c0 @ w
    return out


def main():
    doc = {"provenance": {"generator": "testdata/gen/seed003_bands.py", "numpy": np.__version__,
                          "draws": DRAWS, "ensemble_size": L, "seed": SEED}, "readings": {}}
    for name, m in data().items():
        r = metrics(m, np.random.default_rng(SEED))
        doc["readings"][name] = {
            "percentile_of_published": [float(100 * (r[:, j] < PUBLISHED[j]).mean()) for j in range(5)],
            "band_1_99": [[float(np.quantile(r[:, j], 0.01)), float(np.quantile(r[:, j], 0.99))] for j in range(5)],
        }
    path = os.path.join(ROOT, "testdata", "seed003", "bands_numpy.json")
    with open(path, "w") as fh:
        json.dump(doc, fh, indent=1)
        fh.write("\n")
    print("wrote", path)


if __name__ == "__main__":
    main()
