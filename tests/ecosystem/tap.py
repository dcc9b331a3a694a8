# TAP for the Python checks of the ecosystem suite (tests/common/check.h's in Python):
# check(ok, what) prints "ok N - what" or "not ok N - what"; done() the plan and the exit.
import sys

_count = 0
_failures = 0


def check(ok, what):
    global _count, _failures
    _count += 1
    _failures += 0 if ok else 1
    print(("ok" if ok else "not ok") + " %d - %s" % (_count, what))
    return ok


def done():
    print("1..%d" % _count)
    sys.exit(1 if _failures else 0)
