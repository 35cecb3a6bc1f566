$ include/loads.inc - constraints and loads of formats.bdf (included through
$ a quoted path split over two lines).
$ SPC set 1: grid 1 held in T1, T2, R1, R3 (T3 and R2 are on springs); the
$ brace anchor grid 6 clamped.
$       SID     G       C       D
SPC     1       1       1246    0.
spc1    1       123456  6
$ Set 1: 50 N down at the tip (F = -.5E2 along +z).
$       SID     G       CID     F       N1      N2      N3
FORCE   1       5       0       -.5E2   0.      0.      1.
$ Set 2: 100 N.m about basic y at mid-span.
MOMENT  2       3       0       100.    0.      1.      0.
$ Set 10 = 1.0 * (1.0 * set 1 + 0.5 * set 2).
$       SID     S       S1      L1      S2      L2
LOAD    10      1.      1.      1       .5      2
