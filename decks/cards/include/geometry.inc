$ include/geometry.inc - bulk data included by formats.bdf: grids 1-3, then
$ nested.inc (a relative INCLUDE, found next to this file) for the rest.
$ Grid 1, small field, with an end-of-line comment.
$       ID      CP      X1      X2      X3      CD
GRID    1       0       0.      0.      0.      0  $ root, on the springs
$ Grid 2, large field: GRID* and a *G2 line, four 16-column fields each;
$ X1 = 0.5 written as a double-precision 16-column value.
GRID*   2               0               5.000000000D-01 0.              *G2
*G2     0.              0
$ Grid 3, free field, with blanks around some values (they are ignored).
GRID, 3, , 1.0, 0., 0.
INCLUDE 'nested.inc'
