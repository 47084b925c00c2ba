# depth_polygon_nav: every target does its own set-up (missing Debian packages, the catkin workspace).
#   make demo    run the main job on the bundled data (writes demo_out/)
#   make test    build and run every gtest and rostest; ends in "N passed, N failed"
#   make build   build the package
#   make lint    catkin_lint, clang-format check, flake8, lizard (part of make test)
#   make bench   build and run the benchmarks (writes bench_out/)
#   make bench-peer  drive the same scenes and goals with this package and with move_base (PEER_WS: a catkin
#                workspace with ros-planning/navigation built; writes bench_out/peer.md and peer.json)
#   make fuzz    build the libFuzzer targets with clang and run each for FUZZ_SECONDS (test/fuzz/README.md)
#   make test-sanitize  every gtest and rostest built with ASan + UBSan in its own workspace
#   make soak    a generated bag looped through the pipeline for SOAK_MINUTES (default 30): rate, frames,
#                latency, memory growth (make test runs 2 minutes of it)
SHELL := /bin/bash
ROOT  := $(CURDIR)
WS    ?= $(ROOT)/.build/ws
JOBS  ?= 2
# Debian's ROS lives in /usr; a pyenv python3 first in PATH lacks its modules.
export PATH := /usr/bin:/bin:/usr/sbin:/sbin:$(PATH)
export ROS_HOME ?= $(WS)/ros_home
export PYTHONDONTWRITEBYTECODE := 1
# Paths below the checkout are hashed relative to it, so another clone of the repository hits the cache.
export CCACHE_BASEDIR ?= $(ROOT)
CATKIN_ARGS := -DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE=/usr/bin/python3 -DCATKIN_ENABLE_TESTING=ON
SOURCE := source $(WS)/devel/setup.bash
# rostest runs its own master on a fixed port: one run at a time per machine.
ROSTEST_LOCK := /tmp/depth_polygon_nav-rostest.lock

.PHONY: all setup workspace build lint test install-check bench bench-peer demo clean drive-soak fuzz test-sanitize soak

all: build

setup:
	@scripts/setup_system.sh

workspace: setup
	@mkdir -p $(WS)/src $(ROS_HOME)
	@# catkin caches the test environment at the first configure; the generated Python messages
	@# directory must exist by then to be on that PYTHONPATH.
	@mkdir -p $(WS)/devel/lib/python3/dist-packages
	@ln -sfn $(ROOT) $(WS)/src/depth_polygon_nav

build: workspace
	cd $(WS) && catkin_make -j$(JOBS) $(CATKIN_ARGS)

# catkin_lint (warnings fatal), clang-format in check mode (scripts/format_cpp.sh reformats), flake8 over the
# Python files and cfg/, lizard (no function over 80 lines or complexity 25); scripts/lint.sh names what fails.
lint: setup
	@scripts/lint.sh

test: lint build
	cd $(WS) && catkin_make -j$(JOBS) $(CATKIN_ARGS) tests
	rm -rf $(WS)/build/test_results/depth_polygon_nav
	cd $(WS) && flock $(ROSTEST_LOCK) catkin_make -j1 $(CATKIN_ARGS) run_tests > $(WS)/run_tests.log 2>&1 \
	  || { tail -50 $(WS)/run_tests.log; exit 1; }
	@$(MAKE) --no-print-directory install-check
	@/usr/bin/python3 scripts/test_summary.py $(WS)/build/test_results/depth_polygon_nav

# The package as installed: make install into a temporary prefix, then a rostest of the pipeline with only
# that install space (and /usr) on the paths; its result joins the other tests' results.
install-check: build
	@prefix=$$(mktemp -d /tmp/dpn_install.XXXXXX) && trap 'rm -rf "$$prefix"' EXIT && \
	  { cd $(WS) && catkin_make -j$(JOBS) $(CATKIN_ARGS) -DCMAKE_INSTALL_PREFIX=$$prefix install \
	      > $(WS)/install.log 2>&1 || { tail -30 $(WS)/install.log; exit 1; }; } && \
	  env -u ROS_PACKAGE_PATH -u CMAKE_PREFIX_PATH -u PYTHONPATH -u LD_LIBRARY_PATH bash -c ' \
	    source "$$0/setup.bash" && test "$$(rospack find depth_polygon_nav)" = "$$0/share/depth_polygon_nav" && \
	    "$$0/lib/depth_polygon_nav/dpn" simulate --scene "$$0/share/depth_polygon_nav/config/scenes/thesis_room.yaml" \
	      --script "$$0/share/depth_polygon_nav/config/scripts/thesis_sweep.yaml" --out "$$0/sweep.bag" --quiet && \
	    flock $(ROSTEST_LOCK) rostest --package=depth_polygon_nav --results-base-dir $(WS)/build/test_results \
	      --results-filename rostest-install_space.xml $(ROOT)/test/install/pipeline_install.test bag:="$$0/sweep.bag" \
	      > $(WS)/install_check.log 2>&1 || { tail -30 $(WS)/install_check.log; exit 1; }' "$$prefix"

