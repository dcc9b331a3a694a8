# Runs the Python snippets of docs/python.md in order, in one namespace, in the current
# folder (where tests/ecosystem/test_python.sh ran a campaign into demo.db), then checks
# what they computed against the database and the files read another way. Prints TAP.
# usage: python3 run_python_doc.py DOC.md JOB_SCHEMA.json
import json
import re
import sqlite3
import sys

from tap import check, done  # tests/ecosystem/tap.py, beside this file

doc, schema = sys.argv[1], sys.argv[2]


blocks = re.findall(r"```python\n(.*?)```", open(doc).read(), re.S)
check(len(blocks) >= 4, "docs/python.md has %d Python snippets" % len(blocks))
ns = {}
for k, code in enumerate(blocks):
    try:
        exec(compile(code, "docs/python.md snippet %d" % (k + 1), "exec"), ns)
        check(True, "snippet %d runs" % (k + 1))
    except Exception as e:  # report and go on: the checks below then say what is missing
        check(False, "snippet %d runs: %s: %s" % (k + 1, type(e).__name__, e))

db = sqlite3.connect("demo.db")
one = lambda sql, *a: db.execute(sql, a).fetchone()[0]
df = ns.get("df")
check(df is not None and len(df) == one("SELECT count(*) FROM results"),
      "pandas: one row per result in the database")
defaults = json.load(open(schema))["properties"]["numerics"]["properties"]
check(df is not None and set(df.gravity_every) == {defaults["gravity_every"]["default"]},
      "pandas: gravity_every, left to the default, reads as the schema's default")
grid = ns.get("grid")
check(grid is not None and grid.shape == (one("SELECT count(DISTINCT q) FROM outcomes"),
                                          one("SELECT count(DISTINCT v_inf) FROM outcomes")),
      "the map's grid is q x V_inf")
for png in ("map.png", "series.png"):
    try:
        head = open(png, "rb").read(8)
    except OSError:
        head = b""
    check(head == b"\x89PNG\r\n\x1a\n", "%s is a PNG file" % png)
job = ns.get("job")
npart, nlost = db.execute("SELECT n_particles, n_lost FROM results WHERE job_id = ?",
                          (job,)).fetchone() if job else (None, None)
check(ns.get("head") is not None and int(ns["head"]["N"]) == npart == len(ns["x"]),
      "h5py: the final snapshot's N = the result's n_particles")
check(ns.get("lr") is not None and int(ns["lr"].sum()) == npart - nlost,
      "h5py: ClumpIDs 0 counts the LR's particles, n_particles - n_lost")
check(isinstance(ns.get("resolved"), dict) and
      ns["resolved"]["numerics"]["gravity_every"] == defaults["gravity_every"]["default"],
      "h5py: /Parameters resolved is text JSON with the defaults filled in")
n_lr = ns.get("n_lr")
check(n_lr is not None and n_lr.dtype.kind == "i" and int(n_lr[-1]) > 0,
      "h5py: series NumberLR comes as integers")
check(n_lr is not None and len(ns["t"]) == len(n_lr) > 0, "h5py: a time series with rows")
done()
