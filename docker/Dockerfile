# whitecap serve in a container, as a non-root user. Build from the repository root:
#   docker build -f docker/Dockerfile -t whitecap .      (or: docker compose -f docker/compose.yaml up --build)
# Two stages. The first builds a virtual environment: the runtime dependencies first, read from
# pyproject.toml, in a layer of their own, so that a source change reinstalls whitecap alone. The second
# copies that environment and the web viewer into a fresh slim image: no test tools, no compiler.
ARG BASE=python:3.11-slim-bookworm

FROM ${BASE} AS build
ENV PIP_NO_CACHE_DIR=1 PIP_DISABLE_PIP_VERSION_CHECK=1
RUN python -m venv /opt/whitecap
WORKDIR /src
COPY pyproject.toml ./
# --build-arg EXTRAS=intel-cpu adds pyproject's extras of those names (comma-separated): intel-cpu for a
# host whose CPU PyPI's PoCL does not know (README, Devices)
ARG EXTRAS=""
RUN python -c "import os, tomllib; p = tomllib.load(open('pyproject.toml', 'rb'))['project']; print(*p['dependencies'], *(r for e in os.environ['EXTRAS'].split(',') if e for r in p['optional-dependencies'][e]), sep='\n')" \
        > requirements.txt \
    && /opt/whitecap/bin/pip install -r requirements.txt
COPY README.md ./
COPY kernels ./kernels
COPY service ./service
COPY clients/python ./clients/python
RUN /opt/whitecap/bin/pip install --no-deps .

FROM ${BASE}
# PoCL (the OpenCL device) compiles kernels with its own LLVM but links each one with the system's
# ld against libgcc and libc: binutils and those two development packages, not all of gcc. Unpinned:
# the image takes bookworm's security updates when rebuilt.
# hadolint ignore=DL3008
RUN apt-get update \
    && apt-get install -y --no-install-recommends binutils libc6-dev libgcc-12-dev \
    && rm -rf /var/lib/apt/lists/* \
    && groupadd --gid 10001 whitecap \
    && useradd --create-home --uid 10001 --gid 10001 --shell /usr/sbin/nologin whitecap
COPY --from=build /opt/whitecap /opt/whitecap
COPY clients/web /opt/whitecap/share/viewer
USER 10001:10001
WORKDIR /home/whitecap
ENV PATH=/opt/whitecap/bin:$PATH \
    WHITECAP_CACHE_DIR=/home/whitecap/.cache/whitecap/kernels \
    PYTHONUNBUFFERED=1
EXPOSE 8000
HEALTHCHECK --interval=10s --timeout=3s --start-period=60s --retries=3 \
    CMD ["python", "-c", "import sys, urllib.request; sys.exit(urllib.request.urlopen('http://127.0.0.1:8000/v1/health', timeout=2).status != 200)"]
# Set WHITECAP_TOKEN to guard PUT /v1/sea and PUT /v1/clock; add "--shm", "NAME" to publish the ring.
CMD ["whitecap", "serve", "--host", "0.0.0.0", "--port", "8000", "--viewer", "/opt/whitecap/share/viewer"]
