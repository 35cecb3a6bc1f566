#!/usr/bin/env python3
"""Writes the SOL 129 validation decks of this folder (run once; the decks are
committed, so make validate needs no Python). Units: L = 1 m, EI = 1 N m^2,
m = 1 kg/m (E = 1e7, I = 1e-7, A = 1e-3, rho = 1000), planar motion in x-y."""

def beam(n, L, x0, s, grids_tic=None):
    s += ["MAT1,1,1.+7,3.846154+6,,1000.", "PBEAM,1,1,1.-3,1.-7,1.-7,,2.-7"]
    for i in range(n + 1):
        s.append("GRID,%d,,%.15f,0.,0." % (i + 1, x0 + L * i / n))
    for i in range(n):
        s.append("CBEAM,%d,1,%d,%d,0.,0.,1." % (i + 1, i + 1, i + 2))

def head(title, nsteps, dt, no, sets, extra=""):
    return ["SOL 129", "CEND", "TITLE = " + title, "TSTEPNL = 1", "DLOAD = 1", "SPC = 1", "IC = 1",
            "SET 1 = " + sets, "DISPLACEMENT = 1", "BEGIN BULK", "PARAM,LGDISP,1", "PARAM,NDAMP,0.",
            "TSTEPNL,1,%d,%s,%d,,,,,\n,1.-4,1.-6,1.-10" % (nsteps, dt, no)] + ([extra] if extra else [])

def write(name, s):
    open(name, "w").write("\n".join(s) + "\nENDDATA\n")

n = 40
# Beck's column: cantilever, tip load along the last element's chord (from grid
# n+1 towards grid n), ramped on over 0.5 s; a perturbation in the shape
# v = 1e-6 (x/L)^2 at rest. p_cr = 20.051 EI/L^2 (benchmarks.md section 2).
for tag, p in (("lo", 0.99 * 20.051), ("hi", 1.01 * 20.051)):
    s = head("Beck column, follower tip load %.4f EI/L^2 (%s 1%%)" % (p, "-" if tag == "lo" else "+"),
             2400, "0.005", 4, "%d" % (n + 1))
    beam(n, 1.0, 0.0, s)
    s += ["SPC1,1,123456,1", "SPC1,1,345,2,THRU,%d" % (n + 1),
          "FORCE1,5,%d,%.6f,%d,%d" % (n + 1, p, n + 1, n), "TLOAD1,1,5,,,7",
          "TABLED1,7\n,0.,0.,0.5,1.,100.,1.,ENDT"]
    for i in range(1, n + 1):
        x = i / n
        s += ["TIC,1,%d,2,%.10e,0." % (i + 1, 1e-6 * x * x), "TIC,1,%d,6,%.10e,0." % (i + 1, 2e-6 * x)]
    write("beck_%s.bdf" % tag, [l.replace("e-0", "-") for l in s])
# The free-free uniform missile under a follower end thrust at its tail (grid 1,
# towards grid 2): p_cr = 109.69 EI/L^2. Perturbation v = 1e-6 ((x - L/2)^2 - L^2/12).
for tag, p in (("lo", 0.98 * 109.69), ("hi", 1.02 * 109.69)):
    s = head("free-free missile, follower thrust %.3f EI/L^2 (%s 2%%)" % (p, "-" if tag == "lo" else "+"),
             6000, "0.0025", 4, "1,%d,%d" % (n // 2 + 1, n + 1))
    beam(n, 1.0, 0.0, s)
    s += ["SPC1,1,345,1,THRU,%d" % (n + 1), "FORCE1,5,1,%.6f,1,2" % p, "TLOAD1,1,5,,,7",
          "TABLED1,7\n,0.,0.,0.5,1.,100.,1.,ENDT"]
    for i in range(n + 1):
        x = i / n
        s += ["TIC,1,%d,2,%.10e,0." % (i + 1, 1e-6 * ((x - 0.5) ** 2 - 1 / 12)),
              "TIC,1,%d,6,%.10e,0." % (i + 1, 2e-6 * (x - 0.5))]
    write("missile_%s.bdf" % tag, [l.replace("e-0", "-") for l in s])
