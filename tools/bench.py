#!/usr/bin/python3
"""Speed and memory, side by side in one run on one machine (docs/performance.md).

Runs the cases below one after another, one process each (two for the MPI rows), and prints
Markdown tables: time per step and its split (assembly, factorization, solve), Newton
iterations and LU factorizations per step, peak resident memory of the process, and the
ratios that the speed targets are stated in.  Sections (--only, comma separated):

  paper   the paper case (cases/paper.opts), STEPS steps of 0.01 s: stenofsi monolithic with
          its default Newton (the kept factorization; the case's block linear solver), with
          exact Newton (-newton_max_setup_calls 1 -newton_linear_solver direct), the
          partitioned explicit scheme; the FreeFem++ peer
          of the paper's staggered scheme (shared/peers/freefem, hmesh 5e-4, the same dt)
          when FreeFem++ is installed (apt-get install freefem++ libfreefem++); and the
          default Newton with the one-LU solve (-newton_linear_solver direct) and with the flow
          and the wall in one block (-block_wall joint; the case file separates them)
  fsi1    Turek-Hron FSI1 in time (cases/turek_hron_fsi1_ramp.opts, 30 steps) at about
          32 000 unknowns (-mesh_size_factor 0.85), default (the case's block linear solver) and
          exact Newton, and the default with the one-LU solve; and turtleFSI with its Jacobian
          reused within the step (--recompute 5; its FSI1 of shared/peers/turtlefsi, 31 965
          unknowns, the same dt) and with its full Newton (--recompute 1) when it can run:
          its tree at --turtle-src or $TURTLE_SRC, and Debian's python3-dolfin
          (shared/peers/turtlefsi/RESULTS.md)
  size    cost against size: the paper case (10 steps) and the steady FSI1 at four mesh
          sizes each, time per step (or per solve) and peak memory, with the exponents of a
          least-squares fit t ~ N^a, m ~ N^b (m: the peak memory above the same case's
          smallest run's, the process's fixed part taken out, and also the plain fit); then
          the two largest steady FSI1 runs again with -newton_out_of_core (MUMPS's factors
          on disk) and with -newton_linear_solver direct (the one-LU solve), for memory
  mpi     the paper case at -mesh_size_factor 0.5, 10 steps (--mpi-steps), on 1 and 2 MPI
          ranks, with the case file's block solver and again with -block_wall joint; then
          for each, MUMPS alone (build/mumps_alone) on the blocks MUMPS factors (the flow and
          the wall; joint, the flow with the wall) on 1 and 2 ranks, with the ordering and
          scaling each block's factorization used in the run on that many ranks (INFOG(7)
          and INFOG(33) of its -ksp_view), and the step's speed-up that MUMPS's speed-ups
          allow (the "ceiling"): the one-rank run's MUMPS analyses and factorizations (its
          -log_view) sped up as the best-scaling block's, each block's solves as its own,
          everything else taken as exactly twice as fast.  It bounds the step's only while
          nothing else scales better than twice: the mesh block solved one component a rank
          and cell loops whose halves fit in cache do (docs/performance.md, section 4, MPI)

usage: tools/bench.py [--only paper,fsi1,size,mpi] [--steps 50] [--mpi-steps 10] [--repeat N] [--out DIR] [--freefem DIR] [--turtle DIR] [--turtle-src DIR]"""
import argparse
import csv
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import stenofsi_runs as sr  # noqa: E402

