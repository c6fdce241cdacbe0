#!/usr/bin/python3
"""MUMPS settings beyond its defaults (include/stenofsi/ordering.h, -newton_out_of_core):

1. -newton_pc_factor_mat_ordering_type metisnd_mumps (METIS nested dissection as MUMPS's
   user ordering) on the steady Turek-Hron FSI1 (cases/turek_hron_fsi1.opts, the coarse mesh,
   23 102 unknowns) with the one-LU solve: MUMPS reports the user ordering used (INFOG(7) =
   1) and factors within 1.3x the entries of its own ordering (PORD here; METIS's measured:
   1.11x).  The permutation's convention is what this checks: PETSc passes the ordering's IS
   to MUMPS as PERM_IN unchanged, and METIS's perm (new -> old) in place of its iperm
   (old -> new) is a different ordering, whose fill is far larger (measured by giving MUMPS
   the inverse on purpose: 9.8x).  The solution is the same: every result within
   1e-6 of its size (Newton stops at a scaled residual of 1e-8 of its start).
2. -newton_out_of_core with the case's block solver: MUMPS runs out of core (ICNTL(22) = 1 in
   its report), allocates less than half the memory it estimates for in-core (INFOG(18)
   against INFOG(16)), and the results are those of the in-core run to 1e-12 (the same
   factorization, kept elsewhere).
3. The block solver's mesh block (the harmonic extension on the mesh's free unknowns, its
   constrained ones moved to the flow-and-wall block) is symmetric positive definite with a
   linear extension (-ale_stiffening uniform): it is factored by Cholesky (PETSc's own on one
   rank, ordered by METIS's nested dissection in PETSc's convention, metisnd_petsc: less fill
   than PETSc's own nested dissection, measured 2.88 against 3.30), checked symmetric at its
   first factorization.  On the paper case (coarse mesh, 10
   steps, the wall with the flow: -block_wall joint) the results are those of MUMPS's LU of the same block to 1e-9 of each series'
   scale, with the same Newton iterations and FGMRES iterations (one a Newton step: the
   Gauss-Seidel sweep is as good as before).
usage: test_mumps_settings.py STENOFSI SOURCE_DIR WORK_DIR"""
import csv
import json
import os
import re
import shutil
import subprocess
import sys

from checks import check, finish

exe, src, work = sys.argv[1], sys.argv[2], sys.argv[3]


def run(name, opts):
    out = os.path.join(work, 'mumps_' + name)
    shutil.rmtree(out, ignore_errors=True)
    r = subprocess.run([exe, os.path.join(src, 'cases', 'turek_hron_fsi1.opts'), '-mesh', os.path.join(src, 'meshes', 'turek_hron.geo'), '-quiet', '-output_every', '0', '-output_dir', out] + opts, capture_output=True, text=True)
    check('%s: completes' % name, r.returncode == 0, r.stderr.strip()[-300:])
    s = json.load(open(os.path.join(out, 'summary.json')))
    shutil.rmtree(out, ignore_errors=True)
    F = s['forces']
    val = {'ux': s['probes']['A']['ux'], 'uy': s['probes']['A']['uy'], 'drag': sum(F[b]['fx'] for b in F), 'lift': sum(F[b]['fy'] for b in F)}
    return val, r.stdout


def info(text, key):
    """the first value MUMPS's report (-ksp_view ::ascii_info) gives for key, e.g. INFOG(20)"""
    m = re.search(r'\b' + re.escape(key) + r' \([^\n]*\):\s*(-?[0-9.e+]+)', text)
    return float(m.group(1)) if m else None


def same(a, b):
    return max(abs(a[k] - b[k]) / abs(b[k]) for k in b)


DIRECT = ['-newton_linear_solver', 'direct', '-newton_ksp_view', '::ascii_info']
own, own_log = run('own', DIRECT)
metis, metis_log = run('metis', DIRECT + ['-newton_pc_factor_mat_ordering_type', 'metisnd_mumps'])
n_own, n_metis = info(own_log, 'INFOG(20)'), info(metis_log, 'INFOG(20)')
check('MUMPS\'s own ordering reported (INFOG(7) = %s) with %s factor entries' % (info(own_log, 'INFOG(7)'), n_own), n_own is not None and info(own_log, 'INFOG(7)') != 1)
check('metisnd_mumps reaches MUMPS as its user ordering (INFOG(7) = %s)' % info(metis_log, 'INFOG(7)'), info(metis_log, 'INFOG(7)') == 1)
check('metisnd_mumps: %s factor entries, %.2fx MUMPS\'s own ordering (<= 1.3x)' % (n_metis, (n_metis or 0) / (n_own or 1)), n_own and n_metis and n_metis <= 1.3 * n_own)
d = same(metis, own)
check('metisnd_mumps: the same solution, largest relative difference %.2e <= 1e-6' % d, d <= 1e-6)

