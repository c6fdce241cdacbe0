#!/usr/bin/python3
"""Monolithic against partitioned (the paper's scheme).

1. Agreement on the paper case with the (implicit) Carreau law (paper wall; coarse mesh,
   t in [0, 0.1] s).  Both schemes are first order in time and differ by their splitting:
   the partitioned fluid step lags the viscosity and the convecting velocity by one step and
   sees the previous domain.  The
   difference of the two is therefore O(dt): it must be below 10% at dt = 0.01 s for the
   speeds at A and C, the peak wall displacement, the interface force and sigma_max at A
   (the viscosity falls from 0.056 to 0.01 Pa s in these 0.1 s: |d ln mu / dt| ~ 17/s,
   times dt = 0.17, bounds the lag's effect on viscous quantities), and it must shrink like
   dt: the ratio of the differences at dt/2 and dt between 0.3 and 0.65.
2. A soft wall (cases/paper_soft_wall.opts, C0, C1, C2 x 1e-4) at dt = 0.01 s: the explicit
   partitioned scheme diverges (added mass); its failure is detected and reported (nonzero
   exit, status "failed" with the step in summary.json, no NaN in series.csv), while the
   monolithic scheme completes the same case.
usage: test_schemes.py STENOFSI SOURCE_DIR WORK_DIR"""
import csv
import json
import os
import shutil
import subprocess
import sys

from checks import check, finish

exe, src, work = sys.argv[1], sys.argv[2], sys.argv[3]
def run(case, name, opts):
    out = os.path.join(work, 'schemes_' + name)
    shutil.rmtree(out, ignore_errors=True)
    r = subprocess.run([exe, os.path.join(src, 'cases', case), '-output_dir', out, '-quiet', '-output_every', '0', '-mesh_size_factor', '2'] + opts, capture_output=True, text=True)
    s = json.load(open(os.path.join(out, 'summary.json'))) if os.path.exists(os.path.join(out, 'summary.json')) else None
    rows = list(csv.DictReader(open(os.path.join(out, 'series.csv')))) if os.path.exists(os.path.join(out, 'series.csv')) else []
    text = open(os.path.join(out, 'series.csv')).read() if rows else ''
    shutil.rmtree(out, ignore_errors=True)
    return r.returncode, r.stderr, s, rows, text


qois = ['A_speed', 'C_speed', 'max_displacement', 'interface_fx', 'A_max_shear_stress']
diff = {}
for dt in ('0.01', '0.005'):
    res = {}
    for scheme in ('monolithic', 'partitioned'):
        rc, err, s, rows, _ = run('paper.opts', '%s_%s' % (scheme, dt), ['-scheme', scheme, '-t_final', '0.1', '-dt', dt, '-fluid_viscosity_model', 'carreau'])
        check('paper case, %s, dt = %s: completes' % (scheme, dt), rc == 0 and s and s['status'] == 'ok', err.strip()[-200:])
        res[scheme] = rows[-1] if rows else None
    if res['monolithic'] and res['partitioned']:
        diff[dt] = {q: abs(float(res['partitioned'][q]) - float(res['monolithic'][q])) / abs(float(res['monolithic'][q])) for q in qois}
if len(diff) == 2:
    for q in qois:
        d1, d2 = diff['0.01'][q], diff['0.005'][q]
        check('%s: |partitioned - monolithic| / |monolithic| at dt = 0.01 s <= 0.1' % q, d1 <= 0.1, '%.3e' % d1)
        check('%s: the difference shrinks like dt (ratio at dt/2 in [0.3, 0.65])' % q, 0.3 <= d2 / d1 <= 0.65, '%.3f' % (d2 / d1))

rc, err, s, rows, text = run('paper_soft_wall.opts', 'soft_explicit', ['-scheme', 'partitioned', '-coupling', 'explicit', '-t_final', '0.3', '-dt_min', '0.01'])
check('soft wall, explicit partitioned: nonzero exit', rc != 0, 'exit %d' % rc)
check('soft wall, explicit partitioned: status failed in summary.json', s is not None and s['status'] == 'failed')
check('soft wall, explicit partitioned: the failed step and time are reported', s is not None and s.get('failed_step', 0) > 0 and 'step' in s.get('reason', ''), (s or {}).get('reason', ''))
check('soft wall, explicit partitioned: one clear error line', err.count('stenofsi: step') == 1, err.strip()[-200:])
check('soft wall, explicit partitioned: no NaN or Inf written', text != '' and 'nan' not in text.lower() and 'inf' not in text.lower())
rc, err, s, rows, _ = run('paper_soft_wall.opts', 'soft_monolithic', ['-scheme', 'monolithic', '-t_final', '0.3'])
check('soft wall, monolithic: completes the same case', rc == 0 and s is not None and s['status'] == 'ok' and s['steps'] == 30, err.strip()[-200:])
finish()
