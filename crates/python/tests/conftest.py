"""Shared fixtures: the repository's examples, the fdcert command line tool (the
reference the package must equal bit for bit), and a comparison that tells every
bit apart."""

from __future__ import annotations

import json
import math
import os
import pathlib
import subprocess

import numpy as np
import pytest

import fdcert

ROOT = pathlib.Path(__file__).resolve().parents[3]
EXAMPLES = ROOT / "examples"


def _binary() -> pathlib.Path:
    """FDCERT_BIN, else the workspace's debug build (built here if missing)."""
    env = os.environ.get("FDCERT_BIN")
    if env:
        return pathlib.Path(env)
    path = ROOT / "target" / "debug" / "fdcert"
    if not path.exists():
        subprocess.run(["cargo", "build", "-q", "-p", "fdcert", "--bin", "fdcert"], cwd=ROOT, check=True)
    return path


@pytest.fixture(scope="session")
def cli():
    """Runs the fdcert binary; returns (exit status, the JSON document or None, stderr)."""
    binary = _binary()

    def run(*args: str):
        p = subprocess.run([str(binary), *map(str, args)], cwd=ROOT, capture_output=True, text=True)
        doc = fdcert._arrays(json.loads(p.stdout)) if p.returncode == 0 and p.stdout.lstrip().startswith("{") else None
        return p.returncode, doc, p.stderr

    return run


def same_bits(a, b, where="document") -> None:
    """Asserts that two documents are equal bit for bit (-0.0, 0.0 and NaN told apart)."""
    assert type(a) is type(b), f"{where}: {type(a).__name__} vs {type(b).__name__}"
    if isinstance(a, dict):
        assert a.keys() == b.keys(), f"{where}: keys {sorted(a.keys() ^ b.keys())}"
        for k in a:
            same_bits(a[k], b[k], f"{where}.{k}")
    elif isinstance(a, list):
        assert len(a) == len(b), f"{where}: lengths {len(a)} vs {len(b)}"
        for i, (x, y) in enumerate(zip(a, b)):
            same_bits(x, y, f"{where}[{i}]")
    elif isinstance(a, np.ndarray):
        assert a.dtype == b.dtype and a.shape == b.shape, f"{where}: {a.dtype}{a.shape} vs {b.dtype}{b.shape}"
        assert a.tobytes() == b.tobytes(), f"{where}: values differ"
    elif isinstance(a, float):
        assert a.hex() == b.hex() or (math.isnan(a) and math.isnan(b)), f"{where}: {a!r} vs {b!r}"
    else:
        assert a == b, f"{where}: {a!r} vs {b!r}"
