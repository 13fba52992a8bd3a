# whitecap serve in a container. Build from the repository root:
#   docker build -f docker/Dockerfile -t whitecap .      (or: docker compose -f docker/compose.yaml up)
# The Python environment is the one .ci/run installs (venv + pip install -e '.[dev]'; the PyPI PoCL,
# pocl-binary-distribution, is the OpenCL device). Of .ci/run's system packages it takes gcc only:
# chromium and nodejs are for the browser tests, not the service.
FROM python:3.11-slim

# gcc and the libc headers, to build the clients/c shared-memory reader inside the container.
RUN apt-get update && apt-get install -y --no-install-recommends gcc libc6-dev && rm -rf /var/lib/apt/lists/*

WORKDIR /app
COPY . /app
RUN python3 -m venv .venv && .venv/bin/pip install -q -e '.[dev]'

ENV PATH=/app/.venv/bin:$PATH \
    WHITECAP_CACHE_DIR=/app/.cache/kernels \
    PYTHONUNBUFFERED=1
EXPOSE 8000
HEALTHCHECK --interval=10s --timeout=3s --start-period=60s --retries=3 \
    CMD ["python", "-c", "import sys, urllib.request; sys.exit(urllib.request.urlopen('http://127.0.0.1:8000/v1/health', timeout=2).status != 200)"]
# Set WHITECAP_TOKEN to guard PUT /v1/sea and PUT /v1/clock; add "--shm", "NAME" to publish the ring.
CMD ["whitecap", "serve", "--host", "0.0.0.0", "--port", "8000"]
