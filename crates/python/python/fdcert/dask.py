"""fdcert's work on a Dask cluster: the shards of an exact analysis or of a
rare-event validation, the cells of a sweep, run as tasks of a ``dask.distributed`` client and merged in a fixed order,
so the results equal the single-process ones bit for bit.

fdcert runs no scheduler of its own: the same calls run on a laptop
(``LocalCluster``) and on a real cluster (dask-jobqueue on Slurm or PBS, the Dask
Kubernetes operator); see docs/python.md.  Each task is one fdcert call that
releases the GIL and runs sequentially inside the worker, so a worker's threads
and processes parallelise across tasks.

>>> from dask.distributed import Client, LocalCluster              # doctest: +SKIP
>>> client = Client(LocalCluster(n_workers=2, threads_per_worker=1))  # doctest: +SKIP
>>> doc = fdcert.dask.analyze(client, "examples/pitot.toml", shards=8)  # doctest: +SKIP
"""

from __future__ import annotations

import itertools
import json
import os
from typing import Any, Mapping, Sequence

import fdcert

__all__ = ["analyze", "validate", "sweep", "shipped_spec"]


def shipped_spec(spec) -> tuple[str, list[tuple[str, str]]]:
    """A spec as (name, inputs) that a worker can run without this machine's files: a
    path is read here and sent as text under its own name (TOML or JSON by its
    extension, so errors still name the file); a dict is sent as JSON."""
    if isinstance(spec, Mapping):
        return fdcert._spec_input(spec)
    if isinstance(spec, (str, os.PathLike)):
        name = os.fspath(spec)
        try:
            with open(name, encoding="utf-8") as f:
                return name, [(name, f.read())]
        except OSError as e:
            raise fdcert.FdcertError(f"{name}: {e.strerror}") from None
    raise fdcert.FdcertError(f"spec: a dict or a path, not {type(spec).__name__}")


def _shard(command: str, name: str, inputs: list[tuple[str, str]], flags: list[str], i: int, n: int) -> str:
    """One shard's partial document, as JSON text (what a task returns)."""
    text, _ = fdcert._fdcert.run([command, name, "--shard", f"{i}/{n}", *flags], inputs)
    if text is None:
        raise RuntimeError(f"shard {i}/{n} printed no document")
    return text


def analyze(client, spec, *, shards: int | None = None, at: Sequence[int] | None = None, **limits) -> dict:
    """:func:`fdcert.analyze` as ``shards`` tasks (default: twice the cluster's worker
    threads), each computing a contiguous part of every step's failure-time sums,
    merged bit for bit into what ``fdcert.analyze(spec, at=at)`` returns.

    The shards split the O(k^ℓ) sums; each also runs the O(ℓ·k) response recursion,
    so use shards where the sums dominate (long horizons, ℓ >= 2)."""
    return _sharded(client, "analyze", spec, shards, {"at": at, **limits})


def _sharded(client, command: str, spec, shards: int | None, options: dict) -> dict:
    if shards is None:
        shards = 2 * max(1, sum(client.nthreads().values()))
    if not (isinstance(shards, int) and shards >= 1):
        raise fdcert.FdcertError(f"shards = {shards!r}: must be a whole number, at least 1")
    name, inputs = shipped_spec(spec)
    flags = fdcert._flags(options)
    futures = [client.submit(_shard, command, name, inputs, flags, i, shards, pure=False) for i in range(shards)]
    return fdcert.merge(client.gather(futures))


def validate(client, spec, samples: int, *, seed: int = 1, shards: int | None = None, **limits) -> dict:
    """:func:`fdcert.certify` with an importance-sampling validation of ``samples``
    samples per estimator, its batches of 1000 spread over ``shards`` tasks (default:
    twice the cluster's worker threads).  Every batch draws from its own ChaCha20
    stream, numbered by estimator and batch under ``seed``, so the shards' streams are
    independent and the merged document equals ``fdcert.certify(spec, validate=samples,
    seed=seed)`` bit for bit.  (A relative-error target stops a run at a batch that
    depends on the batches before it, so a sharded validation draws every sample.)"""
    return _sharded(client, "certify", spec, shards, {"validate": samples, "seed": seed, **limits})


def _set(spec: dict, dotted: str, value: Any) -> None:
    """spec[a][b]… = value for the path ``a.b…`` (lists indexed by number)."""
    keys = dotted.split(".")
    node: Any = spec
    for k in keys[:-1]:
        node = node[int(k)] if isinstance(node, list) else node.setdefault(k, {})
    last = keys[-1]
    if isinstance(node, list):
        node[int(last)] = value
    else:
        node[last] = value


def _cell(command: str, spec, options: dict) -> dict:
    return getattr(fdcert, command)(spec, **options) if spec is not None else getattr(fdcert, command)(**options)


_COMMANDS = ("analyze", "certify", "duplex", "worst_case", "false_alarm_bounds", "parity_design", "parity_evaluate", "kf_evaluate", "simulate")


def sweep(client, command: str, grid: Mapping[str, Sequence[Any]], *, spec=None, **options) -> list[dict]:
    """Every cell of ``grid`` (the Cartesian product of its value lists, the first key
    varying slowest) as one task running ``fdcert.<command>``; the documents in grid
    order, each ``{"cell": {key: value}, "result": document}``.

    Keys starting with ``spec.`` set a value inside the spec (``spec.decision.threshold``,
    ``spec.duplex.primary.mtbf_hours``; the spec is read once, here); other keys are
    keyword options of the command (``threshold`` of :func:`fdcert.duplex`).
    ``options`` are passed to every cell.  Each cell equals the single call bit for bit.

    >>> sweep(client, "duplex", {"threshold": [4.5, 5.0, 5.5]}, f_over_sigma=3.5)  # doctest: +SKIP
    """
    if command not in _COMMANDS:
        raise fdcert.FdcertError(f"command = {command!r}: one of {', '.join(_COMMANDS)}")
    keys = list(grid)
    if not keys or any(len(grid[k]) == 0 for k in keys):
        raise fdcert.FdcertError("grid: at least one key, each with at least one value")
    base: dict | None = None
    if spec is not None:
        name, inputs = shipped_spec(spec)
        base = json.loads(fdcert._fdcert.spec_json(name, inputs[0][1]))
    elif any(k.startswith("spec.") for k in keys):
        raise fdcert.FdcertError("grid: spec.* keys need a spec")
    cells, futures = [], []
    for values in itertools.product(*(grid[k] for k in keys)):
        cell = dict(zip(keys, values))
        cell_spec = json.loads(json.dumps(base)) if base is not None else None
        cell_options = dict(options)
        for k, v in cell.items():
            if k.startswith("spec.") and cell_spec is not None:
                _set(cell_spec, k[len("spec."):], fdcert._jsonable(v))
            else:
                cell_options[k] = v
        cells.append(cell)
        futures.append(client.submit(_cell, command, cell_spec, cell_options, pure=False))
    return [{"cell": c, "result": r} for c, r in zip(cells, client.gather(futures))]

