#!/usr/bin/python3
"""The paper geometry with rigid walls (cases/paper_rigid.opts), t in [0, 0.25] s, run through
the stenofsi executable.  Checks, from series.csv and summary.json:
  - the run completes, with at most 4 Newton iterations per step over the first 5 steps
    (relative tolerance 1e-8) and at most 6 on every step;
  - mass: inflow = outflow at every step (P2/P1 conserves mass: the constant is a pressure
    test function), and the inflow equals the parabola's 2/3 U(t) D;
  - the peak speed at t = 0.25 s (peak inflow) matches the FreeFem++ peer's 0.0868 m/s
    (shared/peers/freefem/RESULTS.md, same geometry, a mesh of similar size: 5% tolerance,
    the difference of two meshes, measured 2.6% here);
  - regression: the speed at probe A at t = 0.05 s, to 1e-5 relative.
usage: test_paper_rigid.py STENOFSI CASE_DIR WORK_DIR"""
import csv
import json
import math
import os
import shutil
import subprocess
import sys

from checks import check, finish

exe, case_dir, work = sys.argv[1], sys.argv[2], sys.argv[3]
out = os.path.join(work, 'paper_rigid_test')
shutil.rmtree(out, ignore_errors=True)
# exact Newton: the iteration counts below measure the Jacobian's exactness (quadratic
# convergence), which a kept factorization would hide
cmd = [exe, os.path.join(case_dir, 'paper_rigid.opts'), '-t_final', '0.25', '-output_dir', out, '-output_every', '0', '-quiet', '-newton_max_setup_calls', '1']
r = subprocess.run(cmd, capture_output=True, text=True)
check('stenofsi exits with status 0', r.returncode == 0, r.stderr.strip()[-300:] if r.returncode else '')
if r.returncode != 0:
    sys.exit(1)
summary = json.load(open(os.path.join(out, 'summary.json')))
rows = list(csv.DictReader(open(os.path.join(out, 'series.csv'))))
check('summary status ok', summary['status'] == 'ok')
check('25 steps', summary['steps'] == 25, summary['steps'])
its = [int(x['newton_iterations']) for x in rows[1:]]
check('Newton iterations <= 4 over the first 5 steps', max(its[:5]) <= 4, its[:5])
check('Newton iterations <= 6 on every step', max(its) <= 6, max(its))
D = 0.006
worst_balance = worst_inflow = 0.0
for x in rows[1:]:
    qin, qout, U = float(x['inlet_flux']), float(x['outlet_flux']), float(x['inlet_U'])
    worst_balance = max(worst_balance, abs(qin + qout) / abs(qin))
    worst_inflow = max(worst_inflow, abs(-qin - 2.0 / 3.0 * U * D) / (2.0 / 3.0 * U * D))
check('inflow = outflow (relative)', worst_balance <= 1e-8, '%.3e' % worst_balance)
check('inflow = 2/3 U(t) D (relative)', worst_inflow <= 1e-10, '%.3e' % worst_inflow)
vmax = float(rows[-1]['max_speed'])
check('peak speed at t = 0.25 s within 5% of the FreeFem++ peer (0.0868 m/s)', abs(vmax - 0.0868) / 0.0868 <= 0.05, '%.5f m/s' % vmax)
a005 = float(rows[5]['A_speed'])
ref = 7.64514047e-03
check('regression: speed at A at t = 0.05 s (1e-5 relative)', abs(a005 - ref) / ref <= 1e-5, '%.8e' % a005)
shutil.rmtree(out, ignore_errors=True)
finish()
