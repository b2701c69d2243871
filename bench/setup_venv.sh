#!/bin/sh
# Makes bench/.venv, the virtual environment of bench/compare_opencamlib.py: OpenCAMLib from PyPI (a manylinux
# wheel with its C++ library and Python bindings). Needs python3 with venv (Debian: python3-venv).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
python3 -m venv "$here/.venv"
"$here/.venv/bin/pip" install --quiet --disable-pip-version-check -r "$here/requirements.txt"
"$here/.venv/bin/python" -c "import opencamlib; print('opencamlib', opencamlib.version(), 'in', '$here/.venv')"
