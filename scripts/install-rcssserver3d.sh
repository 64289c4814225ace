#!/bin/sh
# Install rcssserver3d 0.7.3 (SimSpark 0.3.2) on a Debian bookworm machine, from a source tree.
#
#   scripts/install-rcssserver3d.sh [SRC] [PREFIX]
#
# SRC: a SimSpark tree with spark/ and rcssserver3d/ (default: $RCSS_SRC), e.g. upstream
#   git clone --branch SIMSPARK_0.3.2_RELEASE https://gitlab.com/robocup-sim/SimSpark.git
# PREFIX: where to install (default /opt/rcssserver3d, where the tests look for it).
# Installs the Debian build dependencies (apt-get, needs root or sudo), then runs
# docker/build-rcssserver3d.sh, the same steps the Dockerfile runs. BUILD_DIR and JOBS are passed
# on to it (a rerun with the same BUILD_DIR only rebuilds what changed). SKIP_APT=1 skips apt-get.
set -eu

here=$(cd "$(dirname "$0")/.." && pwd)
src=${1:-${RCSS_SRC:-}}
prefix=${2:-/opt/rcssserver3d}
if [ -z "$src" ]; then
    echo "usage: $0 SRC [PREFIX]   (or RCSS_SRC=SRC $0): SRC is a SimSpark source tree" >&2
    exit 2
fi

# the build dependencies, the same list the Dockerfile installs
pkgs=$(grep -v '^#' "$here/docker/debian-build-deps.txt")
if [ "${SKIP_APT:-0}" != "1" ]; then
    sudo=""
    [ "$(id -u)" -eq 0 ] || sudo=sudo
    missing=$(for p in $pkgs; do
        dpkg-query -W -f '${db:Status-Status}' "$p" 2>/dev/null | grep -qx installed || echo "$p"
    done)
    if [ -z "$missing" ]; then
        echo "== build dependencies already installed"
    else
        echo "== installing the build dependencies with apt-get:" $missing
        $sudo apt-get update
        # shellcheck disable=SC2086
        DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y --no-install-recommends $missing
    fi
fi

if [ ! -w "$(dirname "$prefix")" ] && [ ! -w "$prefix" ] && [ "$(id -u)" -ne 0 ]; then
    echo "$0: cannot write $prefix: run as root, or give a PREFIX you own" >&2
    exit 1
fi
"$here/docker/build-rcssserver3d.sh" "$src" "$prefix"

cat <<EOF
== rcssserver3d installed: $prefix/bin/rcssserver3d
   The tests find it there (or set RCSS_BIN=$prefix/bin/rcssserver3d, or put $prefix/bin on PATH):
     python -m pytest -q -m rcss           # only the real-server tests
   Run one with the project's settings (sync mode; --realtime for real-time), Ctrl-C stops it:
     python -m agent.comm.rcss_local --agent-port 3100 --monitor-port 3200
EOF
