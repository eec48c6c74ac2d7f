"""Graph tests import their helpers (contract, graph_run) from this directory."""

from pathlib import Path
import sys

sys.path.insert(0, str(Path(__file__).resolve().parent))
