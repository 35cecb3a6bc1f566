$ include/nested.inc - included by include/geometry.inc (two levels down
$ from formats.bdf).
$ CORD2R 5: the basic axes moved up to z = 0.5 m (origin A, B on +z, C in
$ the x-z plane), small field with an explicit +C5 marker.
$       CID     RID     A1      A2      A3      B1      B2      B3
CORD2R  5       0       0.      0.      .5      0.      0.      1.5     +C5
$       C1      C2      C3
+C5     1.      0.      .5
$ Grid 4, free-field large format: GRID* plus four values, then "*," and four
$ more (X3, CD, PS, SEID).
GRID*,4,,1.5,0.
*,0.,0,,
$ Grid 5 with TAB characters; the blank CP is two TABs in a row.
GRID	5		2.0	0.	0.
$ Grid 6, lower case, located in CORD2R 5: basic (0, 0, 0.5), the brace anchor.
$       ID      CP      X1      X2      X3
grid    6       5       0.      0.      0.
