#!/usr/bin/env python3
"""The GR-1 flight by two routes: the seed's SOL 129 technique in standard
MSC/NASTRAN cards (gr1_cN_nolin.bdf: dummy RODs, NOLINs, MPC, TFs) against
rflex's rocket cards (gr1_cN_rk.bdf, RKTHRST ... RKMONIT).

For each configuration and monitor (the nose tip and the tail) it reads the
angle of attack in degrees

  NOLIN route: alpha = theta_y + theta_b_dot * xbar / V(t)
               from DECK.disp.csv (R2 of the monitor grid) and DECK.velo.csv
               (SPOINT 5100, theta_b, the rigid pitch angle of the masses'
               fitted line, whose rate drives the deck's pitch damping; in a
               deck without it, R2 of the grid nearest the centre of mass),
               xbar = x - x_cg (aft positive), V(t) of flight.csv by linear
               interpolation;
  RK route:    the NOSE and TAIL columns of DECK.aoa.csv (one row a step);

writes the NOLIN route's angles as gr1_cN_nolin.aoa.csv beside its results,
and reports the peak |alpha| and its time over 0-3 s and 0-6 s for both, the
relative difference of the peaks and the difference of the times. The
criterion is the issue's: peaks within 1 %, times within 1 ms. The exit
status is 1 when any comparison fails it (2 when a file is missing).

  compare.py [--nolin-dir D] [--rk-dir D] [--decks D] [--flight F] [C1 C2 ...]

Python 3 standard library only. The CSV contract is docs/output.md.
"""
import argparse
import bisect
import csv
import math
import os
import re
import sys

PEAK_TOL = 0.01  # relative
TIME_TOL = 1e-3  # s
WINDOWS = (3.0, 6.0)
LIMIT = 0.5  # deg: the decks' RKMONIT limit, the issue's
PITCH = "5100.S"  # the NOLIN deck's SPOINT theta_b (tools/gr1deck.c NL_PITCH)


