# The SPRING NVB workspace on Debian 12, built by the same script as `./spring setup`.
#   docker build -f docker/Dockerfile -t spring-nvb .
#   docker run --rm -it spring-nvb                      # full stack (roslaunch) on the fake ARI
#   docker run --rm spring-nvb ./spring test            # every test
FROM debian:12
ENV DEBIAN_FRONTEND=noninteractive LANG=C.UTF-8
RUN apt-get update -qq && apt-get install -y -qq --no-install-recommends ca-certificates git \
    && rm -rf /var/lib/apt/lists/*
WORKDIR /spring
# Install first (cached layer), then the sources.
COPY scripts/ scripts/
RUN bash scripts/install.sh
COPY . .
RUN ./spring build
ENV ROS_HOME=/spring/.ros ROS_IP=127.0.0.1
EXPOSE 8090
CMD ["./spring", "launch", "waiting_room"]
