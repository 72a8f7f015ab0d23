; expect: 12:1: error[nurbs-knot-decreasing]
%
O2001 (BAD)
G21 G90 G17
G00 X0. Y0. Z0.
G05 P10000
G06.2 X0. Y0. Z0. K0. F1000. P4
X10. Y5. Z0. K0.
X20. Y10. Z0. K0.
X30. Y5. Z0. K0.
X40. Y0. Z0. K2.
X50. Y5. Z0. K1.
K3.
K3.
K3.
K3.
G05 P0
M30
%