def flight_speed(path):
    """V(t) of flight.csv, linear between its rows (and from the end rows beyond)."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    t = [float(r["t_s"]) for r in rows]
    v = [float(r["speed_m_s"]) for r in rows]

    def speed(x):
        k = min(max(bisect.bisect_right(t, x) - 1, 0), len(t) - 2)
        return v[k] + (v[k + 1] - v[k]) * (x - t[k]) / (t[k + 1] - t[k])

    return speed


def deck_geometry(path):
    """x_cg from the deck's header and the x of the rocket's grids (GRID cards
    below 1000, small field) of a gr1_cN_nolin.bdf."""
    xcg, grids = None, {}
    with open(path) as f:
        for line in f:
            m = re.match(r"\$.*centre of mass x = ([-+0-9.eE]+) m", line)
            if m and xcg is None:
                xcg = float(m.group(1))
            if line.startswith("GRID ") and not line.startswith("GRID*"):
                gid = int(line[8:16])
                if gid < 1000:
                    grids[gid] = float(line[24:32])
    if xcg is None or not grids:
        raise ValueError(f"{path}: no 'centre of mass x = ...' header or no GRID cards")
    return xcg, grids


def read_columns(path, names):
    with open(path, newline="") as f:
        r = csv.reader(f)
        head = next(r)
        idx = [head.index(n) for n in names]
        return [[float(row[i]) for i in idx] for row in r if row]


def nolin_alpha(deck, disp, velo, speed):
    """[(t, alpha_nose, alpha_tail)] in degrees, and the grids used."""
    xcg, grids = deck_geometry(deck)
    nose, tail = min(grids), max(grids)
    gcg = min(grids, key=lambda g: abs(grids[g] - xcg))
    d = read_columns(disp, ["time", f"{nose}.R2", f"{tail}.R2"])
    with open(velo) as f:
        rate = PITCH if PITCH in f.readline().strip().split(",") else f"{gcg}.R2"
    v = read_columns(velo, ["time", rate])
    if len(d) != len(v):
        raise ValueError(f"{disp} and {velo} have {len(d)} and {len(v)} rows")
    out = []
    for (t, thn, tht), (tv, w) in zip(d, v):
        V = speed(t)
        out.append((t, math.degrees(thn + w * (grids[nose] - xcg) / V),
                    math.degrees(tht + w * (grids[tail] - xcg) / V)))
    return out, (nose, tail, rate, xcg)


def rk_alpha(aoa):
    return [tuple(r) for r in read_columns(aoa, ["time", "NOSE", "TAIL"])]


def peak(hist, k, tend):
    """largest |alpha| of column k over 0 <= t <= tend, and its time; at tend
    itself alpha is interpolated between the rows around it"""
    best = (-1.0, 0.0)
    for row in hist:
        if row[0] <= tend + 1e-9 and abs(row[k]) > best[0]:
            best = (abs(row[k]), row[0])
    for r0, r1 in zip(hist, hist[1:]):
        if r0[0] < tend < r1[0]:
            a = abs(r0[k] + (r1[k] - r0[k]) * (tend - r0[0]) / (r1[0] - r0[0]))
            if a > best[0]:
                best = (a, tend)
            break
    return best


def cutoff(hist, k, limit):
    """the first time |alpha| of column k reaches limit, linear between the
    rows (as rflex cutoff interpolates it), or None"""
    for r0, r1 in zip(hist, hist[1:]):
        y0, y1 = abs(r0[k]), abs(r1[k])
        if y0 >= limit:
            return r0[0]
        if y1 >= limit:
            return r0[0] + (r1[0] - r0[0]) * (limit - y0) / (y1 - y0)
    return None


def compare(c, hn, hr, rows, cuts):
    """the rows of one configuration: bounded flights by their peaks over
    0-3 s and 0-6 s; a flight that reaches the limit (by either route) by its
    cut-off times and its peak over the window both routes share, 0 to the
    earlier cut-off: what follows a crossing is a diverging response, whose
    angles are no longer a property of the design to compare"""
    for k, mon in ((1, "NOSE"), (2, "TAIL")):
        tn, tr = cutoff(hn, k, LIMIT), cutoff(hr, k, LIMIT)
        if tn is None and tr is None:
            for tend in WINDOWS:
                pn, an = peak(hn, k, tend)
                pr, ar = peak(hr, k, tend)
                rel = (pn - pr) / pr if pr > 0 else float("inf")
                ok = abs(rel) <= PEAK_TOL and abs(an - ar) <= TIME_TOL + 1e-9
                # a run that stopped early has no peak over the whole window
                short = min(hn[-1][0], hr[-1][0]) < tend - 1e-9
                win = f"0-{tend:.0f} s" + (" (a run ends before it)" if short else "")
                rows.append((c, mon, win, pn, an, pr, ar, rel, an - ar, ok and not short))
            continue
        both = tn is not None and tr is not None
        cuts.append((c, mon, tn, tr, both and abs(tn - tr) <= TIME_TOL + 1e-9))
        tend = min(t for t in (tn, tr) if t is not None)
        pn, an = peak(hn, k, tend)
        pr, ar = peak(hr, k, tend)
        rel = (pn - pr) / pr if pr > 0 else float("inf")
        ok = abs(rel) <= PEAK_TOL and abs(an - ar) <= TIME_TOL + 1e-9
        rows.append((c, mon, f"0-{tend:.4f} s (cut-off)", pn, an, pr, ar, rel, an - ar, ok))


def fmt_t(t, unit=""):
    return f"{t:.4f}{unit}" if t is not None else "not reached"


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.normpath(os.path.join(here, "..", ".."))
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--nolin-dir", default=os.path.join(root, "build", "gr1_routes"))
    ap.add_argument("--rk-dir", default=os.path.join(root, "build", "gr1_routes"))
    ap.add_argument("--decks", default=os.path.join(root, "decks", "gr1"),
                    help="where gr1_cN_nolin.bdf are (for x_cg and the grids)")
    ap.add_argument("--flight", default=os.path.join(root, "decks", "gr1", "data", "flight.csv"))
    ap.add_argument("--summary", help="write config,result,what as CSV to this file")
    ap.add_argument("configs", nargs="*", default=["C1", "C2", "C3", "C4"])
    a = ap.parse_args()
    speed = flight_speed(a.flight)
    rows, cuts = [], []
    for c in a.configs:
        n = c.lower()
        deck = os.path.join(a.decks, f"gr1_{n}_nolin.bdf")
        disp = os.path.join(a.nolin_dir, f"gr1_{n}_nolin.disp.csv")
        velo = os.path.join(a.nolin_dir, f"gr1_{n}_nolin.velo.csv")
        aoa = os.path.join(a.rk_dir, f"gr1_{n}_rk.aoa.csv")
        for p in (deck, disp, velo, aoa):
            if not os.path.exists(p):
                print(f"compare.py: {p}: no such file", file=sys.stderr)
                return 2
        hn, (gn, gt, rate, xcg) = nolin_alpha(deck, disp, velo, speed)
        hr = rk_alpha(aoa)
        # the NOLIN route's angles in the form of the rocket cards' DECK.aoa.csv
        # (mach and q are not known to this deck's output: left blank)
        with open(os.path.join(a.nolin_dir, f"gr1_{n}_nolin.aoa.csv"), "w") as f:
            f.write("time,speed,mach,q,NOSE,TAIL\n")
            for t, an, at in hn:
                f.write(f"{t:.16e},{speed(t):.16e},,,{an:.16e},{at:.16e}\n")
        print(f"{c}: NOLIN route GRID {gn} (nose), {gt} (tail), pitch rate {rate} of its velo.csv "
              f"(x_cg = {xcg:.6f} m); {len(hn)} rows to {hn[-1][0]:g} s and {len(hr)} rows "
              f"to {hr[-1][0]:g} s")
        compare(c, hn, hr, rows, cuts)
    print()
    print("| config | monitor | window | NOLIN peak [deg] | at [s] | RK peak [deg] | at [s] "
          "| rel. diff | time diff [ms] | within 1 % and 1 ms |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for c, mon, win, pn, tn, pr, tr, rel, dt, ok in rows:
        print(f"| {c} | {mon} | {win} | {pn:.5f} | {tn:.4f} | {pr:.5f} | {tr:.4f} "
              f"| {100 * rel:+.2f} % | {1000 * dt:+.1f} | {'yes' if ok else 'NO'} |")
    if cuts:
        print()
        print(f"Cut-off: the first time |alpha| reaches the limit, {LIMIT} deg (interpolated "
              "between steps):")
        print()
        print("| config | monitor | NOLIN [s] | RK [s] | difference [ms] | within 1 ms |")
        print("|---|---|---|---|---|---|")
        for c, mon, tn, tr, ok in cuts:
            dt = f"{1000 * (tn - tr):+.1f}" if tn is not None and tr is not None else ""
            print(f"| {c} | {mon} | {fmt_t(tn)} | {fmt_t(tr)} | {dt} | {'yes' if ok else 'NO'} |")
    nall = len(rows) + len(cuts)
    fails = sum(not r[-1] for r in rows) + sum(not r[-1] for r in cuts)
    print()
    print(f"{nall - fails} of {nall} comparisons within the criterion")
    print()
    print("| config | flight | result |")
    print("|---|---|---|")
    summary = []
    for c in a.configs:
        ok = all(r[-1] for r in rows if r[0] == c) and all(r[-1] for r in cuts if r[0] == c)
        cc = [r for r in cuts if r[0] == c]
        if cc:
            what = "reaches the limit: " + "; ".join(
                f"{mon} at {fmt_t(tn, ' s')} (NOLIN) and {fmt_t(tr, ' s')} (RK)" for _, mon, tn, tr, _ in cc)
        else:
            big = max((r for r in rows if r[0] == c), key=lambda r: r[3])
            what = f"bounded: largest {big[3]:.4f} and {big[5]:.4f} deg ({big[1]})"
        res = "pass" if ok else "FAIL"
        summary.append((c, res, what))
        print(f"| {c} | {what} | {res} |")
    if a.summary:
        with open(a.summary, "w") as f:
            f.write("config,result,what\n")
            for c, res, what in summary:
                f.write(f"{c},{res},\"{what}\"\n")
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
