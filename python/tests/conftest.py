"""Shared fixtures. The CLI comparisons call the ``dogfight`` binary named by the
environment variable DOGFIGHT_CLI (scripts/test.sh sets it to target/release/dogfight after
``cargo test --workspace --release`` built it); without it, ../target/release/dogfight
relative to this package. A missing binary fails the tests that need it (no silent skip)."""

import json
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def _cli_path() -> pathlib.Path:
    p = os.environ.get("DOGFIGHT_CLI")
    return pathlib.Path(p) if p else ROOT / "target" / "release" / "dogfight"


class Cli:
    def __init__(self, path: pathlib.Path):
        self.path = path

    def run(self, *args: str, check: bool = True) -> subprocess.CompletedProcess:
        r = subprocess.run([str(self.path), *args], capture_output=True, text=True)
        if check and r.returncode != 0:
            raise AssertionError(f"dogfight {' '.join(args)} failed: {r.stderr}")
        return r

    def json(self, *args: str):
        return json.loads(self.run(*args).stdout)

    def error(self, *args: str) -> str:
        """The one-line error of a failing command, without the 'error: ' prefix."""
        r = self.run(*args, check=False)
        assert r.returncode != 0, f"dogfight {' '.join(args)} succeeded"
        line = r.stderr.strip().splitlines()[-1]
        return line[len("error: "):] if line.startswith("error: ") else line


@pytest.fixture(scope="session")
def cli() -> Cli:
    p = _cli_path()
    if not p.is_file():
        pytest.fail(
            f"the dogfight CLI binary is needed for the comparisons: {p} does not exist "
            "(cargo build --release -p dogfight-cli, or set DOGFIGHT_CLI)"
        )
    return Cli(p)


def read_csv(path):
    """A CSV of the CLI as {column: array}: numbers parsed exactly by Python's float()
    (shortest round-trip text), empty cells NaN, other text kept as str."""
    import csv

    import numpy as np

    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    out = {}
    for k, name in enumerate(header):
        cells = [r[k] for r in body]
        try:
            out[name] = np.array([float(c) if c != "" else np.nan for c in cells])
        except ValueError:
            out[name] = np.array(cells, dtype=object)
    return out
