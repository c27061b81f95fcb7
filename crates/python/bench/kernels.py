"""The Python package's overhead on 1e6-element kernel calls, against the same calls
in Rust (`cargo bench -p fdcert-benches --bench gauss -- batch_1e6`, same inputs).

    python crates/python/bench/kernels.py

Prints the median of 15 calls of each, in ms.  Timings are not tests."""

import statistics
import time

import numpy as np

import fdcert

M = 1_000_000
means = -10.0 + 20.0 * ((np.arange(M, dtype=np.int64) * 7919) % M) / M


def median_ms(f, repeats: int = 15) -> float:
    f()
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return 1e3 * statistics.median(times)


print(f"prob_outside(3.5, means, 0.6), 1e6 means: {median_ms(lambda: fdcert.prob_outside(3.5, means, 0.6)):.2f} ms")
print(f"norm_sf(means), 1e6 elements:            {median_ms(lambda: fdcert.norm_sf(means)):.2f} ms")