p = argparse.ArgumentParser()
p.add_argument('--only', default='paper,fsi1,size,mpi')
p.add_argument('--steps', type=int, default=50)
p.add_argument('--mpi-steps', type=int, default=10, help='mpi: time steps of each run (what is done once, the analysis and the constant mesh block\'s factorization, weighs less in longer runs)')
p.add_argument('--out', default=None, help='keep the runs here (default: a temporary directory)')
p.add_argument('--repeat', type=int, default=1, help='paper, fsi1 and mpi: run the section\'s rows this many times, round-robin, and report each row\'s median run (this VM\'s speed drifts by 25 %% within minutes: interleaving makes the drift fall on every row alike)')
p.add_argument('--freefem', default=os.path.join(os.path.dirname(sr.ROOT), 'shared', 'peers', 'freefem'))
p.add_argument('--turtle', default=os.path.join(os.path.dirname(sr.ROOT), 'shared', 'peers', 'turtlefsi'), help='the turtleFSI harness (run_turtle.sh)')
p.add_argument('--turtle-src', default=os.environ.get('TURTLE_SRC'), help='turtleFSI\'s source tree (default $TURTLE_SRC; neither: turtleFSI is not run)')
a = p.parse_args()
sections = a.only.split(',')
work = a.out or tempfile.mkdtemp(prefix='stenofsi_bench_')
CASES = os.path.join(sr.ROOT, 'cases')
EXACT = ['-newton_max_setup_calls', '1', '-newton_linear_solver', 'direct']
HARNESS_PYTHON = '/usr/bin/python3'  # the interpreter run_turtle.sh runs turtleFSI with: Debian's, which sees python3-dolfin


def slug(name):
    """A directory name for a run's label (FreeFem++ cannot open paths with spaces)."""
    return re.sub(r'[^A-Za-z0-9.]+', '_', name).strip('_')


def on_ranks(cmd, ranks):
    """cmd run on that many MPI ranks (itself on one)."""
    return ['mpiexec', '--allow-run-as-root', '--oversubscribe', '-n', str(ranks)] + cmd if ranks > 1 else cmd


def run_measured(cmd, log=None, env=None):
    """Run cmd; returns (returncode, wall s, peak RSS of the process tree in MB, stderr).
    log: a file to keep its stdout and stderr in instead (the stderr returned is then '')."""
    t0 = time.time()
    with (open(log, 'w+b') if log else tempfile.TemporaryFile()) as err:
        proc = subprocess.Popen(cmd, stdout=err if log else subprocess.DEVNULL, stderr=subprocess.STDOUT if log else err, env=env)
        _, status, usage = os.wait4(proc.pid, 0)
        wall = time.time() - t0
        err.seek(0)
        text = '' if log else err.read().decode(errors='replace')
    rc = os.waitstatus_to_exitcode(status)
    return rc, wall, usage.ru_maxrss / 1024.0, text


def stenofsi(name, case, opts, ranks=1):
    out = os.path.join(work, slug(name))
    shutil.rmtree(out, ignore_errors=True)
    cmd = [sr.EXE, os.path.join(CASES, case), '-output_dir', out, '-quiet', '-output_every', '0', '-output_times', ''] + opts
    rc, wall, rss, err = run_measured(on_ranks(cmd, ranks))
    s = sr.summary(out)
    if rc != 0 or s is None:
        print('%s: failed (exit %d): %s' % (name, rc, err.strip()[-200:]), file=sys.stderr)
        return None
    n = max(s['steps'], 1)
    w = s['wall_time_s']
    r = {'name': name, 'unknowns': s['dofs'], 'steps': s['steps'], 'per_step': w['per_step'], 'assembly': w['assembly'] / n, 'factorization': w['factorization'] / n, 'solve': w['solve'] / n,
         'newton': s['newton']['total'] / n, 'factorizations': s['factorizations'] / n, 'rss': rss, 'process': wall, 'summary': s}
    print('%s: %.4f s/step, %d unknowns, %.0f MB' % (name, r['per_step'], r['unknowns'], rss), file=sys.stderr, flush=True)
    return r


def freefem(name, hmesh, steps):
    script = os.path.join(a.freefem, 'run.sh')
    if not (shutil.which('FreeFem++') and os.path.exists(script)):
        return None
    out = os.path.join(work, slug(name))
    shutil.rmtree(out, ignore_errors=True)
    rc, wall, rss, err = run_measured(['bash', script, out, '-hmesh', '%g' % hmesh, '-T', '%g' % (steps * 0.01), '-dt', '0.01', '-verb', '0'])
    log = open(os.path.join(out, 'log.txt')).read() if os.path.exists(os.path.join(out, 'log.txt')) else ''
    t = re.search(r'TIMING .*?; (\d+) steps, wall/step ([0-9.eE+-]+) s, cpu/step ([0-9.eE+-]+) s \(fluid ([0-9.eE+-]+) s, wall Newton ([0-9.eE+-]+) s\)', log)
    d = re.search(r'DOF NS=(\d+) wall=(\d+) ext=(\d+)', log)
    if rc != 0 or not t or not d:
        print('%s: failed (exit %d)' % (name, rc), file=sys.stderr)
        return None
    r = {'name': name, 'unknowns': sum(int(x) for x in d.groups()), 'steps': int(t.group(1)), 'per_step': float(t.group(2)), 'assembly': None, 'factorization': None, 'solve': None,
         'newton': None, 'factorizations': None, 'rss': rss, 'process': wall}
    print('%s: %.4f s/step' % (name, r['per_step']), file=sys.stderr, flush=True)
    return r


