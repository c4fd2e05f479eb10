#!/usr/bin/env python3
"""Stands in for scripts/plot_results.py in test_programs_simulate: records the arguments it was
given (as JSON, to $USV_FAKE_PLOT_RECORD) and exits with $USV_FAKE_PLOT_EXIT (default 0)."""
import json
import os
import sys

with open(os.environ["USV_FAKE_PLOT_RECORD"], "w") as f:
    json.dump(sys.argv, f)
sys.exit(int(os.environ.get("USV_FAKE_PLOT_EXIT", "0")))
