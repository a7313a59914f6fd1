# Two commands do all the set-up: `make demo` and `make test`; each builds .venv by itself.
PYTHON ?= python3
VENV   ?= .venv
BIN     = $(VENV)/bin
STAMP   = $(VENV)/.deps-stamp
# every package, build dependencies included, at the version constraints.txt pins
PINNED  = -c constraints.txt --build-constraint constraints.txt

.PHONY: demo test lint bench clean install lock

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
	$(BIN)/subtraj convert samples/gears.csv --feed 600mm/min --period 1ms -o out/gears.ngc
	$(BIN)/subtraj convert samples/gears.csv --feed 600mm/min --period 1ms -o out/gears.csv
	@echo "wrote out/gears.ngc and out/gears.csv"; head -n 12 out/gears.ngc

lint: install
	$(BIN)/ruff check core gcode cli tests benchmarks samples
	$(BIN)/mypy -p subtraj.core -p subtraj.gcode -p subtraj.cli  # the installed package

test: lint
	$(BIN)/python -m pytest

bench: install
	$(BIN)/python benchmarks/bench_sampler.py

clean:
	rm -rf $(VENV) out build *.egg-info

# constraints.txt anew from what the registry serves today (review the diff, then make test)
lock:
	rm -rf .lock-venv && $(PYTHON) -m venv .lock-venv
	.lock-venv/bin/python -m pip install --quiet --upgrade pip setuptools
	.lock-venv/bin/python -m pip install --quiet '.[dev]'
	{ sed -n '1,3p' constraints.txt; .lock-venv/bin/python -m pip freeze --all \
	  | grep -v '^subtraj' | sort -f; } > constraints.new && mv constraints.new constraints.txt
	rm -rf .lock-venv
