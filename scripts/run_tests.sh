#!/usr/bin/env bash
# Run the whole suite (lint included). Fails if no test ran: pytest exits 5 then.
set -uo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
ruff check . || { echo "run_tests: ruff found problems" >&2; exit 1; }
python -m pytest "$@"
code=$?
if [ "$code" -eq 5 ]; then echo "run_tests: no test was collected" >&2; exit 1; fi
exit "$code"