def turtle(name, steps, recompute):
    """turtleFSI's FSI1 from rest (shared/peers/turtlefsi), None where it cannot run.  Its
    time per step is the mean Newton wall time of its steps after the first (which compiles
    the forms): its set-up is left out, where stenofsi's per step includes its own."""
    script = os.path.join(a.turtle, 'run_turtle.sh')
    if not (a.turtle_src and os.path.exists(script) and os.path.isdir(os.path.join(a.turtle_src, 'turtleFSI'))):
        return None
    if subprocess.run([HARNESS_PYTHON, '-c', 'import dolfin'], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL).returncode != 0:
        return None
    out = os.path.join(work, slug(name))
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(out)
    log = os.path.join(out, 'log.txt')  # kept, for a failure's cause
    rc, wall, rss, _ = run_measured(['bash', script, '--problem', 'fsi1', '--save-step', '100000', '--checkpoint-step', '100000', '-dt', '0.01', '-T', '%g' % (steps * 0.01),
                                     '--recompute', str(recompute), '--folder', out, '--sub-folder', 'r1'], log=log, env=dict(os.environ, TURTLE_SRC=a.turtle_src))
    rows, info = [], {}
    try:
        with open(os.path.join(out, 'r1', 'probe_steps.csv')) as f:
            rows = [{k: float(v) for k, v in r.items() if v not in ('', 'None')} for r in csv.DictReader(f)]
        with open(os.path.join(out, 'r1', 'probe_summary.json')) as f:
            info = json.load(f)
    except (OSError, ValueError):
        pass
    w = rows[1:]
    if rc != 0 or not w:
        print('%s: failed (exit %d; its log: %s)' % (name, rc, log), file=sys.stderr)
        return None
    n = len(w)
    tot = lambda k: sum(r[k] for r in w)
    r = {'name': name, 'unknowns': info.get('dofs_total', 0), 'steps': n, 'per_step': tot('newton_wall') / n, 'assembly': (tot('jac_asm') + tot('res_asm')) / n,
         'factorization': tot('fact_solve') / n, 'solve': tot('reuse_solve') / n, 'newton': tot('n_iter') / n, 'factorizations': tot('n_fact_solve') / n,
         'rss': rss, 'process': wall}
    print('%s: %.4f s/step, %d unknowns' % (name, r['per_step'], r['unknowns']), file=sys.stderr, flush=True)
    return r


