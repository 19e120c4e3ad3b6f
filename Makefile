# UAM vertiport arrival manager: the two commands are `make run` and `make test`.
#   make deps    install every Debian package the project needs (root; apt-get update only if one is missing)
#   make build   catkin_make with Debian's /usr/bin/python3
#   make test    deps + build + every gtest and rostest; last line "N passed, N failed"
#   make run     deps + build + one scenario (SCENARIO=emergent by default; any config/scenarios/<name>.yaml);
#                LAUNCH_ARGS="name:=value ..." passes launch arguments (launch/scenario.launch), e.g. battery_aware:=false
SHELL := /bin/bash
# catkin and every ROS tool need Debian's python3 (a pyenv python3 may shadow it).
export PATH := /usr/bin:/bin:/usr/sbin:/sbin:$(PATH)
export ROS_HOME ?= $(CURDIR)/build/ros_home
# catkin caches the configure-time environment for run_tests; on a fresh clone the devel space's
# Python path does not exist yet at that time, so name it here (rostest scripts import uam_msgs).
export PYTHONPATH := $(CURDIR)/devel/lib/python3/dist-packages$(if $(PYTHONPATH),:$(PYTHONPATH))
JOBS ?= 2
SCENARIO ?= emergent
LAUNCH_ARGS ?=

DEB_PACKAGES := \
  catkin ros-core-dev ros-core rosout rosbash python3-roslaunch python3-rostest python3-rosbag \
  libtf2-ros-dev libtf2-geometry-msgs-dev libtf2-msgs-dev python3-tf2-ros \
  libroscpp-dev librosbag-dev librostest-dev libstd-msgs-dev libgeometry-msgs-dev \
  libnav-msgs-dev libvisualization-msgs-dev libdiagnostic-updater-dev libdiagnostic-msgs-dev \
  nlohmann-json3-dev libcli11-dev python3-diagnostic-msgs libsensor-msgs-dev python3-sensor-msgs \
  coinor-libipopt-dev libnlopt-cxx-dev coinor-libcbc-dev libeigen3-dev libyaml-cpp-dev \
  liblapack-dev libblas-dev pkg-config libgtest-dev googletest g++ cmake make \
  python3-numpy python3-matplotlib python3-yaml slurm-wlm munge

CATKIN_ARGS := -DPYTHON_EXECUTABLE=/usr/bin/python3 -DCMAKE_BUILD_TYPE=Release

.PHONY: deps build test run clean
deps:
	@missing=""; \
	for p in $(DEB_PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "[deps] installing:$$missing"; \
	  SUDO=""; [ "$$(id -u)" -eq 0 ] || SUDO="sudo"; \
	  $$SUDO apt-get update -q && \
	  DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -q --no-install-recommends $$missing; \
	else echo "[deps] all $(words $(DEB_PACKAGES)) Debian packages present"; fi

build: deps
	@mkdir -p $(ROS_HOME)
	catkin_make -j$(JOBS) $(CATKIN_ARGS)

# catkin_make run_tests exits 0 even when tests fail: catkin_test_results gives the verdict.
test: build
	@rm -rf build/test_results
	@# build every test target first: a test that does not compile must fail the run, not vanish from it
	catkin_make -j$(JOBS) $(CATKIN_ARGS) tests
	-catkin_make -j$(JOBS) $(CATKIN_ARGS) run_tests
	@/usr/bin/python3 tools/test_summary.py build/test_results

run: build
	@bash tools/run_scenario.sh $(SCENARIO) $(LAUNCH_ARGS)

clean:
	rm -rf build devel install
