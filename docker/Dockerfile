# dds-swarm image: swarm, swarm-sim and swarm-agent on Debian 12 with Debian's Fast DDS 2.9.
#
#   docker/build_images.sh            makes the base images if needed (no registry), then
#                                     docker build --network host -f docker/Dockerfile .
#
# Stage 1 (builder, debian:bookworm): the Debian -dev packages of tools/install_deps.sh
# --build, then an -O2 build of the three executables (no tests, no benchmarks).
# Stage 2 (runtime, debian:bookworm-slim): only the Debian packages that own the shared
# libraries those executables load (found with ldd in stage 1), a non-root user `swarm`
# (uid 10001), and the executables in /usr/local/bin. swarm-sim and swarm-agent stop cleanly
# on SIGTERM (docker stop); the generated compose file also sets `init: true`.
#
# Every DDS participant is loopback-only unless given --dds-interface / --dds-profile;
# `swarm compose` gives each container its own address on an internal compose network.
#
# Hardening (docs/docker.md "Container hardening"): the runtime image has no setuid/setgid
# file, and nothing in it needs a capability or a writable root file system: the generated
# compose file runs every container with cap_drop ALL, no-new-privileges, read_only and a
# tmpfs on /tmp; the sim writes only to its /out bind mount. By hand:
#   docker run --rm --network none --cap-drop ALL --security-opt no-new-privileges:true \
#     --read-only --tmpfs /tmp:rw,noexec,nosuid,nodev,size=16m dds-swarm:latest swarm list

FROM debian:bookworm AS builder
ARG DEBIAN_FRONTEND=noninteractive
COPY tools/install_deps.sh /tmp/install_deps.sh
# /usr/share/man/man1 must exist for the OpenJDK postinst that fastddsgen pulls in.
RUN mkdir -p /usr/share/man/man1 \
 && /tmp/install_deps.sh --build \
 && rm -rf /var/lib/apt/lists/*
COPY . /src
# RelWithDebInfo (-O2, as the tested default preset; GCC 12 warns falsely at -O3 in
# std::string concatenation), stripped below.
RUN cmake -S /src -B /build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DSWARM_BUILD_TESTS=OFF -DSWARM_BUILD_BENCHMARKS=OFF \
 && cmake --build /build --target swarm swarm-sim swarm-agent \
 && mkdir -p /out/bin \
 && cp /build/swarm /build/swarm-sim /build/swarm-agent /out/bin/ \
 && strip --strip-unneeded /out/bin/* \
 && /src/docker/runtime_packages.sh /out/bin/* > /out/runtime-packages.txt \
 && echo "runtime packages:" $(cat /out/runtime-packages.txt)

FROM debian:bookworm-slim AS runtime
ARG DEBIAN_FRONTEND=noninteractive
COPY --from=builder /out/runtime-packages.txt /tmp/runtime-packages.txt
RUN apt-get update \
 && xargs -a /tmp/runtime-packages.txt apt-get install -y --no-install-recommends \
 && rm -rf /var/lib/apt/lists/* /tmp/runtime-packages.txt \
 && useradd --uid 10001 --user-group --create-home --home-dir /home/swarm --shell /usr/sbin/nologin swarm \
 && find / -xdev -type f -perm /6000 -exec chmod ug-s {} + \
 && test -z "$(find / -xdev -type f -perm /6000 -print -quit)"
COPY --from=builder /out/bin/ /usr/local/bin/
USER 10001:10001
WORKDIR /home/swarm
STOPSIGNAL SIGTERM
LABEL org.opencontainers.image.title="dds-swarm" \
      org.opencontainers.image.description="Cooperative 3-D UAV path planning over Fast DDS: swarm, swarm-sim, swarm-agent"
CMD ["swarm", "--help"]
