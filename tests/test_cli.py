#!/usr/bin/python3
"""Command-line behaviour of stenofsi: bad input gives a one-line error naming the problem
and a nonzero exit, and writes nothing; -help lists the options with their units.
usage: test_cli.py STENOFSI SOURCE_DIR WORK_DIR"""
import os
import shutil
import subprocess
import sys

exe, src, work = sys.argv[1], sys.argv[2], sys.argv[3]
cases = os.path.join(src, 'cases')
failures = 0


def check(label, ok, detail=''):
    global failures
    print('%-4s %s %s' % ('ok' if ok else 'FAIL', label, detail))
    if not ok:
        failures += 1


def bad_input(label, args, expect):
    out = os.path.join(work, 'cli_bad_input')
    shutil.rmtree(out, ignore_errors=True)
    r = subprocess.run([exe] + args + ['-output_dir', out], capture_output=True, text=True)
    lines = [l for l in r.stderr.splitlines() if l.startswith('stenofsi: error:')]
    msg = lines[0] if lines else r.stderr.strip()[-200:]
    check('%s: nonzero exit' % label, r.returncode != 0)
    check('%s: one error line naming the problem' % label, len(lines) == 1 and expect in msg, '[%s]' % msg)
    check('%s: no output written' % label, not os.path.exists(out))


bad_input('misspelled option', [os.path.join(cases, 'paper_rigid.opts'), '-fluid_rhoo', '1000'], '-fluid_rhoo')
bad_input('missing case file', [os.path.join(cases, 'no_such_case.opts')], 'no_such_case.opts')
bad_input('missing mesh file', ['-mesh', '/nonexistent/mesh.msh'], '/nonexistent/mesh.msh')
bad_input('negative time step', [os.path.join(cases, 'paper_rigid.opts'), '-dt', '-0.01'], '-dt')
bad_input('non-positive density', [os.path.join(cases, 'paper_rigid.opts'), '-fluid_rho', '0'], '-fluid_rho')
bad_input('probe outside the domain', [os.path.join(cases, 'paper_rigid.opts'), '-probes', 'Z:0.5:0.5'], 'probe Z')

r = subprocess.run([exe, os.path.join(cases, 'paper.opts'), '-help'], capture_output=True, text=True)
text = r.stdout + r.stderr
check('-help exits with status 0', r.returncode == 0)
for opt, unit in [('-fluid_rho', '[kg/m^3]'), ('-carreau_lambda', '[s]'), ('-inlet_peak', '[m/s]'), ('-dt', '[s]'), ('-solid_C1', '[Pa]')]:
    line = next((l for l in text.splitlines() if l.strip().startswith(opt + ' ')), '')
    check('-help lists %s with its unit %s' % (opt, unit), unit in line, line.strip()[:100])
sys.exit(1 if failures else 0)
