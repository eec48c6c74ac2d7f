#!/usr/bin/env bash
# Run the whole suite (lint included). Fails if no test ran: pytest exits 5 then.
# Two workers (pytest-xdist): the graph tests one after another on one, the in-process tests
# on the other (conftest.py's groups). Arguments go to pytest (``-n 0``: one process).
set -uo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
ruff check . || { echo "run_tests: ruff found problems" >&2; exit 1; }
python -m pytest -n 2 --dist loadgroup "$@"
code=$?
if [ "$code" -eq 5 ]; then echo "run_tests: no test was collected" >&2; exit 1; fi
exit "$code"
