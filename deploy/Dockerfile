# cfsnav in containers: a build stage that runs deploy/setup.sh (the same one command as on a
# laptop), and a runtime stage with the binaries, the configs and the shared libraries they
# load, nothing else. Build from the repository root:
#   deploy/make-base-image.sh        # only where the engine reaches no registry
#   docker build -f deploy/Dockerfile -t cfsnav .
# deploy/docker-compose.yml runs a learner and N actors from this image.
FROM debian:bookworm-slim AS build
# The packages first, in a layer of their own: a source change rebuilds only what follows.
COPY deploy/setup.sh /src/deploy/setup.sh
RUN /src/deploy/setup.sh --no-build --no-test-tools
# Only what the binaries are built from: a change to the docs, tests or configs alone
# (configs are copied into the runtime stage below) does not recompile the image.
COPY CMakeLists.txt /src/
COPY cmake/ /src/cmake/
COPY idl/ /src/idl/
COPY common/ /src/common/
COPY learner/ /src/learner/
COPY actor/ /src/actor/
# deploy/'s sources and the compiled-in DDS profile only: its stack, compose and Kubernetes files
# change no binary.
COPY deploy/CMakeLists.txt deploy/*.cc deploy/*.h deploy/cyclonedds.xml /src/deploy/
COPY deploy/study/ /src/deploy/study/
COPY flight/ /src/flight/
# Build; then list the Debian packages of the shared libraries the binaries link (the runtime
# stage installs those). ldd names /lib/... where dpkg may know /usr/lib/... (merged /usr):
# both are asked.
RUN BUILD_DIR=/build CMAKE_ARGS=-DCFSNAV_BUILD_TESTS=OFF /src/deploy/setup.sh --no-test-tools \
 && mkdir -p /out/bin \
 && cp /build/bin/cfsnav-learner /build/bin/cfsnav-actor /build/bin/cfsnav-launch /build/bin/cfsnav-eval \
       /build/bin/cfsnav-plot /build/bin/cfsnav-config /build/bin/cfsnav-scene /build/bin/cfsnav-export /out/bin/ \
 && for lib in $(ldd /out/bin/* | awk '/=> \// {print $3}' | sort -u); do \
      dpkg -S "$lib" 2>/dev/null || dpkg -S "$(readlink -f "$lib")" 2>/dev/null || echo "unowned: $lib" >&2; \
    done | cut -d: -f1 | sort -u > /out/runtime-packages.txt \
 && cat /out/runtime-packages.txt \
 && [ "$(wc -l < /out/runtime-packages.txt)" -gt 10 ]

FROM debian:bookworm-slim
COPY --from=build /out/runtime-packages.txt /opt/cfsnav/runtime-packages.txt
# Plus what is loaded or run at run time, not linked: Mesa's EGL and software GL, Chart.js,
# gnuplot (the charts of cfsnav-plot and cfsnav-eval).
RUN apt-get update -q \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
      $(cat /opt/cfsnav/runtime-packages.txt) libegl-mesa0 libgl1-mesa-dri libjs-chart.js gnuplot-nox \
 && rm -rf /var/lib/apt/lists/*
COPY --from=build /out/bin/ /opt/cfsnav/bin/
# The Docker Swarm stack's task entry (deploy/stack.yml).
COPY deploy/entry.sh /opt/cfsnav/bin/cfsnav-entry
COPY configs/ /opt/cfsnav/configs/
COPY deploy/cyclonedds.xml deploy/cyclonedds-containers.xml /opt/cfsnav/deploy/
ENV PATH=/opt/cfsnav/bin:$PATH
# An unprivileged user of its own, owning only the run directory's mount point (a new named
# volume there takes this owner). HOME on /tmp: Mesa and Cyclone write nothing else, and
# deploy/docker-compose.yml makes the root file system read-only with /tmp a tmpfs.
RUN useradd --system --uid 10001 --user-group --no-create-home --home-dir /tmp --shell /usr/sbin/nologin cfsnav \
 && install -d -o cfsnav -g cfsnav /runs
ENV HOME=/tmp
USER 10001:10001
WORKDIR /opt/cfsnav
CMD ["cfsnav-learner", "--help"]

