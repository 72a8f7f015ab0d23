%
O2000 (FANUC-SUBPROGRAMS)
(Fanuc subprograms: M98 P L calls of O2001 and O2002 after the main program's M30,)
(a packed P repeat count, a nested call, #1 shared with the subprograms, M99 returns.)
G21 G90 G17 G94
G0 Z5.
G0 X10. Y10.
#1 = 0
M98 P2001 L4
G0 X10. Y40.
M98 P32001
G0 Z5.
M30
O2001 (ONE HOLE, THEN 15 MM ALONG X)
G1 Z-2. F300.
G0 Z2.
M98 P2002
G91 G0 X15.
G90
#1 = [#1+1]
M99
O2002 (A 2 MM SQUARE AT THE BOTTOM OF THE HOLE)
G91 G1 Z-2.5 F200.
X1. Y1.
X-2.
Y-2.
X2.
Y1.
X-1.
G0 Z2.5
G90
M99
%
