#!/usr/bin/env bash
# Set jawopt up from nothing on a fresh machine: a virtual environment in .venv with the
# package (editable) and its development tools.  Safe to run again.
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PYTHON:-python3}
if [ ! -x .venv/bin/python ]; then
  "$PY" -m venv .venv
fi
.venv/bin/python -m pip install --quiet --disable-pip-version-check --upgrade pip
.venv/bin/python -m pip install --quiet --disable-pip-version-check -e ".[dev]"
echo "jawopt set up in .venv ($(.venv/bin/jawopt --version))"
