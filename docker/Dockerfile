# netmrac runtime image: the pinned stack of requirements.lock (numpy, scipy, matplotlib, the bag
# readers mcap and rosbags, ROS 2 Jazzy rclpy wheels from PyPI) and the netmrac package
# (installed, not editable). No ROS installation needed.
#
#   docker build -f docker/Dockerfile -t netmrac:latest .        (from the repository root)
#   docker run --rm netmrac:latest launch paper_m1 --duration 1 --out /tmp/runs
#   docker run --rm netmrac:latest agent --agents 3 --ros-args --params-file /netmrac/params/agents.yaml
#
# The entrypoint (docker/entrypoint.sh) runs agent | leader | recorder | a `netmrac` command
# (launch, simulate, analyze, replay, paper, graph, compose) | any command.
# `netmrac compose` writes a compose file with one service per node.
# tests/docker/test_dockerfile.py replays the steps below in a fresh venv (docs/deployment.md).
#
# Layers: the dependencies (from pyproject.toml and requirements.lock only) come before the
# code, so an edit of the code reinstalls netmrac alone, not the ~100 ROS wheels.
# The base is pinned to an exact tag (the Python and Debian release the replay test stands in
# with); to pin its digest too: docker buildx imagetools inspect python:3.11.7-slim-bookworm,
# then FROM python:3.11.7-slim-bookworm@sha256:<digest>.
FROM python:3.11.7-slim-bookworm

ENV PYTHONUNBUFFERED=1 \
    PIP_NO_CACHE_DIR=1 \
    PIP_DISABLE_PIP_VERSION_CHECK=1 \
    VIRTUAL_ENV=/opt/venv \
    PATH=/opt/venv/bin:$PATH \
    AMENT_PREFIX_PATH=/opt/venv \
    RMW_IMPLEMENTATION=rmw_fastrtps_cpp \
    RCUTILS_COLORIZED_OUTPUT=0 \
    ROS_HOME=/tmp/ros \
    ROS_LOG_DIR=/tmp/ros/log \
    MPLBACKEND=Agg \
    MPLCONFIGDIR=/tmp/matplotlib

# The image's default user (not root); `docker run --user UID:GID` or compose's --user to own
# mounted output as someone else.
RUN useradd --uid 1000 --user-group --no-create-home --home-dir /netmrac --shell /bin/sh netmrac

WORKDIR /opt/netmrac
# Dependency layer: netmrac's requirements and its [ros] extra, at the pins of
# requirements.lock (the lock holds pins only; the same pins as `make`).
COPY pyproject.toml requirements.lock ./
RUN python -m venv /opt/venv \
 && python -c "import tomllib; p = tomllib.load(open('pyproject.toml', 'rb'))['project']; print('\n'.join(p['dependencies'] + p['optional-dependencies']['ros']))" > requirements.in \
 && pip install -q -c requirements.lock -r requirements.in

# Code layer: the package (its agent/, leader/ and graph/ are symlinks to the design card's
# folders) and what pyproject.toml names (README.md, LICENSE); its dependencies are all there.
COPY README.md LICENSE ./
COPY netmrac/ netmrac/
COPY netmrac_agent/ netmrac_agent/
COPY netmrac_leader/ netmrac_leader/
COPY netmrac_graph/ netmrac_graph/
RUN pip install -q --no-deps . \
 && pip check

COPY scripts/ scripts/
COPY docker/entrypoint.sh /usr/local/bin/netmrac-entrypoint
# /netmrac: working directory of the compose services (params/ and out/ are mounted there)
RUN mkdir -p /netmrac && chmod 1777 /netmrac

USER netmrac
WORKDIR /netmrac
ENTRYPOINT ["netmrac-entrypoint"]
CMD ["help"]
