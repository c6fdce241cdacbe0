#!/usr/bin/python3
"""Turek-Hron FSI1 (cases/turek_hron_fsi1.opts, steady, monolithic) on the coarse mesh:
the flag-tip displacement and the drag and lift on cylinder plus flag against Turek & Hron
(2006): uy and drag within 1%, lift within 5% (the issue's targets), ux within 2%.
usage: test_turek_hron.py STENOFSI SOURCE_DIR WORK_DIR"""
import json
import os
import shutil
import subprocess
import sys

from checks import check, finish

exe, src, work = sys.argv[1], sys.argv[2], sys.argv[3]
out = os.path.join(work, 'turek_hron_test')
shutil.rmtree(out, ignore_errors=True)
r = subprocess.run([exe, os.path.join(src, 'cases', 'turek_hron_fsi1.opts'), '-mesh', os.path.join(src, 'meshes', 'turek_hron.geo'), '-output_dir', out, '-quiet'], capture_output=True, text=True)
if r.returncode != 0:
    print('FAIL stenofsi exited with %d: %s' % (r.returncode, r.stderr.strip()[-300:]))
    sys.exit(1)
s = json.load(open(os.path.join(out, 'summary.json')))
F = s['forces']
val = {'ux': s['probes']['A']['ux'], 'uy': s['probes']['A']['uy'], 'drag': sum(F[b]['fx'] for b in F), 'lift': sum(F[b]['fy'] for b in F)}
ref = {'ux': 2.2700e-5, 'uy': 8.209e-4, 'drag': 14.295, 'lift': 0.7638}
tol = {'ux': 0.02, 'uy': 0.01, 'drag': 0.01, 'lift': 0.05}
for k in ('ux', 'uy', 'drag', 'lift'):
    err = abs(val[k] - ref[k]) / ref[k]
    check('FSI1 %-4s = %.5e (reference %.5e): relative error %.2e <= %.0e' % (k, val[k], ref[k], err, tol[k]), err <= tol[k])
check('steady Newton iterations %d <= 8' % s['newton']['max'], s['newton']['max'] <= 8)
shutil.rmtree(out, ignore_errors=True)
finish()
