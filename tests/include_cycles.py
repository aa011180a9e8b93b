#!/usr/bin/env python3
"""Circles among the components of core/ (a component: a .h and its .cpp, or a lone .h/.cpp),
part of the layering check (layering_check.cmake). Component A depends on B when any file of A
includes B's header. A circle (A needs B, B needs A, directly or through others) is printed as
"circle: core/x/a -> core/y/b -> core/x/a", one a line; exit 0 either way (the caller decides).
Usage: include_cycles.py SOURCE_DIR"""
import os
import re
import sys

root = sys.argv[1]
include = re.compile(r'^\s*#\s*include\s*"(core/[^"]+)\.(h|hpp)"')
deps = {}
for base, _, files in os.walk(os.path.join(root, "core")):
    for name in sorted(files):
        stem, ext = os.path.splitext(name)
        if ext not in (".h", ".cpp"):
            continue
        comp = os.path.relpath(os.path.join(base, stem), root)
        deps.setdefault(comp, set())
        with open(os.path.join(base, name), encoding="utf-8", errors="replace") as f:
            for line in f:
                m = include.match(line)
                if m and m.group(1) != comp:
                    deps[comp].add(m.group(1))

# Tarjan's strongly connected components; each one of more than one component is a circle.
index, low, on_stack, stack, sccs, counter = {}, {}, set(), [], [], [0]
sys.setrecursionlimit(10000)


def visit(v):
    index[v] = low[v] = counter[0]
    counter[0] += 1
    stack.append(v)
    on_stack.add(v)
    for w in sorted(deps.get(v, ())):
        if w not in deps:
            continue
        if w not in index:
            visit(w)
            low[v] = min(low[v], low[w])
        elif w in on_stack:
            low[v] = min(low[v], index[w])
    if low[v] == index[v]:
        scc = []
        while True:
            w = stack.pop()
            on_stack.discard(w)
            scc.append(w)
            if w == v:
                break
        if len(scc) > 1:
            sccs.append(sorted(scc))


for v in sorted(deps):
    if v not in index:
        visit(v)


def path(scc):
    # One circle through the component's members: from the first back to it.
    members, start = set(scc), scc[0]
    prev, frontier = {start: None}, [start]
    while frontier:
        nxt = []
        for v in frontier:
            for w in sorted(deps[v]):
                if w == start:
                    out = [start]
                    while v is not None:
                        out.append(v)
                        v = prev[v]
                    return list(reversed(out))
                if w in members and w not in prev:
                    prev[w] = v
                    nxt.append(w)
        frontier = nxt
    return scc


for scc in sccs:
    print("circle: " + " -> ".join(path(scc)))
print("components: %d" % len(deps), file=sys.stderr)
