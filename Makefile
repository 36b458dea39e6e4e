# `make run` and `make test` work on a fresh machine with only Python and pip:
# each creates .venv when missing and installs specdesc with its test extras first.
PYTHON ?= python3
VENV   ?= .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.specdesc-installed

.PHONY: run test install bench clean-cache wheel wheel-check

$(STAMP): pyproject.toml
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV) || \
	  { $(PYTHON) -m pip install --quiet virtualenv && $(PYTHON) -m virtualenv $(VENV); }
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test]'
	@touch $(STAMP)

install: $(STAMP)

# The main job: LESI retrieval on the embedded synthetic dataset (python run.py).
run: $(STAMP)
	$(BIN)/python run.py

test: $(STAMP)
	$(BIN)/python -m pytest -ra $(PYTEST_ARGS)

bench: $(STAMP)
	$(BIN)/python benchmarks/bench_michael.py

# Everything specdesc cached: spectra, transformed meshes and point clouds, unpacked benchmark archives.
clean-cache: $(STAMP)
	@root=$$($(BIN)/python -c "from specdesc.store import cache_root; print(cache_root())"); \
	  for d in spectra meshes data; do \
	    if [ -d "$$root/$$d" ]; then echo "removing $$root/$$d ($$(du -sh "$$root/$$d" | cut -f1))"; rm -rf "$$root/$$d"; fi; \
	  done

# The wheel, and the application installed from it into a fresh virtual environment outside the checkout:
# `specdesc run` from another folder, the default job and a quick preset (CI runs this after the tests).
WHEEL_TMP ?= $(shell mktemp -d 2>/dev/null || echo /tmp/specdesc-wheel)
wheel: $(STAMP)
	rm -rf dist && $(BIN)/python -m pip wheel --quiet --no-deps -w dist . && rm -rf build

wheel-check: wheel
	$(PYTHON) -m venv $(WHEEL_TMP)/venv
	$(WHEEL_TMP)/venv/bin/python -m pip install --quiet dist/specdesc-*.whl
	cd $(WHEEL_TMP) && $(WHEEL_TMP)/venv/bin/specdesc run paths.output=$(WHEEL_TMP)/out paths.cache=$(WHEEL_TMP)/cache
	cd $(WHEEL_TMP) && $(WHEEL_TMP)/venv/bin/specdesc run experiment=paper_quick paths.output=$(WHEEL_TMP)/out \
	  paths.cache=$(WHEEL_TMP)/cache
	test -s $(WHEEL_TMP)/out/runs/*/*_paper_quick/report.md
	cd $(WHEEL_TMP) && $(WHEEL_TMP)/venv/bin/specdesc list > /dev/null
	rm -rf $(WHEEL_TMP)
