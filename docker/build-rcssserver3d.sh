#!/bin/sh
# Build and install SimSpark (spark) and then rcssserver3d from a source tree on Debian bookworm.
#
#   docker/build-rcssserver3d.sh SRC PREFIX
#
# SRC holds spark/ and rcssserver3d/ (SimSpark 0.3.2 / rcssserver3d 0.7.3, upstream tag
# SIMSPARK_0.3.2_RELEASE); PREFIX is where both are installed (PREFIX/bin/rcssserver3d).
# The build dependencies must be installed already (scripts/install-rcssserver3d.sh and the
# Dockerfile do that). SRC is not modified. The Dockerfile runs this script unchanged.
# Environment: BUILD_DIR (default: $TMPDIR/rcssserver3d-build, reused so a rerun is incremental),
# JOBS (default: nproc), BUILD_TYPE (default: Release).
#
# The Qt parts (spark's inputqt plugin and the carbon GUI with its gui plugins and layouts) are
# built only when Qt5 is found: upstream adds them unconditionally and they do not configure or
# compile without Qt. A headless server needs none of them.
set -eu

if [ "$#" -ne 2 ]; then
    echo "usage: $0 SRC PREFIX" >&2
    exit 2
fi
src=$(cd "$1" && pwd)
prefix=$2
case "$prefix" in
    /*) ;;
    *) prefix=$(pwd)/$prefix ;;
esac
for d in spark rcssserver3d; do
    if [ ! -f "$src/$d/CMakeLists.txt" ]; then
        echo "$0: $src/$d/CMakeLists.txt not found: SRC must be a SimSpark source tree" >&2
        exit 2
    fi
done
build=${BUILD_DIR:-${TMPDIR:-/tmp}/rcssserver3d-build}
jobs=${JOBS:-$(nproc)}
build_type=${BUILD_TYPE:-Release}
mkdir -p "$build"

# Included by CMake after project(): skips the Qt-only directories when Qt5 was not found.
hook=$build/skip-qt-parts.cmake
cat > "$hook" <<'EOF'
macro(add_subdirectory)
  if ("${ARGV0}" MATCHES "^(inputqt|carbon|guiplugin|guilayout)$" AND NOT Qt5_FOUND)
    message(STATUS "Qt5 not found: skipping ${ARGV0} (needs Qt)")
  else ()
    _add_subdirectory(${ARGV})
  endif ()
endmacro()
EOF

# Libraries and plugins live in PREFIX/lib/simspark and PREFIX/lib/rcssserver3d: the run path
# makes the installed binaries work without ldconfig or LD_LIBRARY_PATH.
rpath="$prefix/lib/simspark;$prefix/lib/rcssserver3d"

start=$(date +%s)
for part in spark rcssserver3d; do
    echo "== $part: configure ($src/$part -> $build/$part)"
    cmake -S "$src/$part" -B "$build/$part" \
        -DCMAKE_BUILD_TYPE="$build_type" \
        -DCMAKE_INSTALL_PREFIX="$prefix" \
        -DCMAKE_PREFIX_PATH="$prefix" \
        -DCMAKE_PROJECT_INCLUDE="$hook" \
        -DCMAKE_INSTALL_RPATH="$rpath" \
        -DRVDRAW=OFF
    echo "== $part: build (-j$jobs)"
    cmake --build "$build/$part" -j "$jobs"
    echo "== $part: install into $prefix"
    cmake --install "$build/$part"
done
end=$(date +%s)
echo "== built and installed in $((end - start)) s: $prefix/bin/rcssserver3d"
