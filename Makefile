# The two commands a newcomer needs: `make run` and `make test` (see README.md).
SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed-stamp
SAMPLE_A := resources/samples/skirt.obj
SAMPLE_B := resources/samples/crop_top.obj
XVFB := xvfb-run -a -s "-screen 0 1920x1200x24 +extension GLX +render -noreset"

.PHONY: run test test-fast system-deps venv bench samples package clean screenshots

$(STAMP): pyproject.toml
	@test -x $(PY) || $(PYTHON) -m venv $(VENV) || { bash scripts/system-deps.sh && $(PYTHON) -m venv $(VENV); }
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -e ".[gui,test,package]"
	$(PY) -m engine.warm
	@touch $(STAMP)

venv: $(STAMP)

system-deps:
	@bash scripts/system-deps.sh

# Opens the application on the bundled sample pair (skirt + crop top).
run: system-deps $(STAMP)
	@if [ -n "$$DISPLAY" ] || [ -n "$$WAYLAND_DISPLAY" ]; then \
	  $(PY) -m reconfig_gui $(SAMPLE_A) $(SAMPLE_B); \
	else \
	  echo "No screen found: running under Xvfb (nothing will be visible)."; \
	  $(XVFB) $(PY) -m reconfig_gui $(SAMPLE_A) $(SAMPLE_B); \
	fi

# The whole suite, under a virtual X screen so the 3D views really render.
test: system-deps $(STAMP)
	$(XVFB) $(PY) -m pytest -q $(PYTEST_ARGS)

samples: $(STAMP)
	$(PY) scripts/make_samples.py

bench: $(STAMP)
	$(PY) bench/run_all.py

screenshots: system-deps $(STAMP)
	$(XVFB) $(PY) scripts/screenshots.py

package: system-deps $(STAMP)
	bash packaging/build.sh

clean:
	rm -rf build dist packaging/build packaging/dist .pytest_cache
