#!/usr/bin/python3
"""The stiff-case sweep: the wall's stiffness scaled by factors 1, 1e-1, ..., for several dt,
on the paper case or on Turek-Hron FSI1 (run in time with a ramped inflow), with the
monolithic scheme and the partitioned scheme (explicit, and implicit with Aitken).
For each cell: completed or failed (at which step), Newton iterations, coupling passes,
wall time per step.  Prints a Markdown table.

The density sweep (--case fsi3): Turek-Hron FSI3's geometry, stiffness and flow (the inflow
ramped over 0.1 s), the wall with inertia, its density rho_s = factor x rho_f (--factors
100,10,1,0.1 by default): the added-mass comparison on structures with mass.

usage: tools/stiffness_sweep.py [--case paper|turek_hron|fsi3] [--factors 1,1e-1,...] [--dts 1e-2,1e-3]
                               [--steps 50] [--mesh-factor 2] [--extend] [--out out/sweep]
                               [--schemes monolithic,exact,block,explicit,implicit]
                               [--omega0 W] [--coupling-max-it N]   (the implicit coupling's Aitken)
--extend keeps dividing the stiffness by 10 below the last factor while the monolithic
scheme completes (at every dt), down to 1e-8.  The schemes: monolithic (the default Newton,
which keeps its factored Jacobian), exact (monolithic with exact Newton,
-newton_max_setup_calls 1), block (the default Newton with -newton_linear_solver block, the wall with the flow), block_wall (the same, the wall a block of its own: -block_wall separate),
explicit and implicit (partitioned)."""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import stenofsi_runs as sr  # noqa: E402

p = argparse.ArgumentParser()
p.add_argument('--case', default='paper', choices=['paper', 'turek_hron', 'fsi3'])
p.add_argument('--factors', default=None, help='stiffness factors (paper, turek_hron; default 1,1e-1,1e-2,1e-3,1e-4) or rho_s/rho_f (fsi3; default 100,10,1,0.1)')
p.add_argument('--dts', default='1e-2,1e-3')
p.add_argument('--steps', type=int, default=50)
p.add_argument('--mesh-factor', type=float, default=None)
p.add_argument('--extend', action='store_true')
p.add_argument('--out', default=os.path.join(sr.ROOT, 'out', 'sweep'))
p.add_argument('--reuse', action='store_true', help='take the result of a run whose summary.json is already in --out')
p.add_argument('--schemes', default='monolithic,exact,explicit,implicit')
p.add_argument('--omega0', type=float, default=None, help="implicit coupling: Aitken's first relaxation factor (default: stenofsi's -coupling_omega0)")
p.add_argument('--coupling-max-it', type=int, default=None, help="implicit coupling: most passes per step (default: stenofsi's -coupling_max_it)")
a = p.parse_args()

if a.case == 'paper':
    case = os.path.join(sr.ROOT, 'cases', 'paper.opts')
    mesh_factor = a.mesh_factor or 2.0

    def stiffness(f):
        return ['-solid_C0', '%g' % (1.1e6 * f), '-solid_C1', '%g' % (1.0e6 * f), '-solid_C2', '%g' % (1.1e6 * f)]
    base = []
elif a.case == 'fsi3':
    case = os.path.join(sr.ROOT, 'cases', 'turek_hron_fsi3.opts')
    mesh_factor = a.mesh_factor or 1.0

    def stiffness(f):  # the varied quantity: the wall's density, rho_s = f rho_f
        return ['-solid_rho', '%g' % (1000 * f)]
    base = ['-mesh', os.path.join(sr.ROOT, 'meshes', 'turek_hron.geo'), '-inlet_ramp_time', '0.1']
else:
    case = os.path.join(sr.ROOT, 'cases', 'turek_hron_fsi1.opts')
    mesh_factor = a.mesh_factor or 1.0

    def stiffness(f):
        return ['-solid_E', '%g' % (1.4e6 * f)]
    base = ['-mesh', os.path.join(sr.ROOT, 'meshes', 'turek_hron.geo'), '-steady', 'false', '-inlet_waveform', 'ramp', '-inlet_ramp_time', '0.1']

