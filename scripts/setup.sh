#!/usr/bin/env bash
# Set jawopt up from nothing on a fresh machine: a virtual environment in .venv with the
# package (editable) and its development tools, and Debian's Chromium for the browser
# tests of the web page (installed with apt when missing and we may; otherwise a note).
# Safe to run again.
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PYTHON:-python3}
if [ ! -x .venv/bin/python ]; then
  "$PY" -m venv .venv
fi
.venv/bin/python -m pip install --quiet --disable-pip-version-check --upgrade pip
.venv/bin/python -m pip install --quiet --disable-pip-version-check -e ".[dev]"
if ! command -v chromium >/dev/null 2>&1; then
  if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null
  else
    echo "note: Chromium is missing (apt-get install chromium): the browser tests will skip" >&2
  fi
fi
echo "jawopt set up in .venv ($(.venv/bin/jawopt --version))"
