; expect: 6:1: error[nurbs-order]
%
O2002 (BAD)
G21 G90 G17 G93
G00 X0. Y0. Z0.
G06.2 X0. Y0. Z0. K0. F1. P4
X10. Y5. Z0. K0.
X20. Y10. Z0. K0.
X30. Y5. Z0. K0.
K1.
K1.
K1.
K1.
G94
M30
%
