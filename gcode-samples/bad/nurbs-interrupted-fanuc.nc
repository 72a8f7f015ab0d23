; expect: 14:1: error[nurbs-interrupted]
%
O2001 (BAD)
G21 G90 G17
G00 X0. Y0. Z0.
G05 P10000
G06.2 X0. Y0. Z0. K0. F1000. P4
X10. Y5. Z0. K0.
X20. Y10. Z0. K0.
X30. Y5. Z0. K0.
K1.
K1.
K1.
G01 X0. Y0.
G05 P0
M30
%
