"""Shared fixtures: the repository, the shipped models, and the independent Rust paths the
bindings are compared with (the CLI `rotordyn` and the example `paper_case`).

The Rust executables are built here if they are missing (`cargo build`, dev profile); set
ROTORDYN_CLI to use another `rotordyn` binary, and ROTORDYN_SHOW_DIFFERENCES=1 (with
`pytest -s`) to print every comparison that is not bitwise equal.
"""

import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
MODELS = sorted((REPO / "examples" / "models").glob("*.toml"))
TARGET = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))

#: Relative tolerance of every comparison with the Rust API.
RTOL = 1e-12


def _cargo_build(args, binary):
    """`cargo build --quiet ARGS` at the repository root if `binary` is missing."""
    if binary.exists():
        return binary
    env = dict(os.environ)
    # The interpreter configuration maturin wrote for the extension's build: with it, cargo
    # reuses the pyo3 that build compiled instead of compiling it again for this one.
    configs = sorted((TARGET / "maturin").glob("pyo3-config-*.txt"))
    if len(configs) == 1:
        env.setdefault("PYO3_CONFIG_FILE", str(configs[0]))
    subprocess.run(["cargo", "build", "--quiet", *args], cwd=REPO, env=env, check=True)
    return binary


@pytest.fixture(scope="session")
def cli():
    """Runs the CLI `rotordyn ARGS…` and returns its JSON output as a dict (`cli.binary`: its
    path)."""
    binary = pathlib.Path(os.environ.get("ROTORDYN_CLI", TARGET / "debug" / "rotordyn"))
    _cargo_build(["--all-features", "--bin", "rotordyn"], binary)

    def run(*args):
        out = subprocess.run([str(binary), *map(str, args)], capture_output=True, text=True)
        assert out.returncode == 0, out.stderr
        return json.loads(out.stdout)

    run.binary = binary
    return run


@pytest.fixture(scope="session")
def paper_case():
    """Runs the Rust example `paper_case ARGS…` and returns its lines as {key: [values]}."""
    binary = TARGET / "debug" / "examples" / "paper_case"
    _cargo_build(["-p", "rotordyn-python", "--example", "paper_case"], binary)

    def run(*args):
        out = subprocess.run([str(binary), *map(str, args)], capture_output=True, text=True)
        assert out.returncode == 0, out.stderr
        lines = (line.split(" ") for line in out.stdout.splitlines())
        return {key: values for key, *values in lines}

    return run


class Differences:
    """The largest relative difference between Python and Rust numbers seen in the session."""

    def __init__(self):
        self.largest = 0.0
        self.count = 0

    def check(self, python, rust, what, rtol=RTOL):
        """Asserts `python` equals `rust` (numbers or arrays, NaN where NaN) to `rtol`."""
        a = np.asarray(python, dtype=complex if np.iscomplexobj(python) else float)
        b = np.asarray(rust, dtype=a.dtype)
        assert a.shape == b.shape, f"{what}: shape {a.shape} != {b.shape}"
        both_nan = np.isnan(a) & np.isnan(b)
        scale = np.maximum(np.abs(a), np.abs(b))
        with np.errstate(invalid="ignore", divide="ignore"):
            rel = np.where(a == b, 0.0, np.abs(a - b) / scale)
        rel = np.where(both_nan, 0.0, rel)
        worst = float(np.max(rel, initial=0.0))
        self.largest = max(self.largest, worst)
        self.count += a.size
        if worst > 0 and os.environ.get("ROTORDYN_SHOW_DIFFERENCES"):
            print(f"{what}: {worst:.3e}")
        assert worst <= rtol, f"{what}: relative difference {worst:.3e} > {rtol:g}"


_DIFFERENCES = Differences()


@pytest.fixture(scope="session")
def same():
    """`same(python, rust, what)`: asserts equality to RTOL and records the difference."""
    return _DIFFERENCES.check


def pytest_terminal_summary(terminalreporter):
    if _DIFFERENCES.count:
        terminalreporter.write_line(
            f"rotordyn: Python vs Rust: {_DIFFERENCES.count} numbers compared, largest "
            f"relative difference {_DIFFERENCES.largest:.3e} (tolerance {RTOL:g})"
        )


@pytest.fixture(scope="session")
def paper_rotor():
    import rotordyn

    return rotordyn.Model.from_file(REPO / "examples" / "models" / "paper_rotor.toml")
