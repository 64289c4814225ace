#!/usr/bin/env bash
# Check the project against one mujoco version before widening its bound in pyproject.toml:
#   scripts/check_deps.sh VERSION [PYTEST ARGS...]      e.g. scripts/check_deps.sh 4.1.0
# Builds a fresh venv in a temporary directory, installs mujoco==VERSION and the project with
# requirements.lock for everything else, runs the physics tests (tests/walk and tests/mjsim, or the
# given pytest arguments) and prints PASS or FAIL with the versions used. Exit status 0 on PASS.
set -euo pipefail
if [[ $# -lt 1 || "$1" == -* ]]; then
    echo "usage: $0 MUJOCO_VERSION [PYTEST ARGS...]   (e.g. $0 4.1.0)" >&2
    exit 2
fi
version="$1"
shift
root="$(cd "$(dirname "$0")/.." && pwd)"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
# the lock without its mujoco packages (mujoco-core, mujoco-studio... follow the requested version)
grep -v -E '^mujoco(-[a-z-]+)?==' "$root/requirements.lock" > "$tmp/constraints.txt"
python3 -m venv "$tmp/venv"
py="$tmp/venv/bin/python"
"$py" -m pip install -q --upgrade pip
"$py" -m pip install -q -c "$tmp/constraints.txt" -e "$root[dev]" "mujoco==$version"
versions="$("$py" -c 'import matplotlib, mujoco, numpy, scipy, sys
print(f"python {sys.version.split()[0]}, mujoco {mujoco.__version__}, numpy {numpy.__version__}, "
      f"scipy {scipy.__version__}, matplotlib {matplotlib.__version__}")')"
echo "check_deps: $versions"
if [[ $# -eq 0 ]]; then
    set -- tests/walk tests/mjsim
fi
status=0
(cd "$root" && "$py" -m pytest -q -p no:cacheprovider "$@") || status=$?
if [[ $status -eq 0 ]]; then
    echo "check_deps: PASS ($versions)"
else
    echo "check_deps: FAIL, pytest exit status $status ($versions)"
fi
exit "$status"
