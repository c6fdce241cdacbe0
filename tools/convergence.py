#!/usr/bin/python3
"""The paper's answers under mesh and time-step refinement (the solidification zone and the
rupture figures), with observed orders and Richardson-extrapolated values.

Runs cases/paper.opts (monolithic, default Newton) on
  uniform  -mesh_size_factor 1, 0.7, 0.5, 0.35        (h = factor * lc_foot, lc_foot = 1.25e-4 m)
  local    -mesh_size_factor 0.5 with the plaque's downstream foot refined further:
           -mesh_set lc_foot:L,foot_radius:0.002, L = 1.25e-4, 6.25e-5, 3.125e-5 m
           (h = 0.5 L; the zone, within 0.5 mm of the foot, lies inside the finest disc)
  dt       -dt 0.01, 0.005, 0.0025 s on the default mesh
Each run goes to t_final with the paper's rule (-zone_rule mean) and a checkpoint one step
before t0; a second branch restarts from that checkpoint with -zone_rule fraction, so the two
rules are compared on the same flow.

  tools/convergence.py --out DIR [--jobs 2] [--only uniform,local,dt] [--t-final 4]
                       [--peer LABEL=FREEFEM_OUT_DIR ...] [--report-only]

Writes DIR/convergence.md (the tables), DIR/convergence.json (every figure) and
DIR/png/<quantity>.png (each quantity against h, and against dt).  Finished runs are reused
(a run directory with a complete summary.json is not run again)."""
import argparse
import csv
import json
import math
import os
import re
import shutil
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor

import stenofsi_runs as sr

CASE = os.path.join(sr.ROOT, 'cases', 'paper.opts')
LC_FOOT = 1.25e-4
T0 = 3.0

SERIES = {
    'uniform': [('f%g' % f, f * LC_FOOT, 0.01, ['-mesh_size_factor', str(f)]) for f in (1, 0.7, 0.5, 0.35)],
    'local': [('f0.5_foot%g' % L, 0.5 * L, 0.01, ['-mesh_size_factor', '0.5', '-mesh_set', 'lc_foot:%g,foot_radius:0.002' % L]) for L in (1.25e-4, 6.25e-5, 3.125e-5)],
    'dt': [('f1' if dt == 0.01 else 'f1_dt%g' % dt, LC_FOOT, dt, ['-mesh_size_factor', '1'] + ([] if dt == 0.01 else ['-dt', str(dt)])) for dt in (0.01, 0.005, 0.0025)],
}
RULES = ('mean', 'fraction')

# (key, label, unit) of the figures tabulated; 'zone.*' from summary.json's zone, 'peak.*' from
# its rupture peaks
ZONE_Q = [('area', '|R_s|', 'm^2'), ('points_both', '|D_mu and D_v| at points', 'm^2'), ('centroid_x', 'centroid x', 'm'), ('centroid_y', 'centroid y', 'm'),
          ('x_min', 'x min', 'm'), ('x_max', 'x max', 'm'), ('y_max', 'y max', 'm'), ('components', 'components of I', '-'), ('kept', 'kept', '-'), ('cells', 'cells', '-'),
          ('area_dmu', '|D_mu| cells', 'm^2'), ('points_dmu', '|D_mu| points', 'm^2'), ('area_dv', '|D_v| cells', 'm^2'), ('points_dv', '|D_v| points', 'm^2')]
PEAK_Q = [('u_mean_zone', 'peak mean |u| R_s', 'm'), ('u_mean_gamma1', 'peak mean |u| Gamma_1', 'm'), ('u_mean_gamma2', 'peak mean |u| Gamma_2', 'm'),
          ('force_gamma1', 'peak |mean force| Gamma_1', 'Pa'), ('smax_mean_gamma1', 'peak mean sigma_max Gamma_1', 'Pa'), ('smax_mean_zone', 'peak mean sigma_max R_s', 'Pa'),
          ('smax_l2_zone', 'peak rms sigma_max R_s', 'Pa'), ('smax_max_away', 'peak max sigma_max >= 50 um from corners', 'Pa'), ('smax_max_zone', 'peak max sigma_max R_s (mesh-dependent)', 'Pa')]


def run_dir(out, label, rule):
    return os.path.join(out, 'runs', label, rule)


def complete(d):
    """A finished run of its rule (the directory's name)."""
    s = sr.summary(d)
    return s is not None and s.get('status') == 'ok' and s.get('zone', {}).get('rule') == os.path.basename(os.path.normpath(d))


def one_config(out, label, dt, opts, t_final, log):
    """The mean-rule run with a checkpoint one step before t0, then the fraction branch."""
    k = int(round(T0 / dt)) - 1
    dm, df = run_dir(out, label, 'mean'), run_dir(out, label, 'fraction')
    base = opts + ['-t_final', str(t_final), '-output_every', '0', '-checkpoint_every', str(k), '-checkpoint_keep', '4']
    if not complete(dm):
        shutil.rmtree(dm, ignore_errors=True)
        rc, wall, err = sr.run(CASE, dm, base + ['-zone_rule', 'mean'])
        log('%s mean: rc %d, %.0f s%s' % (label, rc, wall, ('; ' + err.strip().splitlines()[-1]) if rc and err.strip() else ''))
        if rc:
            return
    if not complete(df):
        shutil.rmtree(df, ignore_errors=True)
        shutil.copytree(dm, df, ignore=shutil.ignore_patterns('stenofsi.lock', 'fields_*.vtu', 'rupture_*.vtu'))
        chk = os.path.join(df, 'checkpoints', 'step_%06d.chk' % k)
        rc, wall, err = sr.run(CASE, df, base + ['-zone_rule', 'fraction', '-restart', chk])
        log('%s fraction: rc %d, %.0f s%s' % (label, rc, wall, ('; ' + err.strip().splitlines()[-1]) if rc and err.strip() else ''))


def figures(d):
    """The zone and rupture figures of one run directory (None if not complete)."""
    s = sr.summary(d)
    if not s or s.get('status') != 'ok' or 'zone' not in s:
        return None
    if s['zone'].get('rule') != os.path.basename(os.path.normpath(d)):  # a branch copied but not yet rerun
        return None
    z, r = s['zone'], s.get('rupture', {})
    f = {'cells_mesh': s['cells'], 'dofs': s['dofs'], 'wall_time_s': s['wall_time_s'], 'steps': s['steps'],
         'area': z['area'], 'points_both': z.get('points_D_mu_and_D_v'), 'centroid_x': z['centroid'][0], 'centroid_y': z['centroid'][1],
         'x_min': z['bbox'][0], 'x_max': z['bbox'][1], 'y_max': z['bbox'][3], 'components': len(z['components']), 'kept': z['components_kept'], 'cells': z['cells'],
         'area_dmu': z['area_D_mu'], 'points_dmu': z.get('points_D_mu'), 'area_dv': z['area_D_v'], 'points_dv': z.get('points_D_v'),
         'corners': r.get('corners', [])}
    for key, _, _ in PEAK_Q:
        if key in r:
            f[key] = r[key]['peak']
            f[key + '_t'] = r[key]['time']
    rows = list(csv.DictReader(open(os.path.join(d, 'rupture.csv')))) if os.path.exists(os.path.join(d, 'rupture.csv')) else []
    if rows:
        # the force's direction at its peak, and the figures at t = 3.25 and 3.5 s (after the inflow stops)
        pk = max(rows, key=lambda row: float(row['force_gamma1']))
        f['force_peak_vector'] = [float(pk['force_gamma1_x']), float(pk['force_gamma1_y'])]
        for tt in (3.25, 3.5, 3.75):
            near = min(rows, key=lambda row: abs(float(row['t']) - tt))
            f['at_%g' % tt] = {k: float(near[k]) for k in ('u_mean_zone', 'u_mean_gamma1', 'u_mean_gamma2', 'force_gamma1', 'force_gamma1_x', 'force_gamma1_y', 'smax_mean_gamma1', 'smax_mean_zone')}
    return f


def observed_order(h, v):
    """Observed order p and extrapolated value from the last three (h, v), by solving
    (v1 - v2) / (v2 - v3) = (h1^p - h2^p) / (h2^p - h3^p); None where the differences change
    sign or vanish (no monotone convergence)."""
    if len(v) < 3 or any(x is None for x in v[-3:]):
        return None, None, 'fewer than three values'
    (h1, h2, h3), (v1, v2, v3) = h[-3:], v[-3:]
    d12, d23 = v1 - v2, v2 - v3
    scale = max(abs(v1), abs(v2), abs(v3), 1e-300)
    if abs(d23) <= 1e-12 * scale and abs(d12) <= 1e-12 * scale:
        return None, v3, 'constant'
    if d12 * d23 <= 0:
        return None, None, 'oscillates (differences %+.2e, %+.2e)' % (d12, d23)
    ratio = d12 / d23

    def g(p):
        return (h1 ** p - h2 ** p) / (h2 ** p - h3 ** p) - ratio
    lo, hi = 0.05, 8.0
    if g(lo) * g(hi) > 0:
        return None, None, 'no order in [0.05, 8] (ratio of differences %.3g)' % ratio
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if g(lo) * g(mid) <= 0:
            hi = mid
        else:
            lo = mid
    p = 0.5 * (lo + hi)
    extrap = v3 - d23 * h3 ** p / (h2 ** p - h3 ** p)
    return p, extrap, 'monotone'


def power_fit(h, v):
    """Exponent a of v ~ C h^a by least squares on logs (the singular measure's growth)."""
    pts = [(math.log(x), math.log(y)) for x, y in zip(h, v) if y and y > 0]
    if len(pts) < 2:
        return None
    n = len(pts)
    mx, my = sum(p[0] for p in pts) / n, sum(p[1] for p in pts) / n
    sxx = sum((p[0] - mx) ** 2 for p in pts)
    return sum((p[0] - mx) * (p[1] - my) for p in pts) / sxx if sxx > 0 else None


def fmt(x):
    if x is None:
        return '–'
    if isinstance(x, int):
        return str(x)
    return '%.4g' % x


def table(name, rows, hname, quantities, rule):
    """A markdown table: one row per refinement level, one column per quantity, then the
    observed order and the extrapolated value."""
    lines = ['### %s, rule %s' % (name, rule), '', '| %s | cells | unknowns | ' % hname + ' | '.join('%s (%s)' % (lab, u) for _, lab, u in quantities) + ' |',
             '|---' * (3 + len(quantities)) + '|']
    hs = [r[0] for r in rows]
    for hval, f in rows:
        lines.append('| %s | %s | %s | ' % (fmt(hval), fmt(f['cells_mesh']), fmt(f['dofs'])) + ' | '.join(fmt(f.get(k)) for k, _, _ in quantities) + ' |')
    orders, extraps = [], []
    for k, _, _ in quantities:
        p, e, why = observed_order(hs, [f.get(k) for _, f in rows])
        orders.append(fmt(p) if p is not None else why.split(' (')[0])
        extraps.append(fmt(e))
    lines.append('| observed order | | | ' + ' | '.join(orders) + ' |')
    lines.append('| extrapolated | | | ' + ' | '.join(extraps) + ' |')
    return lines


def plot(out, results):
    try:
        import matplotlib
        matplotlib.use('Agg')
        import matplotlib.pyplot as plt
    except ImportError:
        print('matplotlib missing: no plots', file=sys.stderr)
        return
    os.makedirs(os.path.join(out, 'png'), exist_ok=True)
    for key, lab, unit in ZONE_Q + PEAK_Q:
        fig, axes = plt.subplots(1, 2, figsize=(10, 4))
        for name, marker in (('uniform', 'o'), ('local', 's')):
            for rule, ls in (('mean', '-'), ('fraction', '--')):
                pts = [(h, f.get(key)) for h, f in results.get(name, {}).get(rule, []) if f.get(key) is not None]
                if pts:
                    axes[0].plot([p[0] for p in pts], [p[1] for p in pts], marker=marker, ls=ls, label='%s, %s' % (name, rule))
        for rule, ls in (('mean', '-'), ('fraction', '--')):
            pts = [(h, f.get(key)) for h, f in results.get('dt', {}).get(rule, []) if f.get(key) is not None]
            if pts:
                axes[1].plot([p[0] for p in pts], [p[1] for p in pts], marker='o', ls=ls, label='dt, %s' % rule)
        axes[0].set_xscale('log')
        axes[0].set_xlabel('mesh size at the foot h (m)')
        axes[1].set_xscale('log')
        axes[1].set_xlabel('dt (s), default mesh')
        for ax in axes:
            ax.set_ylabel('%s (%s)' % (lab, unit))
            ax.grid(True, alpha=0.3)
            if ax.lines:
                ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(out, 'png', key + '.png'), dpi=100)
        plt.close(fig)


def corner_profile(d, t_want=3.25, foot=(0.016, 0.0)):
    """The clot's sigma_max against the distance r from the plaque's foot (the corner where the
    largest value sits), from the rupture snapshot nearest t_want: the nodal values (cell
    averages) binned in r, and the exponent a of sigma_max ~ r^-a fitted over 2 h_min <= r <=
    r_max / 2 (h_min the smallest edge at the foot, r_max the farthest zone node)."""
    try:
        import numpy as np
        import paper_figures as pf
    except ImportError:
        return None
    pvd = os.path.join(d, 'rupture.pvd')
    if not os.path.exists(pvd):
        return None
    sets = re.findall(r'timestep="([^"]+)"[^>]*file="([^"]+)"', open(pvd).read())
    if not sets:
        return None
    t, f = min(sets, key=lambda tf: abs(float(tf[0]) - t_want))
    pts, cells, pd, _ = pf.read_vtu(os.path.join(d, f))
    smax = pd['max_shear_stress']
    used = np.unique(cells)
    r = np.hypot(pts[used, 0] - foot[0], pts[used, 1] - foot[1])
    v = smax[used]
    at_foot = np.where(np.isin(cells[:, :3], used[r < 1e-12]).any(axis=1))[0]
    if not len(at_foot):
        return None
    edges = [np.linalg.norm(pts[cells[c, a]] - pts[cells[c, b]]) for c in at_foot for a, b in ((0, 1), (1, 2), (2, 0))]
    h = min(edges)
    sel = (r >= 2 * h) & (r <= r.max() / 2) & (v > 0)
    a = None
    if sel.sum() >= 4:
        a = -np.polyfit(np.log(r[sel]), np.log(v[sel]), 1)[0]
    bins = np.geomspace(max(h, 1e-7), r.max(), 8)
    prof = []
    for lo, hi in zip(bins[:-1], bins[1:]):
        m = (r >= lo) & (r < hi)
        if m.any():
            prof.append((float(np.sqrt(lo * hi)), float(v[m].mean()), int(m.sum())))
    return {'t': float(t), 'h_foot': float(h), 'exponent': None if a is None else float(a), 'points': int(sel.sum()), 'profile': prof, 'value_at_foot': float(v[r < 1e-12].max())}


def peer_figures(d):
    """The FreeFem++ peer's zone and rupture figures (its zone_t0.txt, mesh_info.txt and
    rupture.csv), in this tool's keys where the quantity is the same."""
    def keyvals(path):
        out = {}
        if os.path.exists(path):
            for line in open(path):
                parts = line.split()
                if len(parts) == 2:
                    try:
                        out[parts[0]] = float(parts[1])
                    except ValueError:
                        out[parts[0]] = parts[1]
        return out
    z, m = keyvals(os.path.join(d, 'zone_t0.txt')), keyvals(os.path.join(d, 'mesh_info.txt'))
    if not z:
        return None
    f = {'hmesh': m.get('hmesh'), 'hp': m.get('hp'), 'cells_mesh': int(m.get('triangles_total', 0)), 'dofs': int(m.get('dof_fluid_P2P2P1', 0) + m.get('dof_solid_P2P2P1', 0) + m.get('dof_extension_P2', 0)),
         'area': z.get('Rs_area'), 'cells': int(z.get('Rs_triangles', 0)), 'x_min': z.get('Rs_xmin'), 'x_max': z.get('Rs_xmax'), 'y_max': z.get('Rs_ymax'),
         'area_dmu': z.get('area_Dmu'), 'area_dv': z.get('area_Dv'), 'area_both': z.get('area_Dmu_and_Dv')}
    path = os.path.join(d, 'rupture.csv')
    if os.path.exists(path):
        rows = list(csv.DictReader(open(path)))
        for ours, theirs in (('u_mean_zone', 'uavg_Rs'), ('u_mean_gamma1', 'uavg_G1'), ('u_mean_gamma2', 'uavg_G2'), ('force_gamma1', 'Fmag_G1'), ('smax_mean_gamma1', 'smax_avg_G1'), ('smax_max_zone', 'smax_max_Rs')):
            pk = max(rows, key=lambda row: float(row[theirs]))
            f[ours], f[ours + '_t'] = float(pk[theirs]), float(pk['t'])
        pk = max(rows, key=lambda row: float(row['Fmag_G1']))
        f['force_peak_vector'] = [float(pk['Fx_G1']), float(pk['Fy_G1'])]
    return f


def peer_table(peers):
    keys = [('area', 'm^2'), ('cells', '-'), ('x_min', 'm'), ('x_max', 'm'), ('y_max', 'm'), ('area_dmu', 'm^2'), ('area_dv', 'm^2'), ('u_mean_zone', 'm'), ('u_mean_gamma1', 'm'),
            ('u_mean_gamma2', 'm'), ('force_gamma1', 'Pa'), ('smax_mean_gamma1', 'Pa'), ('smax_max_zone', 'Pa')]
    lines = ['### FreeFem++ peer (its rules: triangle centroids, vertex-connected components, P1 stress on Gamma_1)', '',
             '| run | triangles | unknowns | ' + ' | '.join('%s (%s)' % k for k in keys) + ' |', '|---' * (3 + len(keys)) + '|']
    for label, f in peers:
        lines.append('| %s | %s | %s | ' % (label, fmt(f['cells_mesh']), fmt(f['dofs'])) + ' | '.join(fmt(f.get(k)) for k, _ in keys) + ' |')
    return lines


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--out', required=True)
    ap.add_argument('--jobs', type=int, default=2)
    ap.add_argument('--only', default='uniform,local,dt')
    ap.add_argument('--t-final', type=float, default=4.0)
    ap.add_argument('--report-only', action='store_true')
    ap.add_argument('--peer', action='append', default=[], metavar='LABEL=DIR', help='a FreeFem++ peer output directory (../shared/peers/freefem/run.sh DIR -hmesh H -T 4) to tabulate beside')
    a = ap.parse_args()
    names = [n for n in a.only.split(',') if n]
    for n in names:
        if n not in SERIES:
            sys.exit('convergence.py: no series %r (uniform, local, dt)' % n)
    os.makedirs(a.out, exist_ok=True)
    logf = open(os.path.join(a.out, 'log.txt'), 'a')

    def log(msg):
        line = '%s %s' % (time.strftime('%H:%M:%S'), msg)
        print(line, file=sys.stderr, flush=True)
        logf.write(line + '\n')
        logf.flush()
    if not a.report_only:
        configs, seen = [], set()
        for n in names:
            for label, _, dt, opts in SERIES[n]:
                if label not in seen:
                    seen.add(label)
                    configs.append((label, dt, opts))
        # the cheapest first, the finest uniform mesh last
        cost = {'f1': 0, 'f1_dt0.005': 1, 'f0.7': 2, 'f0.5': 3, 'f0.5_foot0.000125': 4, 'f0.5_foot6.25e-05': 5, 'f1_dt0.0025': 6, 'f0.5_foot3.125e-05': 7, 'f0.35': 8}
        configs.sort(key=lambda c: cost.get(c[0], 9))
        with ThreadPoolExecutor(max_workers=a.jobs) as pool:
            for fut in [pool.submit(one_config, a.out, label, dt, opts, a.t_final, log) for label, dt, opts in configs]:
                fut.result()
    results = {}
    for n in names:
        for rule in RULES:
            rows = []
            for label, h, dt, _ in SERIES[n]:
                f = figures(run_dir(a.out, label, rule))
                if f:
                    rows.append((dt if n == 'dt' else h, f))
            results.setdefault(n, {})[rule] = rows
    json.dump(results, open(os.path.join(a.out, 'convergence.json'), 'w'), indent=1)
    md = ['# Convergence of the paper case\'s zone and rupture figures', '', 'Command: `tools/convergence.py --out %s --only %s --t-final %g`' % (a.out, a.only, a.t_final), '']
    for n in names:
        hname = 'dt (s)' if n == 'dt' else 'h at the foot (m)'
        for rule in RULES:
            rows = results[n][rule]
            if not rows:
                continue
            md += table('%s: zone' % n, rows, hname, ZONE_Q, rule) + ['']
            md += table('%s: rupture peaks over [t0, t_final]' % n, rows, hname, PEAK_Q, rule) + ['']
            exps = power_fit([h for h, _ in rows], [f.get('smax_max_zone') for _, f in rows])
            if n != 'dt' and exps is not None:
                md += ['Largest sigma_max in R_s ~ h^%.2f over this series (a corner singularity r^-a shows as h^-a).' % exps, '']
    # the singular exponent at the foot, from the finest run of each mesh series
    md += ['### sigma_max near the plaque foot (rupture snapshot at t = 3.25 s, rule mean)', '',
           '| run | h at the foot (m) | sigma_max at the foot node (Pa) | fitted a in sigma_max ~ r^-a | points | profile (r m: mean sigma_max Pa) |', '|---|---|---|---|---|---|']
    for n in names:
        if n == 'dt':
            continue
        for label, h, _, _ in SERIES[n]:
            cp = corner_profile(run_dir(a.out, label, 'mean'))
            if cp:
                results.setdefault('corner_profile', {})[label] = cp
                md.append('| %s | %s | %s | %s | %d | %s |' % (label, fmt(cp['h_foot']), fmt(cp['value_at_foot']), fmt(cp['exponent']), cp['points'],
                                                             ', '.join('%.2g: %.3g' % (x, y) for x, y, _ in cp['profile'])))
    md.append('')
    json.dump(results, open(os.path.join(a.out, 'convergence.json'), 'w'), indent=1)
    peers = []
    for spec in a.peer:
        label, _, d = spec.partition('=')
        f = peer_figures(d)
        if f is None:
            print('convergence.py: no peer results in %s' % d, file=sys.stderr)
        else:
            peers.append((label, f))
    if peers:
        md += peer_table(peers) + ['']
        results['peer'] = peers
        json.dump(results, open(os.path.join(a.out, 'convergence.json'), 'w'), indent=1)
    open(os.path.join(a.out, 'convergence.md'), 'w').write('\n'.join(md) + '\n')
    plot(a.out, results)
    print('\n'.join(md))


if __name__ == '__main__':
    main()
