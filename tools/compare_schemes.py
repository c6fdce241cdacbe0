#!/usr/bin/python3
"""Run the monolithic and the partitioned scheme on the same case, mesh and dt, and write a
Markdown comparison (probe speed, viscosity and sigma_max; peak wall displacement; forces;
their differences; wall time per step; Newton and coupling iterations) and PNG plots of both
schemes' probe series.

usage: tools/compare_schemes.py [--case cases/paper.opts] [--out out/compare] [--coupling explicit]
                               [--markdown docs/compare_paper.md] [-- extra stenofsi options]"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import stenofsi_runs as sr  # noqa: E402

p = argparse.ArgumentParser()
p.add_argument('--case', default=os.path.join(sr.ROOT, 'cases', 'paper.opts'))
p.add_argument('--out', default=os.path.join(sr.ROOT, 'out', 'compare'))
p.add_argument('--coupling', default='explicit', choices=['explicit', 'implicit'])
p.add_argument('--markdown', default=None, help='also write the table to this file')
p.add_argument('extra', nargs='*', help='options passed to both runs (after --)')
a = p.parse_args()

runs = {'monolithic': ['-scheme', 'monolithic'], 'partitioned': ['-scheme', 'partitioned', '-coupling', a.coupling]}
data = {}
for name, opts in runs.items():
    out = os.path.join(a.out, name)
    rc, wall, err = sr.run(a.case, out, opts + a.extra)
    s, rows = sr.summary(out), sr.series(out)
    if s is None:
        print('%s: no summary (exit %d): %s' % (name, rc, err.strip()[-300:]))
        sys.exit(1)
    data[name] = (s, rows, wall)
    print('%s: status %s, %d steps, %.1f s' % (name, s['status'], s['steps'], wall), file=sys.stderr)

mono, part = data['monolithic'], data['partitioned']
probes = list(mono[0]['probes'].keys())
lines = []
L = lines.append
L('Case `%s`, %s; both schemes on the same mesh (%d cells, %d unknowns) and dt = %g s, t in [0, %g] s; partitioned coupling: %s.' % (
    os.path.relpath(a.case, sr.ROOT), ' '.join(a.extra) or 'as in the case file', mono[0]['cells'], mono[0]['dofs'], mono[0]['dt'], mono[0]['t_final'], a.coupling))
L('')
L('| quantity | monolithic | partitioned | difference |')
L('|---|---|---|---|')


def row(label, x, y, fmt='%.4e'):
    d = (y - x) / abs(x) * 100 if x != 0 else float('nan')
    L('| %s | %s | %s | %+.2f%% |' % (label, fmt % x, fmt % y, d))


for pr in probes:
    for q, lab in (('speed', 'speed (m/s)'), ('viscosity', 'viscosity (Pa s)'), ('max_shear_stress', 'sigma_max (Pa)')):
        cm, cp = sr.column(mono[1], '%s_%s' % (pr, q)), sr.column(part[1], '%s_%s' % (pr, q))
        n = min(len(cm), len(cp))
        if n == 0:
            continue
        row('%s: peak %s' % (pr, lab), max(cm[:n]), max(cp[:n]))
        row('%s: time-mean %s' % (pr, lab), sum(cm[:n]) / n, sum(cp[:n]) / n)
dm, dp = sr.column(mono[1], 'max_displacement'), sr.column(part[1], 'max_displacement')
if dm and dp:
    n = min(len(dm), len(dp))
    im, ip = max(range(n), key=lambda k: dm[k]), max(range(n), key=lambda k: dp[k])
    row('peak wall displacement (m)', dm[im], dp[ip])
    L('| time of the peak displacement (s) | %s | %s | |' % (mono[1][im + 1]['t'], part[1][ip + 1]['t']))
for b in mono[0]['forces']:
    fm, fp = sr.column(mono[1], '%s_fx' % b), sr.column(part[1], '%s_fx' % b)
    gm, gp = sr.column(mono[1], '%s_fy' % b), sr.column(part[1], '%s_fy' % b)
    n = min(len(fm), len(fp))
    if n:
        row('peak fx on %s (N/m)' % b, max(fm[:n], key=abs), max(fp[:n], key=abs))
        row('peak fy on %s (N/m)' % b, max(gm[:n], key=abs), max(gp[:n], key=abs))
sm, sp = mono[0], part[0]
L('| status | %s | %s | |' % (sm['status'], sp['status'] + (' (%s)' % sp.get('reason', '') if sp['status'] != 'ok' else '')))
L('| wall time per step (s) | %.3f | %.3f | %.2fx |' % (sm['wall_time_s']['per_step'], sp['wall_time_s']['per_step'], sm['wall_time_s']['per_step'] / max(sp['wall_time_s']['per_step'], 1e-12)))
for k in ('assembly', 'factorization', 'solve'):
    L('| %s per step (s) | %.3f | %.3f | |' % (k, sm['wall_time_s'][k] / max(sm['steps'], 1), sp['wall_time_s'][k] / max(sp['steps'], 1)))
L('| Newton iterations per step, mean / max | %.2f / %d | %.2f / %d (all blocks) | |' % (sm['newton']['mean'], sm['newton']['max'], sp['newton']['mean'], sp['newton']['max']))
L('| LU factorizations per step | %.2f | %.2f | |' % (sm['factorizations'] / max(sm['steps'], 1), sp['factorizations'] / max(sp['steps'], 1)))
if 'coupling' in sp:
    L('| coupling passes per step, mean / max | 1 | %.2f / %d | |' % (sp['coupling']['mean'], sp['coupling']['max']))
    ir = sr.column(part[1], 'interface_residual')
    if ir:
        L('| interface kinematic mismatch, max over steps | 0 | %.2e | |' % max(ir))
table = '\n'.join(lines)
print(table)
if a.markdown:
    with open(a.markdown, 'w') as f:
        f.write(table + '\n')

try:
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
except ImportError:
    print('matplotlib missing: no plots', file=sys.stderr)
    sys.exit(0)
qs = [('speed', 'speed (m/s)'), ('viscosity', 'viscosity (Pa s)'), ('max_shear_stress', r'$\sigma_{max}$ (Pa)')]
fig, axes = plt.subplots(len(qs), len(probes), figsize=(4.2 * len(probes), 2.8 * len(qs)), squeeze=False)
for j, pr in enumerate(probes):
    for i, (q, lab) in enumerate(qs):
        ax = axes[i][j]
        for name, style in (('monolithic', '-'), ('partitioned', '--')):
            rows = data[name][1]
            ax.plot(sr.column(rows, 't', False), sr.column(rows, '%s_%s' % (pr, q), False), style, label=name)
        ax.set_title('%s: %s' % (pr, lab), fontsize=9)
        ax.set_xlabel('t (s)', fontsize=8)
        if i == 0 and j == 0:
            ax.legend(fontsize=8)
fig.tight_layout()
png = os.path.join(a.out, 'compare_probes.png')
fig.savefig(png, dpi=110)
if dm and dp:
    fig2, ax = plt.subplots(figsize=(6, 3))
    for name, style in (('monolithic', '-'), ('partitioned', '--')):
        rows = data[name][1]
        ax.plot(sr.column(rows, 't', False), sr.column(rows, 'max_displacement', False), style, label=name)
    ax.set_xlabel('t (s)')
    ax.set_ylabel('max |xi| (m)')
    ax.legend()
    fig2.tight_layout()
    fig2.savefig(os.path.join(a.out, 'compare_displacement.png'), dpi=110)
print('plots: %s' % png, file=sys.stderr)
