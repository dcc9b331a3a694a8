#!/usr/bin/env bash
# docs/python.md's snippets (pandas on the outcomes view, h5py on a snapshot and a
# series, matplotlib map and time series) run as written on a real campaign, and what
# they read agrees with the database (tests/ecosystem/run_python_doc.py).
. "$(dirname "$0")/common.sh"
skip_unless_python pandas h5py matplotlib
run_campaign
exec "$PY" "$SOURCE_ROOT/tests/ecosystem/run_python_doc.py" "$SOURCE_ROOT/docs/python.md" \
  "$SOURCE_ROOT/schemas/job.schema.json"
