# Two vantage-server replicas behind nginx, and a short vantage-sim run through the proxy. nginx
# routes by a consistent hash of the x-session-id metadata, so every call of a session reaches
# the replica that holds it. Build the base first (docker/make-base-image), then:
#   BASE=local/bookworm docker-compose -f docker/compose.replicas.yaml up --build \
#     --abort-on-container-exit --exit-code-from vantage-sim
version: "3.7"
services:
  replica1:
    image: vantage:latest
    build:
      context: ..
      dockerfile: docker/Dockerfile
      args:
        BASE: ${BASE:-local/bookworm}
    # Each replica owns its state; one that dies is started again with its sessions.
    volumes:
      - replica1-state:/var/lib/vantage
    restart: unless-stopped
  replica2:
    image: vantage:latest
    depends_on:
      - replica1
    volumes:
      - replica2-state:/var/lib/vantage
    restart: unless-stopped
  proxy:
    image: vantage-nginx:latest
    build:
      context: ..
      dockerfile: docker/Dockerfile.nginx
      args:
        BASE: ${BASE:-local/bookworm}
    depends_on:
      - replica1
      - replica2
    ports:
      - "127.0.0.1:50061:50051"
  vantage-sim:
    image: vantage:latest
    depends_on:
      - proxy
    entrypoint:
      - vantage-sim
      - --server
      - proxy:50051
      - --object
      - torus
      - --size
      - "0.3"
      - --out
      - /tmp/vantage-sim
    # docker/test's run replaces these to make the reconstruction longer.
    command:
      - --max-views
      - "4"
      - --resolution
      - "0.02"
volumes:
  replica1-state:
  replica2-state:
