#!/usr/bin/python3
"""Print the test results of a meson test log as one line, 'N passed, N failed' (last line)."""
import json
import sys

passed = failed = skipped = 0
names = []
with open(sys.argv[1]) as f:
    for line in f:
        line = line.strip()
        if not line:
            continue
        r = json.loads(line)
        res = r.get('result', '')
        if res in ('OK', 'EXPECTEDFAIL'):
            passed += 1
        elif res == 'SKIP':
            skipped += 1
        else:
            failed += 1
            names.append(r.get('name', '?'))
if names:
    print('failed tests: ' + ', '.join(names))
if skipped:
    print('%d skipped' % skipped)
print('%d passed, %d failed' % (passed, failed))
