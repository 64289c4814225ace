# rcssserver3d 0.7.3 (SimSpark 0.3.2) on Debian bookworm with Debian's ODE, headless, built by
# docker/build-rcssserver3d.sh (the same script scripts/install-rcssserver3d.sh runs on a
# developer's machine). Works with podman (tested: podman 4.3.1 + runc) and Docker (BuildKit).
#
# Source, either
#   upstream at the release tag (needs the network):
#     podman build -t rcssserver3d:0.7.3 .
#   or a local SimSpark tree (spark/ and rcssserver3d/ in it), as a named build context:
#     podman build -t rcssserver3d:0.7.3 --build-arg SIMSPARK_SOURCE=local \
#         --build-context simspark=/path/to/SimSpark .
# Run (tini is PID 1 and the entrypoint turns SIGTERM into the SIGINT the server stops on, so
# `podman stop` ends it at once with status 0; it listens on all interfaces):
#   podman run --rm -p 127.0.0.1:3100:3100 -p 127.0.0.1:3200:3200 rcssserver3d:0.7.3            # real-time
#   podman run --rm -e SYNC=1 -p 127.0.0.1:3100:3100 -p 127.0.0.1:3200:3200 rcssserver3d:0.7.3  # sync mode
#   nao3d walk forward --server 127.0.0.1:3100
#   RCSS_SERVER=127.0.0.1:3100 python -m pytest -q -m rcss   # the real-server tests against it
# Other ports: -e AGENT_PORT=N -e MONITOR_PORT=M (inside the container), or map them with -p.
# Debian bookworm ships the versions the project's fixtures were recorded with: ODE 0.16.2,
# Boost 1.74, Ruby 3.1.

# local | upstream
ARG SIMSPARK_SOURCE=upstream

FROM debian:bookworm-slim AS deps
COPY docker/debian-build-deps.txt /tmp/
RUN apt-get update && apt-get install -y --no-install-recommends ca-certificates git \
        $(grep -v '^#' /tmp/debian-build-deps.txt) \
    && rm -rf /var/lib/apt/lists/*

# upstream release "Merge branch 'simspark-0.3.2_rcssserver3d-0.7.3'" (2021-01-15)
FROM deps AS source-upstream
ARG SIMSPARK_REPO=https://gitlab.com/robocup-sim/SimSpark.git
ARG SIMSPARK_TAG=SIMSPARK_0.3.2_RELEASE
ARG SIMSPARK_COMMIT=e1f3c0af
RUN git clone --depth 1 --branch "$SIMSPARK_TAG" "$SIMSPARK_REPO" /src \
    && case "$(git -C /src rev-parse HEAD)" in "$SIMSPARK_COMMIT"*) ;; \
         *) echo "$SIMSPARK_TAG is $(git -C /src rev-parse HEAD), not $SIMSPARK_COMMIT" >&2; exit 1 ;; esac

FROM deps AS source-local
COPY --from=simspark . /src

FROM source-${SIMSPARK_SOURCE} AS build
ARG JOBS=
COPY docker/build-rcssserver3d.sh /usr/local/bin/build-rcssserver3d
RUN BUILD_DIR=/tmp/build JOBS="${JOBS:-$(nproc)}" build-rcssserver3d /src /opt/rcssserver3d \
    && rm -rf /tmp/build

FROM debian:bookworm-slim
RUN apt-get update && apt-get install -y --no-install-recommends \
        tini libruby3.1 libode8 libboost-thread1.74.0 libboost-system1.74.0 \
        libboost-regex1.74.0 libboost-date-time1.74.0 libdevil1c2 libsdl1.2debian \
        libfreetype6 zlib1g libgl1 libglu1-mesa \
    && rm -rf /var/lib/apt/lists/*
COPY --from=build /opt/rcssserver3d /opt/rcssserver3d
COPY docker/entrypoint.sh /usr/local/bin/rcss-entrypoint
# fails the build if a run-time library is missing
RUN chmod +x /usr/local/bin/rcss-entrypoint \
    && ! ldd /opt/rcssserver3d/bin/rcssserver3d $(find /opt/rcssserver3d/lib -name '*.so') | grep "not found"
ENV PATH=/opt/rcssserver3d/bin:$PATH
EXPOSE 3100 3200
ENTRYPOINT ["/usr/bin/tini", "--", "/usr/local/bin/rcss-entrypoint"]
