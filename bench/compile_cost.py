#!/usr/bin/env python3
"""CPU seconds (user + sys) of compiling translation units alone, with the flags of a build's
compile_commands.json (docs/performance.md, "Build time"). CPU time, not wall time, so that a
shared machine disturbs it less.

  bench/compile_cost.py BUILD_DIR GROUP [--sample N] [--seed S] [--pch-compare]

GROUP is the top-level folder of the units (tests, src, bench, apps). --sample draws N units
at random (seeded); --pch-compare compiles each unit twice, with the build's precompiled
header and without it (the -include and -Winvalid-pch flags removed), and prints both.
"""
import argparse
import json
import random
import resource
import shlex
import subprocess
import sys


def cpu_seconds(args, cwd):
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run(args, cwd=cwd, check=True, stderr=subprocess.DEVNULL)
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build")
    ap.add_argument("group")
    ap.add_argument("--sample", type=int, default=0)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--pch-compare", action="store_true")
    a = ap.parse_args()
    cc = json.load(open(a.build + "/compile_commands.json"))
    units = [e for e in cc if ("/" + a.group + "/") in e["file"] and "cmake_pch" not in e["file"]
             and "precompiled.cpp" not in e["file"]]
    if not units:
        sys.exit("compile_cost: no units under '%s' in %s/compile_commands.json" % (a.group, a.build))
    if a.sample:
        random.seed(a.seed)
        units = random.sample(units, min(a.sample, len(units)))
    total_with = total_without = 0.0
    for e in units:
        args = shlex.split(e["command"])
        while not (args[0].endswith("c++") or args[0].endswith("g++") or args[0].endswith("clang++")):
            args = args[1:]  # the ccache launcher
        args[args.index("-o") + 1] = "/dev/null"
        t = cpu_seconds(args, e["directory"])
        total_with += t
        name = e["file"]
        if a.pch_compare:
            plain, k = [], 0
            while k < len(args):
                if args[k] == "-Winvalid-pch":
                    k += 1
                    continue
                if args[k] == "-include":
                    k += 2
                    continue
                plain.append(args[k])
                k += 1
            u = cpu_seconds(plain, e["directory"])
            total_without += u
            print("%-60s pch %6.2f  no-pch %6.2f" % (name, t, u), flush=True)
        else:
            print("%7.2f %s" % (t, name), flush=True)
    n = len(units)
    if a.pch_compare:
        print("units %d: CPU s with pch %.1f, without %.1f, ratio %.3f" % (n, total_with, total_without,
                                                                          total_with / total_without))
    else:
        print("units %d: CPU s %.1f, mean %.2f" % (n, total_with, total_with / n))


if __name__ == "__main__":
    main()
