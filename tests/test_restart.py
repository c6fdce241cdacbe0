#!/usr/bin/python3
"""Robust runs: a run killed with SIGKILL part-way and restarted with -restart latest ends
with the results of a run that was never stopped, and its series.csv and PVD index hold each
step once; a step whose Newton solve fails is rejected, retried with a cut step and the run
recovers.
usage: test_restart.py STENOFSI SOURCE_DIR WORK_DIR"""
import csv
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time

from checks import check, finish

exe, src, work = sys.argv[1], sys.argv[2], sys.argv[3]
cases = os.path.join(src, 'cases')
def rows_of(out, name='series.csv'):
    return list(csv.reader(open(os.path.join(out, name))))


def pvd_entries(out, name):
    text = open(os.path.join(out, name)).read()
    return re.findall(r'timestep="([^"]+)" part="0" file="([^"]+)"', text)


def run_killed_and_restarted(label, opts, kill_after_rows):
    """The reference run, and the same run killed after kill_after_rows rows of series.csv
    (and at least one checkpoint) then restarted from its latest checkpoint."""
    ref, out = os.path.join(work, 'restart_%s_ref' % label), os.path.join(work, 'restart_%s' % label)
    for d in (ref, out):
        shutil.rmtree(d, ignore_errors=True)
    base = [exe, os.path.join(cases, 'paper.opts'), '-quiet'] + opts
    r = subprocess.run(base + ['-output_dir', ref], capture_output=True, text=True)
    check('%s: the uninterrupted run completes' % label, r.returncode == 0, r.stderr.strip()[-200:])
    p = subprocess.Popen(base + ['-output_dir', out], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    series, chk = os.path.join(out, 'series.csv'), os.path.join(out, 'checkpoints')
    killed = False
    while p.poll() is None:
        n = sum(1 for _ in open(series)) if os.path.exists(series) else 0
        if n >= kill_after_rows and os.path.isdir(chk) and any(f.endswith('.chk') for f in os.listdir(chk)):
            p.send_signal(signal.SIGKILL)
            p.wait()
            killed = True
            break
        time.sleep(0.01)
    rows_at_kill = sum(1 for _ in open(series))
    total = len(rows_of(ref))
    check('%s: killed part-way (after %d of %d rows)' % (label, rows_at_kill, total), killed and rows_at_kill < total)
    r = subprocess.run(base + ['-output_dir', out, '-restart', 'latest'], capture_output=True, text=True)
    m = re.search(r'restart from \S+: step (\d+)', r.stdout + r.stderr)
    check('%s: the restart completes' % label, r.returncode == 0 and m is not None, m.group(0) if m else (r.stdout + r.stderr).strip()[-300:])
    return ref, out, int(m.group(1)) if m else -1


def compare_series(label, ref, out, name, rel_tol):
    """Every row once (the step column 0, 1, 2, ...) and the values equal (bitwise when
    rel_tol is 0, else relative to each column's largest magnitude); wall-clock and solver
    columns are not results."""
    a, b = rows_of(ref, name), rows_of(out, name)
    check('%s: %s has the same rows (%d) as the uninterrupted run' % (label, name, len(a)), len(a) == len(b) and a[0] == b[0], '%d vs %d' % (len(a), len(b)))
    steps = [int(x[0]) for x in b[1:]]
    first = steps[0] if steps else 0
    check('%s: %s holds each step exactly once' % (label, name), steps == list(range(first, first + len(steps))))
    header = a[0]
    solver = {'step_time_s', 'residual', 'newton_iterations', 'factorizations', 'coupling_iterations', 'interface_residual'}
    worst, where, nvalues = 0.0, '', 0
    for j, h in enumerate(header):
        if h in solver:
            continue
        col_a = [float(x[j]) for x in a[1:] if x[j] != '']
        scale = max([abs(v) for v in col_a] + [1e-300])
        for xa, xb in zip(a[1:], b[1:]):
            if xa[j] == xb[j]:
                nvalues += 1
                continue
            d = abs(float(xa[j]) - float(xb[j])) / scale if xa[j] != '' and xb[j] != '' else float('inf')
            nvalues += 1
            if d > worst:
                worst, where = d, '%s at step %s' % (h, xa[0])
    if rel_tol == 0:
        check('%s: %s bitwise equal to the uninterrupted run (%d values)' % (label, name, nvalues), worst == 0, where)
    else:
        check('%s: %s equal to the uninterrupted run within %.0e (relative to each column)' % (label, name, rel_tol), worst <= rel_tol, '%.2e %s' % (worst, where))
    return worst


def compare_pvd(label, ref, out, name, bitwise):
    ea, eb = pvd_entries(ref, name), pvd_entries(out, name)
    times = [float(t) for t, _ in eb]
    check('%s: %s lists the same %d snapshots, each time once' % (label, name, len(ea)), ea == eb and times == sorted(set(times)))
    if bitwise:
        same = all(open(os.path.join(ref, f), 'rb').read() == open(os.path.join(out, f), 'rb').read() for _, f in ea)
        check('%s: the %s snapshots are bitwise equal' % (label, name), same)


# 1. monolithic, the history viscosity law, the zone detected at 0.1 s and the rupture solve:
#    everything the step depends on is in the checkpoint, so the restart is bitwise
opts = ['-mesh_size_factor', '2', '-t_final', '0.4', '-checkpoint_every', '5', '-output_every', '4', '-zone_t0', '0.1']
ref, out, step = run_killed_and_restarted('monolithic', opts, 22)
check('monolithic: restarted after the zone detection (step %d > 10)' % step, step > 10)
compare_series('monolithic', ref, out, 'series.csv', 0)
compare_series('monolithic', ref, out, 'rupture.csv', 0)
compare_pvd('monolithic', ref, out, 'fields.pvd', True)
compare_pvd('monolithic', ref, out, 'rupture.pvd', True)
sa, sb = json.load(open(os.path.join(ref, 'summary.json'))), json.load(open(os.path.join(out, 'summary.json')))
for key in ('steps', 'newton', 'probes', 'forces', 'zone', 'rupture', 'displacement', 'max_speed'):
    check('monolithic: summary.json "%s" equal' % key, sa.get(key) == sb.get(key))
for d in (ref, out):
    shutil.rmtree(d, ignore_errors=True)

# 2. partitioned: its wall and mesh blocks start a step from the LU factors of earlier steps
#    (nearly linear blocks), which a checkpoint does not hold, so the restarted run's Newton
#    iterates differ; both converge to the Newton tolerance (1e-8 relative), hence 1e-6.
opts = ['-mesh_size_factor', '2', '-t_final', '0.3', '-checkpoint_every', '5', '-output_every', '0', '-scheme', 'partitioned', '-fluid_viscosity_model', 'carreau']
ref, out, step = run_killed_and_restarted('partitioned', opts, 12)
compare_series('partitioned', ref, out, 'series.csv', 1e-6)
compare_pvd('partitioned', ref, out, 'fields.pvd', False)
for d in (ref, out):
    shutil.rmtree(d, ignore_errors=True)

# 3. step rejection and recovery: the rigid paper case with dt = 0.05 s and a Newton budget
#    of 4 iterations fails at the first step and wherever the inflow changes fast; each
#    failed step is cut in half and retried, and the step grows back after two successes.
#    With exact Newton, whose budget -newton_max_it is (a kept factorization's solve that
#    fails is retried exact, a second budget).
out = os.path.join(work, 'restart_recovery')
shutil.rmtree(out, ignore_errors=True)
r = subprocess.run([exe, os.path.join(cases, 'paper_rigid.opts'), '-mesh_size_factor', '3', '-dt', '0.05', '-t_final', '0.5', '-newton_max_it', '4', '-newton_max_setup_calls', '1', '-output_every', '0', '-output_dir', out, '-quiet'], capture_output=True, text=True)
s = json.load(open(os.path.join(out, 'summary.json'))) if os.path.exists(os.path.join(out, 'summary.json')) else {}
check('recovery: the run completes with status ok', r.returncode == 0 and s.get('status') == 'ok', '' if r.returncode == 0 else r.stderr.strip()[-200:])
rows = list(csv.DictReader(open(os.path.join(out, 'series.csv'))))
acc = [x for x in rows if x['accepted'] == '1']
rej = [x for x in rows if x['accepted'] == '0']
check('recovery: steps were rejected, each a row of series.csv (%d)' % len(rej), len(rej) > 0 and s.get('rejected_steps') == len(rej))
check('recovery: each rejection is reported on stderr', r.stderr.count('rejected') == len(rej))
ok_retry = True
for i, x in enumerate(rows):
    if x['accepted'] != '0':
        continue
    nxt = rows[i + 1]
    t_old = float(x['t']) - float(x['dt'])
    ok_retry &= abs(float(nxt['dt']) - 0.5 * float(x['dt'])) < 1e-12 and abs(float(nxt['t']) - float(nxt['dt']) - t_old) < 1e-12
check('recovery: every rejected step is retried from the same time with half the step', ok_retry)
check('recovery: the accepted steps are numbered once each and reach t_final', [int(x['step']) for x in acc] == list(range(len(acc))) and abs(float(acc[-1]['t']) - 0.5) < 1e-12)
first_rej = min(i for i, x in enumerate(rows) if x['accepted'] == '0') if rej else len(rows)
check('recovery: the step grows back to -dt after a cut', any(abs(float(x['dt']) - 0.05) < 1e-12 for x in rows[first_rej + 1:] if x['accepted'] == '1'))
check('recovery: every accepted solve within the Newton budget', all(int(x['newton_iterations']) <= 4 for x in acc[1:]))
check('recovery: no empty or non-finite value in the accepted rows', all(v not in ('', 'nan', 'inf') for x in acc[1:] for k, v in x.items() if k not in ('coupling_iterations',)))
shutil.rmtree(out, ignore_errors=True)
finish()
