#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Worst-case stack depth of a gate image from GCC's -fcallgraph-info=su call graphs (.ci files).

Usage: stack_depth.py ROOT [ROOT...] -- CI_FILE...
Depth(f) = own frame (static, from -fstack-usage data in the .ci) + the deepest callee. Indirect
calls (the gate's only ones are virtual calls through hal::Hal, whose one implementation in the
flight image is BoardHal, and the flash driver's watchdog-kick callback) are resolved to the
deepest of those candidates. Library functions without a frame in our graphs (memcpy, memset,
__aeabi_*) are charged a fixed EXTERNAL_BYTES each. Recursion or a dynamic frame is an error
(exit 1). Prints the worst path from each root.
"""
import re
import sys

EXTERNAL_BYTES = 32  # newlib-nano memcpy/memset and libgcc helpers use well under this

node_re = re.compile(r'^node: \{ title: "([^"]+)" label: "([^"]*)"')
edge_re = re.compile(r'^edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"')


def main(argv):
    sep = argv.index("--")
    roots, files = argv[1:sep], argv[sep + 1:]
    frames, labels, edges = {}, {}, {}
    for path in files:
        with open(path, encoding="utf-8", errors="replace") as f:
            for line in f:
                m = node_re.match(line)
                if m:
                    title, label = m.group(1), m.group(2)
                    b = re.search(r"\\n(\d+) bytes \((\w+)\)", label)
                    if b:
                        if b.group(2) != "static":
                            print(f"error: {title} has a {b.group(2)} stack frame")
                            return 1
                        frames[title] = max(frames.get(title, 0), int(b.group(1)))
                    labels.setdefault(title, label.split("\\n")[0])
                    continue
                m = edge_re.match(line)
                if m:
                    edges.setdefault(m.group(1), set()).add(m.group(2))
    indirect = [t for t, l in labels.items()
                if t in frames and (l.startswith("virtual ") and "BoardHal" in l or "4kickEv" in t)]
    memo, active = {}, set()

    def depth(fn):
        if fn in memo:
            return memo[fn]
        if fn in active:
            raise RecursionError(fn)
        if fn == "__indirect_call":
            # Context-dependent (not memoised): a BoardHal method's own indirect call (the
            # flash driver's kick callback) cannot re-enter the HAL, so active candidates drop.
            best, path = 0, []
            for c in indirect:
                if c not in active:
                    d, p = depth(c)
                    if d > best:
                        best, path = d, p
            return best, [(fn, 0)] + path
        active.add(fn)
        callees = sorted(edges.get(fn, ()))
        own = frames.get(fn, EXTERNAL_BYTES)
        best, path = 0, []
        for c in callees:
            d, p = depth(c)
            if d > best:
                best, path = d, p
        active.discard(fn)
        memo[fn] = (own + best, [(fn, own)] + path)
        return memo[fn]

    try:
        for r in roots:
            total, path = depth(r)
            print(f"worst stack from {r}: {total} bytes")
            for fn, own in path:
                print(f"  {own:5d}  {labels.get(fn, fn)}")
    except RecursionError as e:
        print(f"error: recursion through {e}")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