def rounds(makers):
    """Each maker (a no-argument function returning a row or None) run --repeat times, in
    rounds over all makers; each row is its median run by time per step, with the spread."""
    runs = [[] for _ in makers]
    for _ in range(max(a.repeat, 1)):
        for k, make in enumerate(makers):
            r = make()
            if r:
                runs[k].append(r)
    rows = []
    for rs in runs:
        if not rs:
            rows.append(None)
            continue
        rs.sort(key=lambda r: r['per_step'])
        row = dict(rs[len(rs) // 2])
        row['spread'] = (rs[0]['per_step'], rs[-1]['per_step'], len(rs))
        rows.append(row)
    return rows


def spreads(rows):
    if a.repeat > 1:
        print('median of %d interleaved runs; s/step min-max: %s\n' % (a.repeat, '; '.join('%s %.4f-%.4f' % (r['name'], r['spread'][0], r['spread'][1]) for r in rows if r)))


def fmt(x, f='%.3f'):
    return '–' if x is None else f % x


def table(rows, ratios=()):
    head = '| run | unknowns | s/step | assembly | factorization | solve | Newton its/step | LU/step | peak RSS (MB) | process (s) |' + ''.join(' %s |' % lab for lab, _ in ratios)
    print(head)
    print('|' + '---|' * (head.count('|') - 1))
    for r in rows:
        if r is None:
            continue
        line = '| %s | %d | %.4f | %s | %s | %s | %s | %s | %.0f | %.1f |' % (r['name'], r['unknowns'], r['per_step'], fmt(r['assembly']), fmt(r['factorization']), fmt(r['solve']), fmt(r['newton'], '%.2f'), fmt(r['factorizations'], '%.2f'), r['rss'], r['process'])
        for _, ref in ratios:
            line += ' %s |' % ('%.2f' % (r['per_step'] / ref['per_step']) if ref else '–')
        print(line)
    print('')


def fit(xs, ys):
    """The exponent a of y ~ x^a (least squares in log-log)."""
    lx, ly = [math.log(x) for x in xs], [math.log(y) for y in ys]
    mx, my = sum(lx) / len(lx), sum(ly) / len(ly)
    return sum((u - mx) * (v - my) for u, v in zip(lx, ly)) / sum((u - mx) ** 2 for u in lx)


MUMPS_ALONE = os.path.join(os.path.dirname(sr.EXE), 'mumps_alone')


def mumps_alone(matrix, ranks, mumps_opts):
    """build/mumps_alone on matrix (MUMPS's options mumps_opts): {'unknowns', 'analysis',
    'factorization', 'solve'} (s; the analysis is the first factorization's time less a later
    one's, so it holds the first touch of the factors' memory too) or None."""
    proc = subprocess.run(on_ranks([MUMPS_ALONE, '-f', matrix, '-nfac', '6', '-nsolve', '30'] + mumps_opts, ranks), capture_output=True, text=True)
    m = re.search(r'unknowns (\d+) analysis_and_first_factorization ([0-9.eE+-]+) s factorization ([0-9.eE+-]+) s solve ([0-9.eE+-]+) s', proc.stdout)
    if proc.returncode != 0 or not m:
        why = [ln for ln in (proc.stdout + proc.stderr).splitlines() if 'PETSC ERROR: ' in ln and not re.search(r'PETSC ERROR: (-|#|Configure|Petsc Release|See https|.* on a .* named )', ln)]
        print('mumps_alone on %d rank(s) failed (exit %d): %s' % (ranks, proc.returncode, ' '.join(l.split('PETSC ERROR: ', 1)[1] for l in why[:3]) or proc.stderr.strip()[-300:]), file=sys.stderr)
        return None
    fac = float(m.group(3))
    return {'unknowns': int(m.group(1)), 'analysis': max(float(m.group(2)) - fac, 1e-9), 'factorization': fac, 'solve': float(m.group(4))}


def log_event_seconds(log, event):
    """The time of a PETSc -log_view event, None when the log has no such event."""
    m = re.search(r'^%s\s+\d+\s+\S+\s+([0-9.eE+-]+)' % re.escape(event), log, re.M)
    return float(m.group(1)) if m else None


def mumps_ceiling(label, extra, blocks):
    """MUMPS alone on the blocks of the paper case's block solver that MUMPS factors
    (-mesh_size_factor 0.5 and the options extra; blocks: (name, the -log_view event of its
    solves) in the split's order), 1 and 2 ranks, and the ceiling that puts on the step's
    speed-up (see the docstring at the top).  An event that holds several blocks
    (MatLUFactorSym, MatLUFactorNum) is sped up as the block that scales best, so that
    MUMPS's part of it stays an upper bound."""
    note = lambda why: print('(the ceiling%s is not measured: %s)\n' % (label, why))
    if not os.path.exists(MUMPS_ALONE):
        return note('%s is not built' % MUMPS_ALONE)
    if a.mpi_steps > 300:
        return note('past 300 steps the rupture solve factors with MUMPS too, in the same events')
    opts = ['-mesh_size_factor', '0.5'] + extra
    files = {b: os.path.join(work, '%s_block.bin' % b) for b, _ in blocks}
    for f in list(files.values()) + [f + '.info' for f in files.values()]:
        if os.path.exists(f):
            os.remove(f)
    dump_opts = sum((['-newton_fieldsplit_%s_ksp_view_mat' % b, 'binary:' + f] for b, f in files.items()), [])
    views = {(b, n): os.path.join(work, '%s_block_view_%d.txt' % (b, n)) for b, _ in blocks for n in (1, 2)}
    view_opts = lambda n: sum((['-newton_fieldsplit_%s_ksp_view' % b, 'ascii:' + views[b, n]] for b, _ in blocks), [])
    dump = stenofsi('paper 0.5, 1 step, the blocks written%s' % label, 'paper.opts', ['-t_final', '0.01'] + dump_opts + view_opts(1) + opts)
    missing = [b for b, f in files.items() if not os.path.exists(f)]
    if not dump or missing:
        return note('the %s block%s not written' % (', '.join(missing) or 'blocks', ' was' if len(missing) == 1 else 's were'))
    if not stenofsi('paper 0.5, 1 step on 2 ranks, the blocks\' factorizations viewed%s' % label, 'paper.opts', ['-t_final', '0.01'] + view_opts(2) + opts, ranks=2):
        return note('the two-rank run that views the blocks\' factorizations failed')
    up = {}
    for b, _ in blocks:
        # the ordering and scaling MUMPS used for the block in the run on n ranks (the code
        # chooses some by the rank count; the case's options may too), as MUMPS alone's
        mumps_opts = {}
        for n in (1, 2):
            text = open(views[b, n]).read() if os.path.exists(views[b, n]) else ''
            used = [re.search(r'INFOG\(%s\)[^:]*:\s*(-?\d+)' % k, text) for k in ('7', '33')]
            if None in used:
                return note('the %s block\'s view on %d rank(s) has no INFOG(7) or INFOG(33)' % (b, n))
            mumps_opts[n] = ['-mat_mumps_icntl_7', used[0].group(1), '-mat_mumps_icntl_8', used[1].group(1)]
        runs = {1: [], 2: []}
        for _ in range(max(a.repeat, 1)):
            for n in (1, 2):
                r = mumps_alone(files[b], n, mumps_opts[n])
                if r:
                    runs[n].append(r)
        if not runs[1] or not runs[2]:
            return note('mumps_alone failed on the %s block' % b)
        med = lambda n, k: sorted(r[k] for r in runs[n])[len(runs[n]) // 2]
        print('### MUMPS alone on the %s block%s (%d unknowns; build/mumps_alone, 6 factorizations and 30 solves a run; as in the run, 1 rank %s, 2 ranks %s)\n' % (b, label, runs[1][0]['unknowns'], ' '.join(mumps_opts[1]), ' '.join(mumps_opts[2])))
        print('| ranks | analysis (s) | numerical factorization (s) | solve (s) |')
        print('|---|---|---|---|')
        for n in (1, 2):
            print('| %d | %.4f | %.4f | %.5f |' % (n, med(n, 'analysis'), med(n, 'factorization'), med(n, 'solve')))
        up[b] = {k: med(1, k) / med(2, k) for k in ('analysis', 'factorization', 'solve')}
        print('\nMUMPS alone on 2 ranks, the %s block: analysis %.2fx, factorization %.2fx, solve %.2fx (medians of %d)\n' % (b, up[b]['analysis'], up[b]['factorization'], up[b]['solve'], len(runs[1])))
        for f in (files[b], files[b] + '.info', views[b, 1], views[b, 2]):
            os.remove(f)
    log = os.path.join(work, 'mpi_ceiling_log_view.txt')
    one = stenofsi('paper 0.5, 1 rank, -log_view%s' % label, 'paper.opts', ['-t_final', '%g' % (0.01 * a.mpi_steps), '-log_view', 'ascii:' + log] + opts)
    if not one or not os.path.exists(log):
        return note('the one-rank run with -log_view failed')
    text = open(log).read()
    # the split as the events show it: one KSPSolve_FS_<k> per block, the mesh block (PETSc's
    # Cholesky) the last
    nsplit = sum(1 for k in range(8) if log_event_seconds(text, 'KSPSolve_FS_%d' % k) is not None)
    if nsplit != len(blocks) + 1:
        return note('the run\'s field split has %d blocks, not the %d expected (a merge?)' % (nsplit, len(blocks) + 1))
    ev = {e: log_event_seconds(text, e) for e in ['MatLUFactorSym', 'MatLUFactorNum'] + [e for _, e in blocks]}
    if None in ev.values():
        return note('the -log_view has no %s' % ', '.join(e for e, v in ev.items() if v is None))
    total = one['summary']['wall_time_s']['total']
    best = lambda k: max(up[b][k] for b, _ in blocks)
    mumps = ev['MatLUFactorSym'] + ev['MatLUFactorNum'] + sum(ev[e] for _, e in blocks)
    rest = max(total - mumps, 0.0)
    two = ev['MatLUFactorSym'] / best('analysis') + ev['MatLUFactorNum'] / best('factorization') + sum(ev[e] / up[b]['solve'] for b, e in blocks) + rest / 2
    print('ceiling of the step\'s speed-up on 2 ranks%s, were all but MUMPS exactly twice as fast: %.2fx (the one-rank run of %d steps: %.2f s, of which MUMPS\'s analyses %.2f s and numerical factorizations %.2f s, sped up as the best-scaling block\'s, %s, each sped up as its block\'s; the other %.2f s twice as fast)\n' % (
        label, total / two, a.mpi_steps, total, ev['MatLUFactorSym'], ev['MatLUFactorNum'], ', '.join('the %s block\'s solves %.2f s (%s)' % (b, ev[e], e) for b, e in blocks), rest))


print('Machine: %s, %d cores; stenofsi %s\n' % (os.uname().nodename, os.cpu_count(), sr.EXE))
if 'paper' in sections:
    T = '%g' % (a.steps * 0.01)
    rows = rounds([lambda: stenofsi('paper, monolithic, default Newton', 'paper.opts', ['-t_final', T]),
                   lambda: stenofsi('paper, monolithic, exact Newton', 'paper.opts', ['-t_final', T] + EXACT),
                   lambda: stenofsi('paper, partitioned explicit', 'paper.opts', ['-t_final', T, '-scheme', 'partitioned', '-coupling', 'explicit']),
                   lambda: freefem('FreeFem++ peer (hmesh 5e-4)', 5e-4, a.steps),
                   lambda: stenofsi('paper, monolithic, default Newton, -newton_linear_solver direct', 'paper.opts', ['-t_final', T, '-newton_linear_solver', 'direct']),
                   lambda: stenofsi('paper, monolithic, default Newton, -block_wall joint', 'paper.opts', ['-t_final', T, '-block_wall', 'joint']),
                   lambda: stenofsi('paper, monolithic, default Newton, -block_wall_lag false', 'paper.opts', ['-t_final', T, '-block_wall_lag', 'false'])])
    print('## The paper case, %d steps of 0.01 s\n' % a.steps)
    table(rows, [('/ FreeFem++', rows[3]), ('/ partitioned', rows[2])])
    spreads(rows)
    if rows[3] is None:
        print('(the FreeFem++ peer did not run: %s)\n' % ('see the log in its run directory' if shutil.which('FreeFem++') else 'FreeFem++ is not installed: apt-get install freefem++ libfreefem++'))
    if rows[0]:
        print('default Newton: factorizations by reason %s\n' % rows[0]['summary']['factorizations_by'])
if 'fsi1' in sections:
    rows = rounds([lambda: stenofsi('FSI1 in time, default Newton', 'turek_hron_fsi1_ramp.opts', ['-t_final', '0.3', '-mesh_size_factor', '0.85']),
                   lambda: stenofsi('FSI1 in time, exact Newton', 'turek_hron_fsi1_ramp.opts', ['-t_final', '0.3', '-mesh_size_factor', '0.85'] + EXACT),
                   lambda: stenofsi('FSI1 in time, default Newton, -newton_linear_solver direct', 'turek_hron_fsi1_ramp.opts', ['-t_final', '0.3', '-mesh_size_factor', '0.85', '-newton_linear_solver', 'direct']),
                   lambda: turtle('turtleFSI, Jacobian reused within the step (--recompute 5)', 31, 5),
                   lambda: turtle('turtleFSI, full Newton (--recompute 1, its default)', 31, 1)])
    print('## Turek-Hron FSI1 in time (inflow ramped), 30 steps of 0.01 s\n')
    table(rows, [('/ turtleFSI', rows[3])])
    spreads(rows)
    if rows[3] is None:
        print('(turtleFSI did not run: it needs its tree at --turtle-src or $TURTLE_SRC, and Debian\'s python3-dolfin; shared/peers/turtlefsi/RESULTS.md)\n')
    else:
        print('turtleFSI: its own mesh and theta = 0.51 time stepping; the mean of its steps 2 to 31 (the first compiles its forms), set-up left out; its factorization column is an LU with its solve, its solve column the solves with a reused LU\n')
if 'size' in sections:
    for label, case, opts, factors in (('paper case, 10 steps', 'paper.opts', ['-t_final', '0.1'], (2, 1, 0.5, 0.35)),
                                       ('steady FSI1, one solve', 'turek_hron_fsi1.opts', [], (1, 0.5, 0.25, 0.125))):
        rows = [stenofsi('%s, mesh size factor %g' % (label, f), case, opts + ['-mesh_size_factor', '%g' % f]) for f in factors]
        rows = [r for r in rows if r]
        print('## Cost against size: %s\n' % label)
        table(rows)
        if len(rows) >= 3:
            N = [r['unknowns'] for r in rows]
            per = [r['per_step'] for r in rows]
            rss = [r['rss'] for r in rows]
            print('unknowns %d to %d (x%.0f): time per step ~ N^%.2f; peak memory ~ N^%.2f (above the smallest run\'s %.0f MB: ~ N^%s)\n' % (
                N[0], N[-1], N[-1] / N[0], fit(N, per), fit(N, rss), rss[0],
                '%.2f' % fit(N[1:], [m - rss[0] for m in rss[1:]]) if all(m > rss[0] for m in rss[1:]) else '–'))
    rows = [stenofsi('steady FSI1, mesh size factor %g, %s' % (f, label), 'turek_hron_fsi1.opts', ['-mesh_size_factor', '%g' % f] + opts)
            for f in (0.25, 0.125) for label, opts in (('-newton_out_of_core', ['-newton_out_of_core']),
                                                        ('-newton_linear_solver direct', ['-newton_linear_solver', 'direct']))]
    print('## Memory: the steady FSI1, out of core and with the one-LU solve\n')
    table([r for r in rows if r])
if 'mpi' in sections:
    print('## MPI: the paper case at -mesh_size_factor 0.5, %d steps\n' % a.mpi_steps)
    ceilings = []
    # each layout with the blocks MUMPS factors in it, and the -log_view event of each one's solves
    for label, opts, blocks in (('', [], [('flow', 'KSPSolve_FS_0'), ('wall', 'KSPSolve_FS_1')]), (', -block_wall joint', ['-block_wall', 'joint'], [('flow_wall', 'KSPSolve_FS_0')])):
        rows = rounds([lambda n=n: stenofsi('paper 0.5, %d rank%s%s' % (n, 's' if n > 1 else '', label), 'paper.opts', ['-t_final', '%g' % (0.01 * a.mpi_steps), '-mesh_size_factor', '0.5'] + opts, ranks=n) for n in (1, 2)])
        table(rows)
        spreads(rows)
        if all(rows):
            ceilings.append((label, opts, blocks))
            s1, s2 = rows[0]['summary'], rows[1]['summary']
            print('speed-up %.2f (factorization %.2f, assembly %.2f, solve %.2f); Newton iterations %d and %d; factorizations %d and %d\n' % (
                rows[0]['per_step'] / rows[1]['per_step'], rows[0]['factorization'] / rows[1]['factorization'], rows[0]['assembly'] / rows[1]['assembly'], rows[0]['solve'] / rows[1]['solve'],
                s1['newton']['total'], s2['newton']['total'], s1['factorizations'], s2['factorizations']))
    for label, opts, blocks in ceilings:
        mumps_ceiling(label, opts, blocks)
if not a.out:
    shutil.rmtree(work, ignore_errors=True)
