#!/usr/bin/env bash
# The Python bindings' tests (crates/kinetik-py): a venv with maturin, numpy, pytest and
# dask/distributed from PyPI, the package built and installed into it, then pytest. Part of the
# README's test command; `.ci/run` runs it on a fresh machine.
#
# Environment: KINETIK_VENV (default target/py-venv), PYTHON (default python3).
set -euo pipefail
cd "$(dirname "$0")/.."
venv=${KINETIK_VENV:-target/py-venv}
python=${PYTHON:-python3}
if [ ! -x "$venv/bin/python" ]; then
  "$python" -m venv "$venv"
fi
venv=$(cd "$venv" && pwd)
"$venv/bin/pip" install -q "maturin>=1.9,<2" "numpy>=1.21" pytest dask distributed
# The extension builds in release into target/py (its own workspace, so its own target folder).
PATH="$venv/bin:$PATH" CARGO_TARGET_DIR="$PWD/target/py" "$venv/bin/pip" install -q --no-build-isolation ./crates/kinetik-py
# The CLI, for the test that Python and `kinetik solve` give the same output.
cargo build -q -p kinetik-cli
KINETIK_BIN="$PWD/target/debug/kinetik" "$venv/bin/python" -m pytest -q crates/kinetik-py/tests
