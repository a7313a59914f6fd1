# Two commands do all the set-up: `make demo` and `make test`; each builds .venv by itself.
# `make test-min` runs the tests against the lowest versions pyproject.toml declares.
PYTHON ?= python3
VENV   ?= .venv
BIN     = $(VENV)/bin
STAMP   = $(VENV)/.deps-stamp
# every package, build dependencies included, at the version constraints.txt pins
PINNED  = -c constraints.txt --build-constraint constraints.txt
# the lowest Python and versions declared: python3.10 (on PATH, or pyenv's), else python3
PYTHON_MIN ?= $(shell for p in python3.10 $$HOME/.pyenv/versions/3.10*/bin/python3.10 python3; \
  do "$$p" -c 'import venv' 2>/dev/null && { echo "$$p"; break; }; done)
MIN_VENV   ?= .venv-min
MIN_STAMP   = $(MIN_VENV)/.deps-stamp
LOWEST      = -c constraints-min.txt --build-constraint constraints-min.txt

.PHONY: demo test lint bench clean install lock test-min lock-min

$(STAMP): pyproject.toml constraints.txt
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet -c constraints.txt pip
	$(BIN)/python -m pip install --quiet $(PINNED) '.[dev]'
	touch $(STAMP)

# The tests run against the installed package (a regular, non-editable install of this tree).
install: $(STAMP)
	rm -rf build  # setuptools' build folder would carry modules that no longer exist
	$(BIN)/python -m pip install --quiet $(PINNED) --no-deps --force-reinstall .

demo: install
	@mkdir -p out
	$(BIN)/subtraj convert samples/fusion_flower.nc --tolerance 0.01mm -o out/fusion_flower.ngc
	$(BIN)/subtraj convert samples/fusion_flower.nc --tolerance 0.01mm --max-velocity 100mm/s \
	    --max-accel 1000mm/s^2 -o out/fusion_flower.csv
	$(BIN)/subtraj convert samples/gears.csv --feed 600mm/min --period 1ms -o out/gears.ngc
	@echo "wrote out/fusion_flower.ngc (G-code), out/fusion_flower.csv (its servo table), out/gears.ngc"
	@head -n 14 out/fusion_flower.ngc; head -n 3 out/fusion_flower.csv

lint: install
	$(BIN)/ruff check core gcode cli tests benchmarks samples setup.py
	$(BIN)/mypy -p subtraj.core -p subtraj.gcode -p subtraj.cli  # the installed package

test: lint
	$(BIN)/python -m pytest

bench: install
	$(BIN)/python benchmarks/bench_sampler.py

clean:
	rm -rf $(VENV) $(MIN_VENV) out build *.egg-info

# The tests (not the linters: they run at the pinned versions) against the lowest versions.
$(MIN_STAMP): pyproject.toml constraints-min.txt
	$(PYTHON_MIN) -m venv $(MIN_VENV)
	$(MIN_VENV)/bin/python -m pip install --quiet -c constraints-min.txt pip
	$(MIN_VENV)/bin/python -m pip install --quiet $(LOWEST) '.[test]'
	touch $(MIN_STAMP)

test-min: $(MIN_STAMP)
	rm -rf build
	$(MIN_VENV)/bin/python -m pip install --quiet $(LOWEST) --no-deps --force-reinstall .
	$(MIN_VENV)/bin/python -c 'import platform, numpy, numba, scipy; print("lowest versions:", \
	  "Python", platform.python_version(), "numpy", numpy.__version__, "numba", \
	  numba.__version__, "scipy", scipy.__version__)'
	$(MIN_VENV)/bin/python -m pytest

# constraints.txt anew from what the registry serves today (review the diff, then make test)
lock:
	rm -rf .lock-venv && $(PYTHON) -m venv .lock-venv
	.lock-venv/bin/python -m pip install --quiet --upgrade pip setuptools
	.lock-venv/bin/python -m pip install --quiet '.[dev]'
	{ sed -n '1,3p' constraints.txt; .lock-venv/bin/python -m pip freeze --all \
	  | grep -v '^subtraj' | sort -f; } > constraints.new && mv constraints.new constraints.txt
	rm -rf .lock-venv

# constraints-min.txt's resolved part anew, from its first block (the lowest versions)
lock-min:
	rm -rf .lock-venv && $(PYTHON_MIN) -m venv .lock-venv
	sed '/^# resolved/q' constraints-min.txt > .lock-head
	grep -v '^#' .lock-head > .lock-lowest
	.lock-venv/bin/python -m pip install --quiet -c .lock-lowest pip
	.lock-venv/bin/python -m pip install --quiet -c .lock-lowest --build-constraint .lock-lowest '.[test]'
	{ cat .lock-head; .lock-venv/bin/python -m pip freeze --all | grep -v '^subtraj' \
	  | grep -vixF -f .lock-lowest | sort -f; } > constraints-min.new
	mv constraints-min.new constraints-min.txt
	rm -rf .lock-venv .lock-head .lock-lowest
