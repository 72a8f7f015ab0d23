#!/usr/bin/env python3
"""List corpus files that carry text of external (e.g. GPL) G-code.

    python3 scripts/external_overlap.py EXTERNAL_DIR OWN_SEEDS_DIR CORPUS_DIR

A file is listed when any 32-byte run of it occurs in a file under EXTERNAL_DIR and not in
OWN_SEEDS_DIR. Runs of at most two distinct byte values (`----`, `0000`, `****`, which
libFuzzer inserts by itself) do not count. Delete the listed files before committing.
"""
import os
import sys

W = 32


def windows(data):
    return {data[i : i + W] for i in range(max(0, len(data) - W + 1))}


def main():
    ext_dir, own_dir, corpus_dir = sys.argv[1:4]
    ext = set()
    for root, _, names in os.walk(ext_dir):
        for name in names:
            ext |= windows(open(os.path.join(root, name), "rb").read())
    own = set()
    for root, _, names in os.walk(own_dir):
        for name in names:
            own |= windows(open(os.path.join(root, name), "rb").read())
    foreign = {w for w in ext - own if len(set(w)) > 2}
    names = sorted(os.listdir(corpus_dir))
    listed = 0
    for name in names:
        d = open(os.path.join(corpus_dir, name), "rb").read()
        if any(d[i : i + W] in foreign for i in range(max(0, len(d) - W + 1))):
            print(name)
            listed += 1
    print(f"{listed} of {len(names)} files carry external text", file=sys.stderr)


if __name__ == "__main__":
    main()
