# coquad: two commands for a fresh machine.
#   make demo   set up if needed, fly the default mission (set-point, TLQR, lockstep)
#   make test   set up if needed, run the whole suite
SHELL := /bin/bash
.DEFAULT_GOAL := help
ENV := source scripts/env.sh
PYTEST_ARGS ?=

.PHONY: help setup demo test lint bench clean

help:
	@echo "make demo | make test | make lint | make bench | make clean"

setup:
	@scripts/bootstrap.sh

demo: setup
	@$(ENV) && python scripts/coquad_launch.py --scenario setpoint --controller tlqr \
	  --mode lockstep --out runs/demo

test: setup
	@$(ENV) && scripts/run_tests.sh $(PYTEST_ARGS)

lint: setup
	@$(ENV) && ruff check .

bench: setup
	@$(ENV) && python bench/run_all.py

clean:
	rm -rf build install log runs
	find src -name "*.so" -delete
