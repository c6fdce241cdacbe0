#!/usr/bin/python3
"""Wall time per step of two builds of stenofsi, side by side on this machine: each case run
by build A and build B in alternation, REPEATS times, the median and the minimum of each
build's per-step times (summary.json wall_time_s.per_step) printed with their ratios (the
minimum is the least disturbed by other load on the machine), the assembly and
factorization parts, and whether the runs'
series agree (largest relative difference of any series.csv value, relative to its column).

usage: tools/compare_builds.py EXE_A EXE_B [REPEATS] [CASE-SUBSTRING] [-- OPTIONS_FOR_B...]
  e.g. git worktree add ../old COMMIT && (cd ../old && tools/build.sh build) &&
       tools/compare_builds.py ../old/build/stenofsi build/stenofsi 3 '' -- -newton_max_setup_calls 1
Each build runs with its own defaults; options after -- go to build B only (above: exact
Newton, to compare with a build from before the kept factorization became the default)."""
import csv
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CASES = [('paper, t_final 0.3 s', ['cases/paper.opts', '-t_final', '0.3']),
         ('paper with zone and rupture from 0.2 s', ['cases/paper.opts', '-t_final', '0.3', '-zone_t0', '0.2']),
         ('Turek-Hron FSI1', ['cases/turek_hron_fsi1.opts']),
         ('soft wall, partitioned', ['cases/paper_soft_wall.opts', '-scheme', 'partitioned'])]


def one(exe, args, out, extra):
    cmd = [exe] + [os.path.join(ROOT, a) if a.startswith('cases/') else a for a in args] + list(extra) + ['-quiet', '-output_dir', out]
    t0 = time.time()
    subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT)
    s = json.load(open(os.path.join(out, 'summary.json')))
    rows = list(csv.DictReader(open(os.path.join(out, 'series.csv'))))
    w = s['wall_time_s']
    n = max(s['steps'], 1)
    return (w['per_step'], w['assembly'] / n, w['factorization'] / n), time.time() - t0, rows


def worst_difference(a, b):
    worst = 0.0
    for col in a[0]:
        if col == 'step_time_s':
            continue
        try:
            va = [float(r[col]) for r in a if r[col] != '']
            vb = [float(r[col]) for r in b if r[col] != '']
        except ValueError:
            continue
        scale = max([abs(x) for x in va + vb] or [0.0])
        if scale > 0 and len(va) == len(vb):
            worst = max(worst, max(abs(x - y) for x, y in zip(va, vb)) / scale)
    return worst


def main():
    argv, b_options = (sys.argv[:sys.argv.index('--')], sys.argv[sys.argv.index('--') + 1:]) if '--' in sys.argv else (sys.argv, [])
    exe_a, exe_b = os.path.abspath(argv[1]), os.path.abspath(argv[2])
    repeats = int(argv[3]) if len(argv) > 3 else 3
    only = argv[4] if len(argv) > 4 else ''
    print('A = %s\nB = %s %s\n%d runs each, alternating; s/step median (min); assembly and factorization s/step, medians\n' % (exe_a, exe_b, ' '.join(b_options), repeats))
    print('| case | A s/step | B s/step | B/A median | B/A min | A assembly | B assembly | A factorization | B factorization | max rel diff |')
    print('|---|---|---|---|---|---|---|---|---|---|')
    with tempfile.TemporaryDirectory() as tmp:
        for name, args in CASES:
            if only and only not in name:
                continue
            ta, tb, rows = [], [], {}
            for k in range(repeats):
                for tag, exe, acc, extra in (('a', exe_a, ta, []), ('b', exe_b, tb, b_options)):
                    t, _, rows[tag] = one(exe, args, os.path.join(tmp, '%s%d' % (tag, k)), extra)
                    acc.append(t)
            med = lambda acc, i: statistics.median(x[i] for x in acc)
            low = lambda acc, i: min(x[i] for x in acc)
            print('| %s | %.4f (%.4f) | %.4f (%.4f) | %.3f | %.3f | %.4f | %.4f | %.4f | %.4f | %.2e |' % (name, med(ta, 0), low(ta, 0), med(tb, 0), low(tb, 0), med(tb, 0) / med(ta, 0), low(tb, 0) / low(ta, 0),
                                                                                       med(ta, 1), med(tb, 1), med(ta, 2), med(tb, 2), worst_difference(rows['a'], rows['b'])), flush=True)


if __name__ == '__main__':
    main()
