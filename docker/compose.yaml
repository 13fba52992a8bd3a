# docker compose -f docker/compose.yaml up --build
# The web viewer (clients/web) is served by this same service at /viewer/.
services:
  whitecap:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: whitecap:latest
    command: ["whitecap", "serve", "--host", "0.0.0.0", "--port", "8000", "--viewer", "/opt/whitecap/share/viewer",
              "--config", "/config/whitecap.toml"]
    ports:
      - "127.0.0.1:8000:8000"   # loopback on the host; widen deliberately, with a token
    environment:
      WHITECAP_TOKEN: ${WHITECAP_TOKEN:-}
    volumes:
      - ./config:/config:ro     # put whitecap.toml ([sea] and [ocean] tables) here
    # For host processes to read the --shm ring, share the host's IPC namespace instead; the ring is
    # created mode 0600 by the image's user, uid 10001, so read it on the host as that uid:
    # ipc: host
    shm_size: "1gb"
    healthcheck:
      test: ["CMD", "python", "-c", "import sys, urllib.request; sys.exit(urllib.request.urlopen('http://127.0.0.1:8000/v1/health', timeout=2).status != 200)"]
      interval: 10s
      timeout: 3s
      start_period: 60s
      retries: 3
    restart: unless-stopped
