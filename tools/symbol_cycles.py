#!/usr/bin/env python3
"""The file-level call graph of the built objects, from `nm`, and its cycles.

    symbol_cycles.py OBJ...        e.g. build/core/*.o build/server/*.o

An edge A -> B means that A's object uses a global symbol that B's defines.
Prints every strongly connected component of more than one file (a cycle:
those files cannot be understood, tested or replaced one at a time) with
the symbols that close it, and exits 1 if there is any.
"""
import collections
import os
import subprocess
import sys


def symbols(obj):
    out = subprocess.run(["nm", "-g", obj], capture_output=True, text=True, check=True).stdout
    defined, used = set(), set()
    for line in out.splitlines():
        parts = line.split()
        if len(parts) == 2 and parts[0] == "U":
            used.add(parts[1])
        elif len(parts) == 3 and parts[1] in "TDBRVWC":
            defined.add(parts[2])
    return defined, used


def sccs(nodes, edges):
    index, low, on, stack, out = {}, {}, set(), [], []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in edges[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            out.append(comp)

    sys.setrecursionlimit(10000)
    for v in nodes:
        if v not in index:
            visit(v)
    return out


def main():
    objs = sys.argv[1:]
    name = {o: os.path.relpath(o).replace("build/", "", 1).replace(".o", ".c") for o in objs}
    owner, uses = {}, {}
    for o in objs:
        d, u = symbols(o)
        uses[o] = u
        for s in d:
            owner[s] = o
    edges = collections.defaultdict(set)
    via = collections.defaultdict(set)
    for o in objs:
        for s in uses[o]:
            t = owner.get(s)
            if t and t != o:
                edges[o].add(t)
                via[(o, t)].add(s)
    cycles = [c for c in sccs(objs, edges) if len(c) > 1]
    for c in cycles:
        print("cycle: " + ", ".join(sorted(name[x] for x in c)))
        for a in sorted(c):
            for b in sorted(edges[a] & set(c)):
                print("   %s -> %s: %s" % (name[a], name[b], ", ".join(sorted(via[(a, b)])[:6])))
    print("%d objects, %d edges, %d cycles" % (len(objs), sum(map(len, edges.values())), len(cycles)))
    return 1 if cycles else 0


if __name__ == "__main__":
    sys.exit(main())
