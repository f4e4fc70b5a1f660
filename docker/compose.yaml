# vantage-server, and a short vantage-sim run against it. Debian's docker-compose (1.29) reads
# this format. Build the base first (docker/make-base-image), then:
#   BASE=local/bookworm docker-compose -f docker/compose.yaml up --build --abort-on-container-exit
version: "3.7"
services:
  vantage-server:
    image: vantage:latest
    build:
      context: ..
      dockerfile: docker/Dockerfile
      args:
        BASE: ${BASE:-local/bookworm}
    ports:
      - "127.0.0.1:50051:50051"
      - "127.0.0.1:9464:9464"  # Prometheus metrics
    volumes:
      - vantage-state:/var/lib/vantage
    restart: unless-stopped
  vantage-sim:
    image: vantage:latest
    depends_on:
      - vantage-server
    entrypoint:
      - vantage-sim
      - --server
      - vantage-server:50051
      - --object
      - torus
      - --size
      - "0.3"
      - --max-views
      - "4"
      - --resolution
      - "0.02"
      - --out
      - /tmp/vantage-sim
volumes:
  vantage-state:
