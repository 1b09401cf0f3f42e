# rotor_vib: one-command set-up, demo and tests. `make help` lists the targets.
#
# Every target that needs the environment depends on `setup`, which is idempotent: each stage
# leaves a stamp in .venv/ and is redone only when its inputs change.

PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
PIP    := $(VENV)/bin/pip
BUILD  := build/msg_defs
# Time-consuming stages leave stamps so a second `make setup` does nothing slow.
STAMP_DEPS := $(VENV)/.stamp-deps
STAMP_MSGS := $(VENV)/.stamp-msgs
STAMP_PKG  := $(VENV)/.stamp-pkg
# Foxglove's own client libraries (Node.js) the tests check the live view and the bags with
FOXGLOVE_CLIENT := tools/foxglove_client
STAMP_NPM  := $(FOXGLOVE_CLIENT)/node_modules/.stamp
MSG_SOURCES := msg_defs/CMakeLists.txt msg_defs/package.xml $(wildcard msg_defs/msg/*.msg) $(wildcard msg_defs/srv/*.srv)

.PHONY: help setup demo test test-offline test-stress lint docs clean distclean

help:
	@echo "make demo   set up, then run the main job (see README)"
	@echo "make test   set up, then run the test suite"
	@echo "make docs   the reference pages (doc/, Sphinx, warnings as errors) into doc/_build/html"
	@echo "make lint   ament_flake8 (ROS 2's rules) and docstrings on public functions; part of make test"
	@echo "make test-offline   only the tests that need no DDS, cluster or colcon build (pytest -m 'not dds ...')"
	@echo "make test-stress    the suite RUNS times (5) on a clean clone with BUSY cores (1) kept busy"
	@echo "make setup  create .venv with ROS 2 Jazzy wheels, build rotor_vib_msgs, install rotor_vib_node"
	@echo "make clean  remove build products (keeps .venv)"

setup: $(STAMP_PKG) $(STAMP_NPM)

$(STAMP_NPM): $(FOXGLOVE_CLIENT)/package.json $(FOXGLOVE_CLIENT)/package-lock.json
	@command -v npm >/dev/null || { echo "make setup: npm not found; the Foxglove checks need Node.js (apt-get install nodejs npm)" >&2; exit 1; }
	cd $(FOXGLOVE_CLIENT) && npm ci --no-audit --no-fund --loglevel=error
	touch $@

$(PY):
	$(PYTHON) -m venv $(VENV)
	$(PIP) install --quiet --upgrade "pip>=24"

$(STAMP_DEPS): requirements.txt tools/fix_cmake_exports.py | $(PY)
	$(PIP) install --quiet --disable-pip-version-check -r requirements.txt
	$(PY) tools/fix_cmake_exports.py $(VENV)
	touch $@

# rotor_vib_msgs: generated, compiled and installed into the venv prefix, which is an ament prefix.
# CMAKE_PREFIX_PATH and AMENT_PREFIX_PATH must both name the venv (rosidl_typesupport_c lookup).
$(STAMP_MSGS): $(STAMP_DEPS) $(MSG_SOURCES)
	rm -rf $(BUILD) && mkdir -p build
	CMAKE_PREFIX_PATH=$(abspath $(VENV)) AMENT_PREFIX_PATH=$(abspath $(VENV)) \
	  cmake -S msg_defs -B $(BUILD) -DCMAKE_INSTALL_PREFIX=$(abspath $(VENV)) \
	    -DPython3_EXECUTABLE=$(abspath $(PY)) -DBUILD_TESTING=OFF -DCMAKE_BUILD_TYPE=Release > $(BUILD).log 2>&1 \
	  || { tail -40 $(BUILD).log; exit 1; }
	CMAKE_PREFIX_PATH=$(abspath $(VENV)) AMENT_PREFIX_PATH=$(abspath $(VENV)) \
	  cmake --build $(BUILD) -j2 >> $(BUILD).log 2>&1 || { tail -40 $(BUILD).log; exit 1; }
	cmake --install $(BUILD) >> $(BUILD).log 2>&1 || { tail -40 $(BUILD).log; exit 1; }
	$(PY) -c "import rotor_vib_msgs.msg, rotor_vib_msgs.srv"
	touch $@

# rotor_vib_node, editable, so .venv/bin/rotor-vib and .venv/bin/rotor_vib_node run the working tree.
# The ament index marker and the executable under lib/<pkg>/ make the venv resolve the package the
# way `ros2 run` does on a colcon install.
# share/rotor_vib_node: real folders with each data file of setup.py linked (tools/venv_share.py), so
# that ros2 launch's os.walk finds the launch files as in a colcon install.
SHARE_FILES := $(shell find config launch -type f -not -name '*.pyc' 2>/dev/null)
$(STAMP_PKG): $(STAMP_MSGS) setup.py setup.cfg package.xml resource/rotor_vib_node tools/venv_ament_prefix.py \
              tools/venv_share.py $(SHARE_FILES)
	$(PIP) install --quiet --disable-pip-version-check --no-deps --no-build-isolation -e .
	$(PY) tools/venv_share.py $(VENV)
	mkdir -p $(VENV)/lib/rotor_vib_node
	ln -sfn ../../bin/rotor_vib_node $(VENV)/lib/rotor_vib_node/rotor_vib_node
	ln -sfn ../../bin/rotor_vib_recorder $(VENV)/lib/rotor_vib_node/rotor_vib_recorder
	ln -sfn ../../bin/flight_sim_bridge $(VENV)/lib/rotor_vib_node/flight_sim_bridge
	ln -sfn ../../bin/rotor_vib_foxglove $(VENV)/lib/rotor_vib_node/rotor_vib_foxglove
	$(PY) tools/venv_ament_prefix.py
	$(PY) -c "import rclpy, jsbsim, rotor_vib_msgs.msg, rotor_vib_node"
	touch $@

# the reference: doc/*.md (MyST) and the API from the docstrings; a warning fails the build
docs: setup
	$(PY) -m sphinx -b html -q -W --keep-going doc doc/_build/html
	@echo "make docs: doc/_build/html/index.html"

demo: setup
	$(PY) -m rotor_vib_node.demo --out demo_output

# pytest exits 5 when it collected no test: an empty suite is a defect, say so instead of passing.
# PYTEST_ARGS: extra pytest options (the stress script passes --junitxml).
# PYTEST_WORKERS: pytest-xdist workers (one per core); the tests that start ROS processes run on
# one of them, one at a time (tests/conftest.py); 0 runs everything in this process.
PYTEST_ARGS ?=
PYTEST_WORKERS ?= auto
XDIST = $(if $(filter 0,$(PYTEST_WORKERS)),,-n $(PYTEST_WORKERS) --dist loadgroup)
test: setup
	@$(PY) -m pytest -q tests $(XDIST) $(PYTEST_ARGS); status=$$?; \
	  if [ $$status -eq 5 ]; then echo "make test: pytest collected no tests" >&2; fi; exit $$status

# The markers are declared in setup.cfg: dds, cluster, packaging, linter.
test-offline: setup
	$(PY) -m pytest -q tests -m "not dds and not cluster and not packaging" $(XDIST) $(PYTEST_ARGS)

# The same checks as tests/test_lint.py (which make test runs), with flake8's own report.
lint: setup
	$(VENV)/bin/ament_flake8 rotor_vib_node tests tools scripts launch setup.py
	$(PY) -m flake8 --select=D101,D102,D103 rotor_vib_node

RUNS ?= 5
BUSY ?= 1
test-stress:
	$(PYTHON) tools/stress_test.py --runs $(RUNS) --busy $(BUSY)

clean:
	rm -rf build install log demo_output .pytest_cache doc/_build doc/generated

distclean: clean
	rm -rf $(VENV)
