"""The checks of the Python tests: one line per check ('ok' or 'FAIL', the label, a detail),
and the exit status of the test (1 if any check failed)."""
import sys

failures = 0


def check(label, ok, detail=''):
    """Print one check's line; count it if it failed.  Returns ok."""
    global failures
    print('%-4s %s %s' % ('ok' if ok else 'FAIL', label, detail))
    if not ok:
        failures += 1
    return ok


def finish():
    """Exit with the test's status."""
    sys.exit(1 if failures else 0)
