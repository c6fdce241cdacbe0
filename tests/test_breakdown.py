#!/usr/bin/python3
"""The modified Carreau law is not defined once mu_inf,k = mu_inf - t c mu_hat^e reaches 0
(near t = 6.1-6.8 s for the paper's values).  A run past that time must stop there with a
clear message naming the time, status "failed" in summary.json, a nonzero exit, and every
output of the steps before it kept (series.csv rows, the PVD index and its files).
Coarse: the rigid-wall lumen on a coarse mesh with dt = 0.1 s.
usage: test_breakdown.py STENOFSI SOURCE_DIR WORK_DIR"""
import csv
import json
import os
import re
import shutil
import subprocess
import sys

exe, src, work = sys.argv[1], sys.argv[2], sys.argv[3]
out = os.path.join(work, 'breakdown_test')
shutil.rmtree(out, ignore_errors=True)
r = subprocess.run([exe, os.path.join(src, 'cases', 'paper_rigid.opts'), '-fluid_viscosity_model', 'modified_carreau', '-dt', '0.1', '-t_final', '8', '-mesh_size_factor', '3', '-output_every', '10', '-zone', 'false', '-output_dir', out, '-quiet'], capture_output=True, text=True)
failures = 0


def check(label, ok, detail=''):
    global failures
    print('%-4s %s %s' % ('ok' if ok else 'FAIL', label, detail))
    if not ok:
        failures += 1


check('nonzero exit', r.returncode != 0, 'exit %d' % r.returncode)
msg = [l for l in r.stderr.splitlines() if 'breaks down' in l]
check('one message naming the breakdown', len(msg) == 1, msg[0] if msg else r.stderr.strip()[-200:])
m = re.search(r'breaks down at t = ([0-9.]+) s', msg[0]) if msg else None
t_stop = float(m.group(1)) if m else -1
check('the breakdown time lies in [6.0, 6.9] s', 6.0 <= t_stop <= 6.9, t_stop)
s = json.load(open(os.path.join(out, 'summary.json')))
check('summary status failed, with the reason', s['status'] == 'failed' and 'breaks down' in s.get('reason', ''))
allrows = list(csv.DictReader(open(os.path.join(out, 'series.csv'))))
rows = [x for x in allrows if x['accepted'] == '1']
tried = [x for x in allrows if x['accepted'] == '0']
check('series.csv holds every step before the breakdown, once', len(rows) == s['steps'] + 1 and [int(x['step']) for x in rows] == list(range(s['steps'] + 1)) and abs(float(rows[-1]['t']) - (t_stop - 0.1)) < 1e-9, '%d rows, last t = %s' % (len(rows), rows[-1]['t']))
check('the breakdown is not retried with a smaller step: one rejected attempt, at the breakdown time', len(tried) == 1 and abs(float(tried[0]['t']) - t_stop) < 1e-9, '%d attempts' % len(tried))
pvd = open(os.path.join(out, 'fields.pvd')).read()
files = re.findall(r'file="([^"]+)"', pvd)
check('the PVD index lists existing snapshots', len(files) >= 2 and all(os.path.exists(os.path.join(out, f)) for f in files), '%d snapshots' % len(files))
check('no NaN in the outputs', 'nan' not in open(os.path.join(out, 'series.csv')).read().lower())
shutil.rmtree(out, ignore_errors=True)
sys.exit(1 if failures else 0)
