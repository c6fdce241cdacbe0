#!/usr/bin/python3
"""Turek-Hron FSI1 on a sequence of meshes: runs build/stenofsi on cases/turek_hron_fsi1.opts
with -mesh_size_factor f for each f, and prints a Markdown table (mesh, DOFs, ux, uy, drag,
lift at the flag tip A, relative errors against Turek & Hron 2006, Newton iterations, wall
time).  usage: tools/turek_hron.py [factor ...]   (default 1 0.5 0.25)"""
import json
import os
import subprocess
import sys
import time

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
exe = os.path.join(root, 'build', 'stenofsi')
case = os.path.join(root, 'cases', 'turek_hron_fsi1.opts')
ref = {'ux': 2.2700e-5, 'uy': 8.209e-4, 'drag': 14.295, 'lift': 0.7638}
factors = [float(f) for f in sys.argv[1:]] or [1.0, 0.5, 0.25]
rows = []
for f in factors:
    out = os.path.join(root, 'out', 'turek_hron_fsi1_f%g' % f)
    t0 = time.time()
    r = subprocess.run([exe, case, '-mesh', os.path.join(root, 'meshes', 'turek_hron.geo'), '-mesh_size_factor', str(f), '-output_dir', out, '-quiet'], capture_output=True, text=True)
    wall = time.time() - t0
    if r.returncode != 0:
        print('mesh factor %g failed: %s' % (f, r.stderr.strip()[-300:]))
        sys.exit(1)
    s = json.load(open(os.path.join(out, 'summary.json')))
    F = s['forces']
    val = {'ux': s['probes']['A']['ux'], 'uy': s['probes']['A']['uy'],
           'drag': sum(F[b]['fx'] for b in F), 'lift': sum(F[b]['fy'] for b in F)}
    rows.append((f, s['cells'], s['dofs'], val, s['newton']['total'], s['wall_time_s']['total'], wall))
print('| mesh factor | cells | DOFs | ux(A) [m] | uy(A) [m] | drag [N/m] | lift [N/m] | Newton | solve [s] | run [s] |')
print('|---|---|---|---|---|---|---|---|---|---|')
for f, cells, dofs, v, nn, t, wall in rows:
    err = {k: (v[k] - ref[k]) / ref[k] * 100 for k in ref}
    print('| %g | %d | %d | %.4e (%+.2f%%) | %.4e (%+.2f%%) | %.4f (%+.3f%%) | %.4f (%+.2f%%) | %d | %.1f | %.1f |' % (
        f, cells, dofs, v['ux'], err['ux'], v['uy'], err['uy'], v['drag'], err['drag'], v['lift'], err['lift'], nn, t, wall))
print('| reference | | | %.4e | %.4e | %.3f | %.4f | | | |' % (ref['ux'], ref['uy'], ref['drag'], ref['lift']))
