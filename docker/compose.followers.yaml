# docker compose -f docker/compose.followers.yaml up --build
# A leader and two followers: the leader runs the wall clock and takes every change (PUT /v1/sea,
# PUT /v1/clock, with WHITECAP_TOKEN); each follower mirrors its sea and clock over the leader's public
# stream and serves the same tiles, frames and ring. Here all three share one host; on a simulator,
# run one follower per display host (its image generator reading the follower's --shm ring) and point
# --follow at the leader's address. See README, "Several displays, several hosts".
x-whitecap: &whitecap
  build:
    context: ..
    dockerfile: docker/Dockerfile
  image: whitecap:latest
  shm_size: "1gb"
  healthcheck:
    test: ["CMD", "python", "-c", "import sys, urllib.request; sys.exit(urllib.request.urlopen('http://127.0.0.1:8000/v1/health', timeout=2).status != 200)"]
    interval: 10s
    timeout: 3s
    start_period: 60s
    retries: 3
  restart: unless-stopped

services:
  leader:
    <<: *whitecap
    # --allow-host leader: the followers reach it by its service name
    command: ["whitecap", "serve", "--host", "0.0.0.0", "--port", "8000", "--viewer", "/opt/whitecap/share/viewer",
              "--config", "/config/whitecap.toml", "--allow-host", "leader",
              "--clock", "wall", "--epoch", "${WHITECAP_EPOCH:-2026-01-01T00:00:00Z}"]
    ports:
      - "127.0.0.1:8000:8000"
    environment:
      WHITECAP_TOKEN: ${WHITECAP_TOKEN:-}
    volumes:
      - ./config:/config:ro     # whitecap.toml ([sea] and [ocean]); the followers take it from the leader

  follower-1:
    <<: *whitecap
    # The image generator of this display reads the ring "whitecap-1"; to read it from the host, share
    # the host's IPC namespace (ipc: host) and read as the image's user, uid 10001.
    command: ["whitecap", "serve", "--host", "0.0.0.0", "--port", "8000", "--viewer", "/opt/whitecap/share/viewer",
              "--follow", "http://leader:8000", "--shm", "whitecap-1"]
    ports:
      - "127.0.0.1:8001:8000"
    depends_on:
      leader:
        condition: service_healthy

  follower-2:
    <<: *whitecap
    command: ["whitecap", "serve", "--host", "0.0.0.0", "--port", "8000", "--viewer", "/opt/whitecap/share/viewer",
              "--follow", "http://leader:8000", "--shm", "whitecap-2"]
    ports:
      - "127.0.0.1:8002:8000"
    depends_on:
      leader:
        condition: service_healthy
