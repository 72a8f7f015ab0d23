#!/usr/bin/env python3
"""Pick at most CAP corpus files by greedy set cover over a libFuzzer merge control file.

Make the control file with `-set_cover_merge=1` (its FT lines then list every feature of a
file, not only the new ones), seeds first:

    T=program
    mkdir -p /tmp/min/out /tmp/min/seeds && mv corpus/$T/seed-* /tmp/min/seeds/
    target/x86_64-unknown-linux-gnu/release/$T -set_cover_merge=1 -use_counters=0 \
        -max_len=4096 -merge_control_file=/tmp/min/mcf /tmp/min/out /tmp/min/seeds corpus/$T
    python3 scripts/select_corpus.py /tmp/min/mcf 300 > /tmp/min/chosen.txt

Files named seed-* are always kept; then the file adding the most new features (the smaller
on a tie) until CAP files or nothing new. Prints the chosen paths, one a line; the coverage
reached goes to stderr.
"""
import os
import sys


def main():
    mcf, cap = sys.argv[1], int(sys.argv[2])
    lines = open(mcf).read().split("\n")
    n = int(lines[0])
    files = lines[2 : 2 + n]
    ft = {}
    for line in lines[2 + n :]:
        p = line.split()
        if p and p[0] == "FT":
            ft[int(p[1])] = set(map(int, p[2:]))
    every = set().union(*ft.values())
    chosen = [i for i, f in enumerate(files) if os.path.basename(f).startswith("seed-")]
    have = set().union(*(ft.get(i, set()) for i in chosen))
    rest = [i for i in ft if i not in chosen]
    while len(chosen) < cap:
        best, gain = None, 0
        for i in rest:
            g = len(ft[i] - have)
            if g > gain or (
                g == gain and g > 0 and os.path.getsize(files[i]) < os.path.getsize(files[best])
            ):
                best, gain = i, g
        if best is None:
            break
        chosen.append(best)
        have |= ft[best]
        rest.remove(best)
    print(f"{len(chosen)} files, {len(have)} of {len(every)} features", file=sys.stderr)
    for i in chosen:
        print(files[i])


if __name__ == "__main__":
    main()
