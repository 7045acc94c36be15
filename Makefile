# sar_slam: set-up, build, demo and tests in one place.
#   make demo   installs what is missing, builds, maps the bundled demo bag into out/demo/
#   make test   installs what is missing, builds, runs every test; last line "N passed, N failed"
SHELL := /bin/bash
ROOT := $(abspath $(dir $(lastword $(MAKEFILE_LIST))))
WS ?= $(ROOT)/.ws
JOBS ?= 2
export SAR_SLAM_DATASETS ?= $(abspath $(ROOT)/../shared/datasets)
# Debian's python3 first: ROS's python modules are installed for it only, and the first
# python3 on PATH may be another one (pyenv, conda).
export PATH := /usr/bin:$(PATH)
export ROS_HOME ?= $(WS)/ros_home
export ROS_LOG_DIR ?= $(WS)/ros_home/log

CATKIN_ARGS := -DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3 -DCATKIN_ENABLE_TESTING=ON
SOURCE_WS := source $(WS)/devel/setup.bash
DEMO_BAG := $(ROOT)/bags/demo_office.bag

.PHONY: all deps workspace build demo test bags clean
all: build

deps:
	@bash $(ROOT)/scripts/install_deps.sh

workspace:
	@mkdir -p $(WS)/src $(ROS_LOG_DIR)
	@ln -sfn $(ROOT) $(WS)/src/sar_slam

build: deps workspace
	cd $(WS) && catkin_make -j$(JOBS) $(CATKIN_ARGS)

demo: build
	@rm -rf $(ROOT)/out/demo && mkdir -p $(ROOT)/out/demo
	$(ROOT)/scripts/run offline_mapper --bag $(DEMO_BAG) --pipeline dpslam --out $(ROOT)/out/demo --seed 1
	@echo "the trajectory against the bag's ground truth:"
	$(ROOT)/scripts/run evaluate_trajectory $(ROOT)/out/demo/ground_truth.tum $(ROOT)/out/demo/trajectory.tum
	@echo "demo outputs in $(ROOT)/out/demo:" && ls -l $(ROOT)/out/demo

test: build
	@rm -rf $(WS)/build/test_results
	cd $(WS) && $(SOURCE_WS) && catkin_make -j$(JOBS) $(CATKIN_ARGS) tests
	cd $(WS) && $(SOURCE_WS) && catkin_make -j1 $(CATKIN_ARGS) run_tests || true
	@# After run_tests, which empties the results folder before it starts.
	bash $(ROOT)/scripts/static_checks.sh $(WS)/build/test_results/sar_slam $(WS)/src/sar_slam
	@/usr/bin/python3 $(ROOT)/scripts/test_summary.py $(WS)/build/test_results

# Regenerates the project's own demo bag (deterministic: the same seed gives the same bytes).
bags: build
	$(ROOT)/scripts/run make_demo_bag $(DEMO_BAG) --seed 1

clean:
	rm -rf $(WS) $(ROOT)/out
