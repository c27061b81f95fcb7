"""Every fdcert command as a function: the documents equal the command line tool's
JSON bit for bit on the examples, specs given as paths, as dicts and with
python-control systems inside, and errors raised as FdcertError with the one line
the tool prints."""

from __future__ import annotations

import tomllib

import control
import numpy as np
import pytest

import fdcert
from conftest import EXAMPLES, same_bits


def example(name: str) -> str:
    return str(EXAMPLES / name)


CASES = [
    ("certify", ["certify_iid.toml"], {}),
    ("certify", ["certify_ar1.toml"], {}),
    ("certify", ["certify_ar1.toml"], {"validate": 4000, "seed": 5}),
    ("certify", ["certify_aileron_duplex.toml"], {}),
    ("certify", ["guide_actuator.toml"], {}),
    ("certify", ["guide_actuator_relaxed.toml"], {}),
    ("worst_case", ["aileron.toml"], {"grid_points": 41}),
    ("parity_design", ["f100_design.toml"], {}),
    ("parity_evaluate", ["f100_design.toml"], {}),
    ("parity_design", ["parity_user_model.toml"], {}),
    ("parity_evaluate", ["parity_user_model.toml"], {}),
    ("kf_evaluate", ["f100_kf.toml"], {}),
    ("simulate", ["f100_simulate.toml"], {}),
    ("analyze", ["plant_filter.toml"], {}),
    ("analyze", ["guide_actuator_analyze.toml"], {}),
    ("analyze", ["pitot.toml"], {"at": [0, 6000, 24000]}),
    ("worst_case", ["aileron.toml"], {"grid_points": 21, "third_order": True}),
]

WORDS = {
    "certify": ["certify"],
    "worst_case": ["false-alarm", "worst-case"],
    "parity_design": ["parity", "design"],
    "parity_evaluate": ["parity", "evaluate"],
    "kf_evaluate": ["kf", "evaluate"],
    "simulate": ["simulate"],
    "analyze": ["analyze"],
}


@pytest.mark.parametrize("command, files, options", CASES, ids=[f"{c}-{f[0]}" for c, f, _ in CASES])
def test_documents_equal_the_command_line_json(cli, command, files, options):
    path = example(files[0])
    flags = fdcert._flags(options)
    status, expected, err = cli(*WORDS[command], path, *flags, "--json")
    assert status == 0, err
    same_bits(getattr(fdcert, command)(path, **options), expected)
    # The same spec as a dict (TOML read by Python) gives the same bits.
    with open(path, "rb") as f:
        spec = tomllib.load(f)
    same_bits(getattr(fdcert, command)(spec, **options), expected)


def test_flag_commands_equal_the_command_line_json(cli):
    status, expected, err = cli("duplex", "--f-over-sigma", "3.5", "--optimize", "--json")
    assert status == 0, err
    same_bits(fdcert.duplex(f_over_sigma=3.5, optimize=True), expected)
    status, expected, err = cli("false-alarm", "bounds", "--beta0", "1", "--beta1", "0.6", "--threshold", "4.5", "--frames", "360000", "--beta2", "0.3", "--ar1", "--json")
    assert status == 0, err
    same_bits(fdcert.false_alarm_bounds(beta0=1, beta1=0.6, threshold=4.5, frames=360000, beta2=0.3, ar1=True), expected)


def test_documents_hold_numpy_arrays():
    doc = fdcert.analyze(example("plant_filter.toml"))
    series = doc["thresholds"][0]
    assert isinstance(series["p_tp"], np.ndarray) and series["p_tp"].dtype == np.float64
    assert series["k"].dtype == np.int64
    assert "Wheeler" in doc["reference"]["citation"]


def test_python_control_systems_inside_a_spec(cli):
    """The plant and filter of examples/plant_filter.toml as control.StateSpace objects."""
    with open(example("plant_filter.toml"), "rb") as f:
        spec = tomllib.load(f)
    model = spec["model"]
    for part in ("plant", "filter"):
        m = model[part]
        model[part] = control.ss(m["a"], m["b"], m["c"], m["d"], m["dt"])
    _, expected, _ = cli("analyze", example("plant_filter.toml"), "--json")
    same_bits(fdcert.analyze(spec), expected)


def test_shards_merge_into_the_whole_analysis():
    path = example("pitot.toml")
    whole = fdcert.analyze(path, at=[1200, 2400])
    parts = [fdcert.analyze(path, at=[1200, 2400], shard=(i, 3)) for i in (2, 0, 1)]
    same_bits(fdcert.merge(parts), whole)


def error_line(cli, *args) -> str:
    status, _, err = cli(*args)
    assert status == 2 and err.startswith("fdcert: ") and err.count("\n") == 1, err
    return err[len("fdcert: ") :].rstrip("\n")


def test_errors_carry_the_command_line_message(cli, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(open(example("certify_iid.toml")).read().replace("[decision]", "[decision]\nthreshhold = 3.0", 1))
    line = error_line(cli, "certify", bad, "--json")
    with pytest.raises(fdcert.FdcertError) as e:
        fdcert.certify(bad)
    assert str(e.value) == line
    line = error_line(cli, "duplex", "--threshold", "-1", "--json")
    with pytest.raises(ValueError) as e:
        fdcert.duplex(threshold=-1)
    assert str(e.value) == line
    with pytest.raises(fdcert.FdcertError, match="missing field `horizon`"):
        fdcert.analyze({"thresholds": [1.0]})
    with pytest.raises(fdcert.FdcertError, match=r"spec\.horizon = nan: must be finite"):
        fdcert.analyze({"horizon": float("nan")})
    with pytest.raises(fdcert.FdcertError, match="No such file"):
        fdcert.certify(tmp_path / "absent.toml")
    with pytest.raises(fdcert.FdcertError, match="shard 1/2 is missing"):
        fdcert.merge([fdcert.analyze(example("plant_filter.toml"), shard=(0, 2))])


def test_validation_shards_merge_into_the_whole_validation():
    path = example("certify_ar1.toml")
    whole = fdcert.certify(path, validate=5000, seed=2)
    parts = [fdcert.certify(path, validate=5000, seed=2, shard=(i, 2)) for i in (1, 0)]
    same_bits(fdcert.merge(parts), whole)