ALL_SCHEMES = {'monolithic': ('monolithic', ['-scheme', 'monolithic']),
               'exact': ('monolithic, exact Newton', ['-scheme', 'monolithic', '-newton_max_setup_calls', '1']),
               'block': ('monolithic, block linear solver', ['-scheme', 'monolithic', '-newton_linear_solver', 'block', '-block_wall', 'joint']),
               'block_wall': ('monolithic, block linear solver, the wall a block of its own', ['-scheme', 'monolithic', '-newton_linear_solver', 'block', '-block_wall', 'separate']),
               'explicit': ('partitioned explicit', ['-scheme', 'partitioned', '-coupling', 'explicit']),
               'implicit': ('partitioned implicit (Aitken)', ['-scheme', 'partitioned', '-coupling', 'implicit'])}
if a.omega0 is not None:
    ALL_SCHEMES['implicit'][1].extend(['-coupling_omega0', '%g' % a.omega0])
if a.coupling_max_it is not None:
    ALL_SCHEMES['implicit'][1].extend(['-coupling_max_it', '%d' % a.coupling_max_it])
schemes = [(k, ALL_SCHEMES[k][1]) for k in a.schemes.split(',')]
first = schemes[0][0]
factors = [float(x) for x in (a.factors or ('100,10,1,0.1' if a.case == 'fsi3' else '1,1e-1,1e-2,1e-3,1e-4')).split(',')]
dts = [float(x) for x in a.dts.split(',')]
results = []


def cause(reason):
    """A failure's cause in a few words, from summary.json's reason."""
    if 'did not converge in' in reason:
        return 'coupling passes diverge'
    if 'REPTD_SYSFUNC' in reason:
        return ('wall' if 'wall solve' in reason else 'Newton') + ' trial states fold the mesh'
    if 'inverted' in reason or 'folded' in reason:
        return 'mesh folds'
    if 'displacement reached' in reason:
        return 'displacement runs away'
    if 'MAXITER' in reason or 'stalled' in reason or 'LINESEARCH' in reason:
        return ('wall ' if 'wall solve' in reason else 'fluid ' if 'fluid solve' in reason else '') + 'Newton does not converge'
    return reason[:60]


def cell(f, dt):
    row = {'factor': f, 'dt': dt}
    for name, opts in schemes:
        out = os.path.join(a.out, '%s_f%g_dt%g_%s' % (a.case, f, dt, name))
        o = base + stiffness(f) + opts + ['-dt', '%g' % dt, '-dt_min', '%g' % dt, '-t_final', '%g' % (a.steps * dt), '-mesh_size_factor', '%g' % mesh_factor, '-output_every', '0', '-output_times', '']
        s = sr.summary(out) if a.reuse else None
        if s is None:
            rc, wall, err = sr.run(case, out, o)
            s = sr.summary(out)
        if s is None:
            row[name] = {'ok': False, 'text': 'error (exit %d)' % rc}
            continue
        ok = s['status'] == 'ok'
        per = s['wall_time_s']['per_step']
        txt = ('completes' if ok else 'fails at step %d (%s)' % (s.get('failed_step', 0), cause(s.get('reason', ''))))
        if s['steps'] > 0:
            txt += ': Newton %.1f/%d' % (s['newton']['mean'], s['newton']['max'])
            if 'coupling' in s and name == 'implicit':
                txt += ', passes %.1f/%d' % (s['coupling']['mean'], s['coupling']['max'])
            txt += ', %.2f s/step' % per
        row[name] = {'ok': ok, 'text': txt, 'disp': s.get('displacement', {}).get('max', 0)}
        print('%s f=%g dt=%g %s: %s' % (a.case, f, dt, name, txt), file=sys.stderr, flush=True)
    return row


for f in factors:
    for dt in dts:
        results.append(cell(f, dt))
if a.extend:
    f = factors[-1]
    while f > 1e-8 and all(r[first]['ok'] for r in results if r['factor'] == f):
        f /= 10
        for dt in dts:
            results.append(cell(f, dt))

varied = 'rho_s/rho_f' if a.case == 'fsi3' else 'stiffness factor'
print('%s case, %d steps per run, mesh size factor %g (%s).' % (a.case, a.steps, mesh_factor, 'wall with inertia, density rho_s = factor x rho_f' if a.case == 'fsi3' else 'wall stiffness = factor x the case\'s'))
print('')
print('| ' + varied + ' | dt (s) | %s | peak displacement (m, %s) |' % (' | '.join(ALL_SCHEMES[k][0] for k, _ in schemes), ALL_SCHEMES[first][0]))
print('|---|---|%s---|' % ('---|' * len(schemes)))
for r in results:
    print('| %g | %g | %s | %.3e |' % (r['factor'], r['dt'], ' | '.join(r[k]['text'] for k, _ in schemes), r[first].get('disp', 0)))