bench: build
	cd $(WS)/build && make -j$(JOBS) dpn_benchmarks
	@mkdir -p bench_out
	@$(SOURCE) && scripts/run_benchmarks.sh $(WS)/devel/lib/depth_polygon_nav bench_out

# Both systems in the same simulator over config/peer/bench_scenes.yaml (scripts/bench_peer.py). move_base is not
# in Debian: PEER_WS names the catkin workspace (devel or install space) it was built in; nothing here builds it.
PEER_MISSING := move_base not found: build ros-planning/navigation noetic-devel 9ad6441 into a catkin workspace and set PEER_WS=...
PEER_SETUP = $(firstword $(foreach s,devel install,$(if $(and $(PEER_WS),$(wildcard $(PEER_WS)/$(s)/lib/move_base/move_base)),$(PEER_WS)/$(s)/setup.bash)))
bench-peer:
	@[[ -n "$(PEER_SETUP)" ]] || { echo "$(PEER_MISSING)" >&2; exit 1; }
	@$(MAKE) --no-print-directory build
	@mkdir -p bench_out
	@$(SOURCE) && source "$(PEER_SETUP)" --extend && \
	  scripts/bench_peer.py --scenes config/peer/bench_scenes.yaml --out bench_out $(BENCH_PEER_ARGS)

# Every scene of config/scenes/ driven DRIVE_LEGS legs with the launch files' defaults (scene_drive.test), then
# the dynamic scene over 20 phases of the person's walk without the grid fusion (avoidance_dynamic.test); prints
# each leg and fails when a scene reaches fewer than 95 % of its goals or anything is touched.
DRIVE_LEGS ?= 10
DRIVE_SCENES ?= thesis_room laser_blind corridor dynamic empty_hall
drive-soak: build
	@$(SOURCE) && set -o pipefail && failed=0 && for scene in $(DRIVE_SCENES); do \
	  flock $(ROSTEST_LOCK) rostest --text depth_polygon_nav scene_drive.test scene:=$$scene legs:=$(DRIVE_LEGS) \
	    min_success:=0.95 2>&1 | tee $(WS)/drive_soak_$$scene.log | grep --line-buffered -oE "(avoidance phases:|phase [0-9]+:).*"; \
	  grep -q "RESULT: SUCCESS" $(WS)/drive_soak_$$scene.log || { echo "drive-soak: $$scene FAILED"; failed=1; }; \
	done; \
	flock $(ROSTEST_LOCK) rostest --text depth_polygon_nav avoidance_dynamic.test \
	  phases:=20 min_success:=0.95 time_limit:=1200 2>&1 | tee $(WS)/drive_soak.log \
	  | grep --line-buffered -oE "(avoidance phases:|phase [0-9]+:).*"; \
	grep -q "RESULT: SUCCESS" $(WS)/drive_soak.log || { echo "drive-soak: dynamic without fusion FAILED"; failed=1; }; \
	exit $$failed

# test/rostest/soak.test for SOAK_MINUTES: prints its "soak:" lines (rate, frames in / out / dropped, latency
# p95, manager RSS after the warm-up and at the end) and fails on 5 % memory growth.
SOAK_MINUTES ?= 30
soak: build
	@$(SOURCE) && set -o pipefail && flock $(ROSTEST_LOCK) rostest --text depth_polygon_nav soak.test \
	  duration:=$$(( $(SOAK_MINUTES) * 60 )) 2>&1 | tee $(WS)/soak.log | grep --line-buffered -oE "soak: .*"; \
	  grep -q "RESULT: SUCCESS" $(WS)/soak.log

demo: build
	@$(SOURCE) && scripts/demo.sh demo_out

# Fuzzing: a plain CMake build of the ROS-free libraries and the harnesses of test/fuzz/ (clang, libFuzzer).
FUZZ_SECONDS ?= 60
FUZZ_BUILD ?= $(ROOT)/.build/fuzz
fuzz:
	@scripts/setup_system.sh scripts/fuzz_packages.txt
	@scripts/run_fuzz.sh $(ROOT) $(FUZZ_BUILD) $(JOBS) $(FUZZ_SECONDS)

# The whole package with -DDPN_SANITIZE=ON in .build/sanitize/ws (its own workspace, set up like the main one).
SANITIZE_WS ?= $(ROOT)/.build/sanitize/ws
test-sanitize: setup
	@$(MAKE) --no-print-directory workspace WS=$(SANITIZE_WS) ROS_HOME=$(SANITIZE_WS)/ros_home
	@ROS_HOME=$(SANITIZE_WS)/ros_home scripts/test_sanitize.sh $(ROOT) $(SANITIZE_WS) $(JOBS) $(ROSTEST_LOCK) $(CATKIN_ARGS)

clean:
	rm -rf $(WS) demo_out bench_out
