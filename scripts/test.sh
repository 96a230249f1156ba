#!/usr/bin/env bash
# The project's one test command: the Rust tests, then the Python package built into a fresh
# virtual environment and its pytest suite (which compares the Python API with the CLI binary
# that the Rust tests built).
#
# Needs: a stable Rust toolchain, python3 (>= 3.9) with venv and pip; pip fetches maturin,
# numpy, gymnasium, pettingzoo, pandas, pyarrow, matplotlib and pytest from PyPI.
# Environment: PYTHON (default python3); DOGFIGHT_VENV (default target/python-venv, rebuilt
# on each run).
set -euo pipefail
cd "$(dirname "$0")/.."

echo "== cargo test --workspace --release --locked"
cargo test --workspace --release --locked

# The CLI binary for the Python comparisons: built by the CLI's integration tests above.
export DOGFIGHT_CLI="$PWD/target/release/dogfight"
if [ ! -x "$DOGFIGHT_CLI" ]; then
  echo "$DOGFIGHT_CLI was not built by cargo test" >&2
  exit 1
fi

venv="${DOGFIGHT_VENV:-$PWD/target/python-venv}"
echo "== fresh venv $venv: pip install ./python"
rm -rf "$venv"
"${PYTHON:-python3}" -m venv "$venv"
"$venv/bin/python" -m pip install --quiet --upgrade pip
# The package builds with the workspace's target directory, so the Rust already compiled
# above is reused.
CARGO_TARGET_DIR="$PWD/target" "$venv/bin/python" -m pip install --quiet "./python[test,plot]"

echo "== pytest"
# Run from outside the source tree, so that `import dogfight` finds the installed package
# (with its compiled extension), not python/dogfight/ (the sources alone).
root="$PWD"
cd "$venv"
"$venv/bin/python" -m pytest -q -p no:cacheprovider --rootdir "$root/python" "$root/python/tests"
