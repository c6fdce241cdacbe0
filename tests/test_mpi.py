#!/usr/bin/python3
"""The same run on 1 and 2 MPI ranks (METIS node partition, MPIAIJ, parallel MUMPS) gives
the same series: Newton iterations equal, probe values and forces to 1e-8 relative.  With
the block solver also the same number of FGMRES iterations in all (-newton_ksp_monitor's
lines numbered 1 and up; at least one): its blocks are solved exactly on either (on 2 ranks
its SPD mesh block one component a rank), so a block solved otherwise on 2 ranks shows as more
iterations (on 2 ranks the mesh block is solved one component a rank, component_pc.h; with
its whole-block options, -newton_fieldsplit_mesh_redundant_*, every rank solves it whole,
with the same iterations); and on 2 ranks the mesh block's own factorization options, which
its solve by component would not read, are a one-line error before anything is written.
usage: test_mpi.py STENOFSI CASE_DIR WORK_DIR [case.opts] [extra options...]"""
import csv
import os
import re
import shutil
import subprocess
import sys

exe, case_dir, work = sys.argv[1], sys.argv[2], sys.argv[3]
case = sys.argv[4] if len(sys.argv) > 4 else 'paper_rigid.opts'
extra = sys.argv[5:] if len(sys.argv) > 5 else ['-t_final', '0.03']
mpiexec = shutil.which('mpiexec')
if not mpiexec:
    print('skip: no mpiexec')
    sys.exit(77)
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT='1', OMPI_ALLOW_RUN_AS_ROOT_CONFIRM='1', OMPI_MCA_rmaps_base_oversubscribe='1')
series, krylov = {}, {}
for n in (1, 2):
    out = os.path.join(work, 'mpi_%s_%d' % (case.split('.')[0], n))
    shutil.rmtree(out, ignore_errors=True)
    cmd = [mpiexec, '-n', str(n), exe, os.path.join(case_dir, case), '-output_dir', out, '-output_every', '0', '-quiet', '-newton_ksp_monitor'] + extra
    r = subprocess.run(cmd, capture_output=True, text=True, env=env)
    if r.returncode != 0:
        print('FAIL %d ranks: exit %d: %s' % (n, r.returncode, r.stderr.strip()[-400:]))
        sys.exit(1)
    series[n] = list(csv.DictReader(open(os.path.join(out, 'series.csv'))))
    krylov[n] = len(re.findall(r'^\s*[1-9][0-9]* KSP Residual norm', r.stdout, re.M))
    shutil.rmtree(out, ignore_errors=True)
failures = 0
worst = 0.0
for a, b in zip(series[1], series[2]):
    if a['newton_iterations'] != b['newton_iterations']:
        failures += 1
        print('FAIL step %s: Newton iterations %s (1 rank) vs %s (2 ranks)' % (a['step'], a['newton_iterations'], b['newton_iterations']))
    for k in a:
        if k.endswith(('_speed', '_pressure', '_viscosity', '_max_shear_stress', '_fx', '_fy', '_ux', '_uy', 'flux', 'max_speed', 'max_displacement')) and a[k]:
            x, y = float(a[k]), float(b[k])
            scale = max(abs(x), 1e-30)
            worst = max(worst, abs(x - y) / scale if abs(x) > 1e-12 else abs(x - y))
block = any(l.split('#')[0].split()[:2] == ['-newton_linear_solver', 'block'] for l in open(os.path.join(case_dir, case)))
if block:
    good = krylov[1] == krylov[2] and krylov[1] > 0
    failures += 0 if good else 1
    print('%-4s FGMRES iterations: %d on 1 rank, %d on 2' % ('ok' if good else 'FAIL', krylov[1], krylov[2]))
    out = os.path.join(work, 'mpi_%s_redundant' % case.split('.')[0])
    shutil.rmtree(out, ignore_errors=True)
    r = subprocess.run([mpiexec, '-n', '2', exe, os.path.join(case_dir, case), '-output_dir', out, '-output_every', '0', '-quiet', '-newton_ksp_monitor', '-newton_fieldsplit_mesh_redundant_pc_factor_mat_ordering_type', 'nd'] + extra, capture_output=True, text=True, env=env)
    its = len(re.findall(r'^\s*[1-9][0-9]* KSP Residual norm', r.stdout, re.M))
    good = r.returncode == 0 and its == krylov[1]
    failures += 0 if good else 1
    print('%-4s 2 ranks, the mesh block whole on every rank (-newton_fieldsplit_mesh_redundant_*): exit %d, FGMRES iterations %d (1 rank %d)' % ('ok' if good else 'FAIL', r.returncode, its, krylov[1]))
    shutil.rmtree(out, ignore_errors=True)
    out = os.path.join(work, 'mpi_%s_bad_option' % case.split('.')[0])
    shutil.rmtree(out, ignore_errors=True)
    r = subprocess.run([mpiexec, '-n', '2', exe, os.path.join(case_dir, case), '-output_dir', out, '-quiet', '-newton_fieldsplit_mesh_pc_factor_mat_ordering_type', 'nd'] + extra, capture_output=True, text=True, env=env)
    lines = [l for l in r.stderr.splitlines() if l.startswith('stenofsi: error:')]
    good = r.returncode != 0 and len(lines) == 1 and 'component_pc_factor_mat_ordering_type' in lines[0] and not os.path.exists(out)
    failures += 0 if good else 1
    print('%-4s 2 ranks, -newton_fieldsplit_mesh_pc_factor_mat_ordering_type: exit %d, nothing written, one error line: %s' % ('ok' if good else 'FAIL', r.returncode, lines[0] if lines else r.stderr.strip()[-200:]))
ok = worst <= 1e-8 and len(series[1]) == len(series[2])
print('%-4s %d steps: largest relative difference between 1 and 2 ranks %.3e <= 1e-8' % ('ok' if ok else 'FAIL', len(series[1]) - 1, worst))
sys.exit(0 if ok and not failures else 1)