BLOCK_VIEW = ['-newton_fieldsplit_flow_wall_ksp_view', '::ascii_info_detail']
incore, _ = run('incore', [])
ooc, ooc_log = run('ooc', ['-newton_out_of_core'] + BLOCK_VIEW)
icntl22 = re.search(r'ICNTL\(22\) \([^\n]*\):\s*(\d+)', ooc_log)
check('-newton_out_of_core: the flow-and-wall LU runs out of core (ICNTL(22) = %s)' % (icntl22.group(1) if icntl22 else '?'), icntl22 is not None and icntl22.group(1) == '1')
est, alloc = info(ooc_log, 'INFOG(16)'), info(ooc_log, 'INFOG(18)')
check('-newton_out_of_core: MUMPS allocates %s MB against %s MB estimated in core (< half)' % (alloc, est), est and alloc is not None and alloc < 0.5 * est)
d = same(ooc, incore)
check('-newton_out_of_core: the in-core results, largest relative difference %.2e <= 1e-12' % d, d <= 1e-12)


def paper(name, opts):
    out = os.path.join(work, 'mumps_paper_' + name)
    shutil.rmtree(out, ignore_errors=True)
    r = subprocess.run([exe, os.path.join(src, 'cases', 'paper.opts'), '-mesh_size_factor', '2', '-t_final', '0.1', '-output_every', '0', '-quiet', '-output_dir', out,
                        '-block_wall', 'joint', '-newton_fieldsplit_mesh_ksp_view', '::ascii_info', '-log_view'] + opts, capture_output=True, text=True)
    check('paper, mesh block %s: completes' % name, r.returncode == 0, r.stderr.strip()[-300:])
    s = json.load(open(os.path.join(out, 'summary.json')))
    rows = list(csv.DictReader(open(os.path.join(out, 'series.csv'))))
    shutil.rmtree(out, ignore_errors=True)
    # FGMRES iterations in all: the mesh block is solved once per iteration of the sweep
    its = re.search(r'^KSPSolve_FS_1\s+(\d+)', r.stdout, re.M)
    pc_types = re.findall(r'PC Object: \(newton_fieldsplit_mesh_\)[^\n]*\n\s*type: (\w+)', r.stdout)
    fill = re.search(r'factor fill ratio given [0-9.e+-]+, needed ([0-9.e+-]+)', r.stdout)
    return s, rows, int(its.group(1)) if its else -1, pc_types, float(fill.group(1)) if fill else None


chol, chol_rows, chol_its, chol_pc, chol_fill = paper('cholesky', [])
lu, lu_rows, lu_its, lu_pc, _ = paper('lu', ['-newton_fieldsplit_mesh_pc_type', 'lu', '-newton_fieldsplit_mesh_pc_factor_mat_solver_type', 'mumps'])
*_, nd_fill = paper('cholesky_nd', ['-newton_fieldsplit_mesh_pc_factor_mat_ordering_type', 'nd'])
# metisnd_petsc is METIS's ordering in PETSc's convention (perm, new -> old): the inverse in its
# place would be another permutation, with far more fill
check('the Cholesky factor\'s fill with METIS\'s ordering %s <= with PETSc\'s own nested dissection %s' % (chol_fill, nd_fill), chol_fill and nd_fill and chol_fill <= nd_fill)
check('the mesh block is factored by Cholesky by default (%s)' % sorted(set(chol_pc)), chol_pc and set(chol_pc) == {'cholesky'})
check('... and by LU when the options say so (%s)' % sorted(set(lu_pc)), lu_pc and set(lu_pc) == {'lu'})
check('the same Newton iterations (%d, %d) and factorizations (%d, %d)' % (chol['newton']['total'], lu['newton']['total'], chol['factorizations'], lu['factorizations']),
      chol['newton']['total'] == lu['newton']['total'] and chol['factorizations'] == lu['factorizations'])
check('the same FGMRES iterations, one a Newton step (%d, %d)' % (chol_its, lu_its), chol_its == lu_its == chol['newton']['total'])
worst = 0.0
for col in chol_rows[0]:
    if col in ('step', 'accepted', 'step_time_s', 'residual', 'newton_iterations', 'factorizations'):
        continue
    sc = max(abs(float(r[col])) for r in lu_rows) or 1.0
    worst = max(worst, max(abs(float(a[col]) - float(b[col])) for a, b in zip(chol_rows, lu_rows)) / sc)
check('the series of the two equal to %.2e <= 1e-9 of each column\'s scale' % worst, len(chol_rows) == len(lu_rows) and worst <= 1e-9)
finish()
