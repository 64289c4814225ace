# The nao3d agent (this package) on Debian bookworm's Python 3.11, entrypoint `nao3d`, for
# compose.yaml (a headless match against the rcssserver3d image). Built from the repository root:
#   podman build -t nao3d:latest -f docker/agent.Dockerfile .      (docker build works the same)
#   podman run --rm --network host nao3d:latest match --players 2 --seconds 60 \
#       --server 127.0.0.1:3100 --monitor-port 3200 --json
# Installs the exact versions of requirements.lock (from PyPI at build time). Behind a proxy that
# re-signs TLS, give the build its CA certificates (*.crt files) as the named context `cacerts`:
#   podman build --build-arg EXTRA_CA_CERTS=local --build-context cacerts=/path/to/certs-dir ...

# none | local
ARG EXTRA_CA_CERTS=none

FROM debian:bookworm-slim AS certs-none
RUN mkdir /certs

FROM scratch AS certs-local
COPY --from=cacerts . /certs/

FROM certs-${EXTRA_CA_CERTS} AS certs

FROM debian:bookworm-slim
RUN apt-get update && apt-get install -y --no-install-recommends python3 python3-venv tini ca-certificates \
    && rm -rf /var/lib/apt/lists/*
COPY --from=certs /certs/ /usr/local/share/ca-certificates/
RUN update-ca-certificates && python3 -m venv /opt/nao3d
ENV PATH=/opt/nao3d/bin:$PATH PYTHONDONTWRITEBYTECODE=1 PYTHONUNBUFFERED=1 MPLBACKEND=Agg \
    PIP_CERT=/etc/ssl/certs/ca-certificates.crt PIP_DISABLE_PIP_VERSION_CHECK=1
WORKDIR /src
COPY pyproject.toml requirements.lock README.md ./
COPY agent agent
COPY naohip naohip
COPY gait gait
COPY mjsim mjsim
COPY config config
RUN pip install --no-cache-dir -c requirements.lock . && nao3d --help > /dev/null
WORKDIR /
# tini forwards SIGTERM to nao3d, which stops its teams (and whatever it started) on it
ENTRYPOINT ["/usr/bin/tini", "--", "nao3d"]
