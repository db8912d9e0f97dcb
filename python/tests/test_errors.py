"""Bad input raises rotordyn.RotordynError with the crate's message, key path and place."""

import contextlib
import math

import pytest

import rotordyn
from test_model import JEFFCOTT, JEFFCOTT_DICT

BAD_LENGTH = """\
name = "bad"

[[material]]
name = "steel"
density = 7850.0
youngs_modulus = 200e9
poisson_ratio = 0.3

[[shaft]]
length = -0.5
outer_diameter = 0.05
material = "steel"
"""


@contextlib.contextmanager
def raises(kind, match=None):
    """pytest.raises for a RotordynError of `kind` whose message matches `match`."""
    with pytest.raises(rotordyn.RotordynError, match=match) as info:
        yield info
    assert info.value.kind == kind, info.value.kind


def test_bad_model_text_names_key_and_line():
    with raises("model_file") as e:
        rotordyn.Model.from_toml(BAD_LENGTH)
    err = e.value
    assert isinstance(err, ValueError)
    assert (err.kind, err.line, err.column) == ("model_file", 10, 10)
    assert err.detail.startswith("shaft[0].length: invalid shaft segment 0: length = -0.5")
    assert str(err) == f"model file line 10, column 10: {err.detail}"


def test_syntax_error_and_unknown_key():
    with raises("model_file") as e:
        rotordyn.Model.from_toml("[[shaft]\nlength = 1")
    assert e.value.line == 1
    with raises("model_file", match=r"shaft\[0\]\.lenght: unknown field `lenght`") as e:
        rotordyn.Model.from_toml(BAD_LENGTH.replace("length = -0.5", "lenght = 0.5"))
    assert e.value.line == 10


def test_missing_file():
    with raises("io", match="cannot read") as e:
        rotordyn.Model.from_file(JEFFCOTT.with_name("no_such_model.toml"))
    assert e.value.line is None


@pytest.mark.parametrize("value", [math.nan, math.inf, -0.02, 0.0])
def test_bad_value_in_dict_names_its_key(value):
    d = {**JEFFCOTT_DICT, "shaft": [{**JEFFCOTT_DICT["shaft"][0], "outer_diameter": value}]}
    with raises("model_file", match=r"shaft\[0\]\.outer_diameter") as e:
        rotordyn.Model.from_dict(d)
    assert e.value.line > 0


@pytest.mark.parametrize("bad, message", [
    ([1], "expected a dict"),
    ({1: 2}, "keys must be strings"),
    ({"shaft": [{"length": object()}]}, r"shaft\[0\]\.length: cannot write"),
    ({"gravity": [0, 2**70, 0]}, r"gravity\[1\]: the integer"),
])
def test_dicts_that_are_no_model(bad, message):
    with raises("argument", match=message):
        rotordyn.Model.from_dict(bad)


@pytest.mark.parametrize("speed", [math.nan, math.inf, 1e9])
def test_bad_speeds(paper_rotor, speed):
    with raises("invalid_parameter", match="speed"):
        paper_rotor.modal(speed)
    with raises("invalid_parameter"):
        paper_rotor.campbell([0.0, speed])
    with raises("invalid_parameter"):
        paper_rotor.transient(speed, 2, dynamics="frozen")


def test_negative_speeds(paper_rotor):
    # A negative spin is about -z, valid; a test report's sweep must not be negative.
    assert paper_rotor.modal(-838.0)["speed"] == -838.0
    with raises("invalid_parameter", match=r"speeds\[0\] = -100: must be finite and >= 0"):
        paper_rotor.unbalance([-100.0, 50.0, 100.0], probes=[(7, 0.0)])
    with raises("invalid_parameter", match="omega = -5"):
        paper_rotor.statics(frozen_at=-5.0)


def test_zero_speed_transient(paper_rotor):
    with raises("invalid_parameter", match=r"\|speed\| = 0"):
        paper_rotor.transient(0.0, 2)


@pytest.mark.parametrize("call", [
    lambda m: m.unbalance([100.0], nodes=[16]),
    lambda m: m.unbalance([100.0, 200.0, 300.0], probes=[(16, 0.0)]),
    lambda m: m.transient(838.0, 2, nodes=[99], dynamics="frozen"),
])
def test_node_out_of_range(paper_rotor, call):
    with raises("node_out_of_range", match="node (16|99) is out of range"):
        call(paper_rotor)


def test_negative_node(paper_rotor):
    with raises("argument", match="node -1 is out of range"):
        paper_rotor.transient(838.0, 2, nodes=[-1])


@pytest.mark.parametrize("call, message", [
    (lambda m: m.modal(838.0, policy="bogus"), "policy: unknown value"),
    (lambda m: m.modal(838.0, solver="qr"), "solver: unknown value"),
    (lambda m: m.transient(838.0, 2, dynamics="magic"), "dynamics: unknown value"),
    (lambda m: m.transient(838.0, 2, static="x"), "static: unknown value"),
    (lambda m: m.transient(838.0, 2, start="later"), "start: unknown value"),
    (lambda m: m.unbalance([1.0, 2.0, 3.0], probes=[(7,)]), "pairs"),
    (lambda m: m.unbalance([1.0, 2.0, 3.0], operating=(1.0, 2.0)), "give probes"),
    (lambda m: rotordyn.paper.run_case("bogus", 3.0, 838.0, 100.0), "variant"),
])
def test_bad_arguments(paper_rotor, call, message):
    with raises("argument", match=message):
        call(paper_rotor)


def test_analysis_without_unbalance():
    with raises("argument", match=r"no \[\[unbalance\]\]"):
        rotordyn.Model.from_file(JEFFCOTT).unbalance([100.0])


def test_bad_counts(paper_rotor):
    with raises("invalid_parameter", match="must be at least 1"):
        paper_rotor.modal(838.0, modes=0)
    with pytest.raises(OverflowError):
        paper_rotor.modal(838.0, modes=-1)


def test_diverging_transient(paper_rotor):
    # The exact AMB closed loop of the paper rotor is unstable (errata E14).
    with raises("diverged", match="time integration diverged"):
        paper_rotor.transient(838.0, 20, steps_per_rev=256)
