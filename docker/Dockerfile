# Vantage: a build stage with Debian's -dev packages, and a slim runtime stage with only the
# runtime libraries, the two binaries and a non-root user. No registry is reachable here:
# docker/make-base-image builds a local bookworm base, and builds pass --build-arg BASE=local/bookworm.
ARG BASE=debian:bookworm-slim

FROM ${BASE} AS build
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      build-essential cmake ninja-build pkg-config \
      libeigen3-dev liboctomap-dev libdynamicedt3d-dev libspdlog-dev libcli11-dev \
      libgrpc++-dev libprotobuf-dev protobuf-compiler protobuf-compiler-grpc libyaml-cpp-dev \
      libassimp-dev libembree-dev libnanoflann-dev nlohmann-json3-dev zlib1g-dev libzstd-dev libssl-dev \
      liburdfdom-dev libkdl-parser-dev liborocos-kdl-dev libompl-dev libfcl-dev libglpk-dev \
      golang-github-gogo-googleapis-dev libcpp-httplib-dev libjs-three \
 && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY CMakeLists.txt ./
COPY cmake cmake
COPY proto proto
COPY core core
COPY wire wire
COPY sim sim
COPY server server
COPY client client
RUN cmake -S . -B /build -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DVANTAGE_BUILD_TESTS=OFF -DVANTAGE_BUILD_BENCH=OFF -DVANTAGE_BUILD_ROS=OFF \
 && cmake --build /build -j "$(nproc)" --target vantage-server vantage-sim \
 && strip /build/server/vantage-server /build/client/sim/vantage-sim

FROM ${BASE}
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      libgrpc++1.51 libprotobuf32 liboctomap1.9 libdynamicedt3d1.9 libspdlog1.10 \
      libyaml-cpp0.7 libassimp5 libembree3-3 zlib1g libzstd1 \
      liburdfdom-model3.0 libkdl-parser1d liborocos-kdl1.5 libconsole-bridge1.0 libompl16 libfcl0.7 libglpk40 \
      libcpp-httplib0.11 \
 && rm -rf /var/lib/apt/lists/* \
 && useradd --system --uid 10001 --home-dir /nonexistent --shell /usr/sbin/nologin vantage \
 && mkdir -p /var/lib/vantage && chown vantage /var/lib/vantage
COPY --from=build /build/server/vantage-server /build/client/sim/vantage-sim /usr/local/bin/
COPY --from=build /build/server/viewer /usr/local/share/vantage/viewer
USER vantage
# The sessions' state: a restarted container (or a new one on the same volume) brings them back.
VOLUME /var/lib/vantage
# gRPC, and Prometheus metrics at :9464/metrics (the health check stays gRPC).
EXPOSE 50051 9464
HEALTHCHECK --interval=5s --timeout=3s --start-period=5s --retries=3 \
  CMD ["vantage-server", "--probe", "127.0.0.1:50051"]
ENTRYPOINT ["vantage-server", "--listen", "0.0.0.0:50051", "--state-dir", "/var/lib/vantage", \
            "--metrics-listen", "0.0.0.0:9464"]
