#!/usr/bin/env python3
"""Writes docs/performance.md from the benchmarks' JSON output (Python 3 standard library only).

Two steps:
  collect  runs the benchmarks of one or more build trees in alternating rounds (every job once, then every job
           again, and so on) and stores each job's JSON output under RESULTS/round<N>/, with RESULTS/machine.json
           (CPU, cores, memory, kernel, compiler, each build's flags, the load average before and after every job).
  render   reads RESULTS and writes the page: medians over the rounds of each job's figures, the ratios to CGAL and
           the targets. The page holds nothing typed by hand but the prose in this script.

Jobs (only those whose programs exist are run):
  peers    bench/peers/loco_peers_{o2,native} of the first build (loco against CGAL, --json)
  gbench   every bench/loco_bench_* of every build (--benchmark_format=json; --gbench-filter narrows the programs)
  step     `loco bench-step LIB --threads T` of every build for each --library LIB and each thread count
  offline  `loco build --synthetic` of every build (wall and CPU seconds of the whole command)

Example (the bench preset, an -O2 build for generic x86-64 and an -O2 build with the bench preset's -march):
  cmake --workflow --preset bench
  cmake -S . -B build/bench-o2 -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS_RELEASE=-O2 -DNDEBUG" \\
        -DLOCO_BUILD_TESTS=OFF -DLOCO_BUILD_EXAMPLES=OFF && cmake --build build/bench-o2 -j1
  cmake -S . -B build/bench-o2n -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS_RELEASE=-O2 -DNDEBUG -march=native" \\
        -DLOCO_BUILD_TESTS=OFF -DLOCO_BUILD_EXAMPLES=OFF && cmake --build build/bench-o2n -j1 --target loco_tool
  bench/make_performance_md.py collect --build build/bench --build build/bench-o2 --build build/bench-o2n \\
        --rounds 5 --library cmu16.loco --results build/perf-results
  bench/make_performance_md.py render --results build/perf-results -o docs/performance.md
"""

import argparse
import datetime
import json
import os
import platform
import re
import resource
import tempfile
import statistics
import subprocess
import sys
import time

# --------------------------------------------------------------------------------------------------------- collect


def read_text(path, default=""):
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            return f.read()
    except OSError:
        return default


def load_average():
    parts = read_text("/proc/loadavg", "0 0 0").split()
    return [float(x) for x in parts[:3]]


def cmake_cache(build):
    cache = {}
    for line in read_text(os.path.join(build, "CMakeCache.txt")).splitlines():
        m = re.match(r"^([A-Za-z_0-9]+):[A-Z]+=(.*)$", line)
        if m:
            cache[m.group(1)] = m.group(2)
    return cache


def build_info(build):
    c = cmake_cache(build)
    bt = c.get("CMAKE_BUILD_TYPE", "")
    flags = " ".join(x for x in (c.get("CMAKE_CXX_FLAGS", ""), c.get("CMAKE_CXX_FLAGS_" + bt.upper(), "")) if x)
    compiler = c.get("CMAKE_CXX_COMPILER", "c++")
    try:
        version = subprocess.run([compiler, "--version"], capture_output=True, text=True).stdout.splitlines()[0]
    except (OSError, IndexError):
        version = compiler
    return {"dir": build, "build_type": bt, "flags": flags.strip(), "compiler": version}


def machine_info():
    cpu = ""
    for line in read_text("/proc/cpuinfo").splitlines():
        if line.startswith("model name"):
            cpu = line.split(":", 1)[1].strip()
            break
    flags = ""
    for line in read_text("/proc/cpuinfo").splitlines():
        if line.startswith("flags"):
            flags = line
            break
    isa = [x for x in ("avx512f", "avx2", "fma", "avx", "sse4_2") if re.search(r"\b" + x + r"\b", flags)]
    mem = ""
    m = re.search(r"MemTotal:\s+(\d+) kB", read_text("/proc/meminfo"))
    if m:
        mem = "%.0f GB" % (int(m.group(1)) / 1048576)
    return {
        "cpu": cpu or platform.processor(),
        "isa": isa,
        "logical_cpus": os.cpu_count(),
        "memory": mem,
        "kernel": platform.system() + " " + platform.release(),
        "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
    }


def jobs_for(args):
    jobs = []
    first = args.build[0]
    for variant in ("o2", "native"):
        exe = os.path.join(first, "bench", "peers", variant, "loco_peers_" + variant)
        if os.access(exe, os.X_OK) and "peers" in args.jobs:
            cmd = [exe, "--reps", str(args.peer_reps)] + (["--skip-1e6"] if args.skip_1e6 else [])
            jobs.append({"name": "peers_" + variant, "kind": "peers", "build": first, "cmd": cmd, "json_arg": True})
    for b, build in enumerate(args.build):
        tag = os.path.basename(os.path.normpath(build))
        bench_dir = os.path.join(build, "bench")
        if "gbench" in args.jobs and os.path.isdir(bench_dir):
            for exe in sorted(os.listdir(bench_dir)):
                path = os.path.join(bench_dir, exe)
                if not exe.startswith("loco_bench_") or not os.access(path, os.X_OK) or os.path.isdir(path):
                    continue
                if args.gbench_filter and not re.search(args.gbench_filter, exe):
                    continue
                cmd = [path, "--benchmark_format=json", "--benchmark_min_time=%g" % args.min_time]
                jobs.append({"name": "%s@%s" % (exe[len("loco_bench_"):], tag), "kind": "gbench", "build": build, "cmd": cmd})
        tool = os.path.join(build, "tools", "loco")
        if "step" in args.jobs and os.access(tool, os.X_OK):
            for lib in args.library:
                for t in args.threads:
                    cmd = [tool, "bench-step", lib, "--agents", str(args.agents), "--steps", str(args.steps), "--threads", str(t)]
                    name = "step_%s_t%d@%s" % (os.path.splitext(os.path.basename(lib))[0], t, tag)
                    jobs.append({"name": name, "kind": "step", "build": build, "cmd": cmd})
        if "offline" in args.jobs and os.access(tool, os.X_OK):
            out = os.path.join(tempfile.gettempdir(), "make_performance_md_%d.loco" % os.getpid())
            jobs.append({"name": "offline@%s" % tag, "kind": "offline", "build": build,
                         "cmd": [tool, "build", "--synthetic", "-o", out]})
    return jobs


def collect(args):
    jobs = jobs_for(args)
    if not jobs:
        sys.exit("make_performance_md: no benchmark program found in " + ", ".join(args.build))
    os.makedirs(args.results, exist_ok=True)
    info = {"machine": machine_info(), "builds": {os.path.basename(os.path.normpath(b)): build_info(b) for b in args.build},
            "rounds": args.rounds, "jobs": [], "loads": []}
    old_path = os.path.join(args.results, "machine.json")
    old = json.loads(read_text(old_path)) if args.update and os.path.exists(old_path) else None
    for r in range(1, args.rounds + 1):
        out_dir = os.path.join(args.results, "round%d" % r)
        os.makedirs(out_dir, exist_ok=True)
        for job in jobs:
            before = load_average()
            out_file = os.path.join(out_dir, job["name"] + ".json")
            cmd = list(job["cmd"]) + (["--json", out_file] if job.get("json_arg") else [])
            print("[round %d/%d, load %.2f] %s" % (r, args.rounds, before[0], " ".join(cmd)), flush=True)
            t0 = time.time()
            cpu0 = resource.getrusage(resource.RUSAGE_CHILDREN)
            p = subprocess.run(cmd, capture_output=True, text=True)
            cpu1 = resource.getrusage(resource.RUSAGE_CHILDREN)
            if p.returncode != 0:
                sys.stderr.write(p.stdout + p.stderr)
                sys.exit("make_performance_md: %s failed (exit %d)" % (job["name"], p.returncode))
            if job["kind"] == "offline":
                with open(out_file, "w", encoding="utf-8") as f:
                    json.dump({"wall_s": time.time() - t0, "cpu_s": (cpu1.ru_utime - cpu0.ru_utime) + (cpu1.ru_stime - cpu0.ru_stime)}, f)
            elif not job.get("json_arg"):
                with open(out_file, "w", encoding="utf-8") as f:
                    f.write(p.stdout)
            elif job["kind"] == "peers":
                print(p.stdout, end="")
            info["loads"].append({"round": r, "job": job["name"], "before": before, "after": load_average(),
                                  "seconds": round(time.time() - t0, 1)})
    info["jobs"] = [{"name": j["name"], "kind": j["kind"], "build": os.path.basename(os.path.normpath(j["build"])),
                     "command": " ".join(j["cmd"])} for j in jobs]
    if old:  # --update: these jobs replace their earlier results, the others stay
        names = {j["name"] for j in info["jobs"]}
        info["jobs"] = [j for j in old["jobs"] if j["name"] not in names] + info["jobs"]
        info["loads"] = [x for x in old["loads"] if x["job"] not in names] + info["loads"]
        info["builds"] = dict(old["builds"], **info["builds"])
        info["machine"]["date"] = old["machine"]["date"] + " and " + info["machine"]["date"]
        info["rounds"] = min(old["rounds"], args.rounds)
    with open(os.path.join(args.results, "machine.json"), "w", encoding="utf-8") as f:
        json.dump(info, f, indent=1)
    print("wrote", args.results)


# ---------------------------------------------------------------------------------------------------------- render


def median(xs):
    return statistics.median(xs) if xs else float("nan")


def load_rounds(results, name):
    """The JSON of job `name` in every round, in round order."""
    out = []
    for d in sorted(os.listdir(results), key=lambda s: int(s[5:]) if s[5:].isdigit() else 0):
        path = os.path.join(results, d, name + ".json")
        if d.startswith("round") and os.path.exists(path):
            text = read_text(path).strip()
            if text:
                out.append(json.loads(text.splitlines()[-1] if text.startswith("{\"library\"") else text))
    return out


def fmt_seconds(s):
    if s >= 1:
        return "%.2f s" % s
    if s >= 1e-3:
        return "%.2f ms" % (s * 1e3)
    return "%.1f µs" % (s * 1e6)


def fmt_ns(ns):
    if ns >= 1e6:
        return "%.2f ms" % (ns / 1e6)
    if ns >= 1e4:
        return "%.1f µs" % (ns / 1e3)
    return "%.1f ns" % ns if ns < 100 else "%.0f ns" % ns


def fmt_rate(x):
    if x >= 1e9:
        return "%.2f G/s" % (x / 1e9)
    if x >= 1e6:
        return "%.2f M/s" % (x / 1e6)
    if x >= 1e3:
        return "%.1f k/s" % (x / 1e3)
    return "%.1f /s" % x


SET_NAMES = {"library68": "68 library-shaped", "uniform1e3": "1e3 uniform", "uniform1e5": "1e5 uniform",
             "uniform1e6": "1e6 uniform", "grid10": "10 × 10 × 10 grid"}
CASE_NAMES = {("build", "-"): "build", ("locate_hinted", "drift"): "locate + weights, drift, previous cell",
              ("locate_hinted", "random"): "locate + weights, random, previous cell",
              ("locate_cold", "random"): "locate + weights, random, cold"}


def peers_table(runs):
    """runs: the peers JSON of every round. Medians of each round's median; ratio range over the rounds."""
    lines = ["| case | points | loco | CGAL | CGAL / loco (range over rounds) | target |", "|---|---|---|---|---|---|"]
    missed = []
    for i, row in enumerate(runs[0]["rows"]):
        lo = [median(r["rows"][i]["loco"]) for r in runs]
        cg = [median(r["rows"][i]["cgal"]) for r in runs]
        ratios = [c / l for c, l in zip(cg, lo)]
        ratio = median(cg) / median(lo)
        fmt = fmt_seconds if row["unit"] == "s" else fmt_ns
        target = row.get("target", "")
        if target:
            goal = 2.0 if target == "x2" else 1.0
            verdict = "≥ ×%g: %s" % (goal, "met" if ratio >= goal else "**missed**")
            if ratio < goal:
                missed.append("%s, %s" % (CASE_NAMES.get((row["kind"], row["queries"]), row["kind"]), SET_NAMES.get(row["set"], row["set"])))
        else:
            verdict = "—"
        lines.append("| %s | %s | %s | %s | ×%.2f (%.2f–%.2f) | %s |" % (
            CASE_NAMES.get((row["kind"], row["queries"]), row["kind"]), SET_NAMES.get(row["set"], row["set"]),
            fmt(median(lo)), fmt(median(cg)), ratio, min(ratios), max(ratios), verdict))
    return lines, missed


STANDARD_KEYS = {"name", "family_index", "per_family_instance_index", "run_name", "run_type", "repetitions",
                 "repetition_index", "threads", "iterations", "real_time", "cpu_time", "time_unit", "items_per_second",
                 "label", "aggregate_name", "aggregate_unit"}


def fmt_counter(k, v):
    if k == "label":
        return str(v)
    if k == "bytes_per_second":
        return "%.0f MB/s" % (v / 1e6)
    if float(v).is_integer() and abs(v) < 1e9:
        return "%s %d" % (k, v)
    return "%s %.3g" % (k, v)


def gbench_rows(runs):
    """Google Benchmark JSON of every round -> [(name, real_ns, cpu_ns, items/s, counters)] medians over rounds."""
    by_name = {}
    order = []
    for run in runs:
        for b in run.get("benchmarks", []):
            if b.get("run_type", "iteration") != "iteration":
                continue
            scale = {"ns": 1, "us": 1e3, "ms": 1e6, "s": 1e9}[b.get("time_unit", "ns")]
            name = b["name"]
            if name not in by_name:
                by_name[name] = []
                order.append(name)
            extra = {k: v for k, v in b.items() if k not in STANDARD_KEYS and isinstance(v, (int, float))}
            if "label" in b:
                extra["label"] = b["label"]
            by_name[name].append((b["real_time"] * scale, b["cpu_time"] * scale, b.get("items_per_second"), extra))
    rows = []
    for name in order:
        v = by_name[name]
        items = [x[2] for x in v if x[2] is not None]
        counters = {}
        for k in v[0][3]:
            counters[k] = v[0][3][k] if k == "label" else median([x[3][k] for x in v if k in x[3]])
        rows.append((name, median([x[0] for x in v]), median([x[1] for x in v]), median(items) if items else None, counters, len(v)))
    return rows


def gbench_table(rows, time_col="cpu"):
    lines = ["| benchmark | %s time | items/s | other |" % ("wall" if time_col == "real" else "CPU"), "|---|---|---|---|"]
    for name, real, cpu, items, counters, _ in rows:
        other = ", ".join(fmt_counter(k, v) for k, v in counters.items())
        lines.append("| `%s` | %s | %s | %s |" % (name, fmt_ns(real if time_col == "real" else cpu),
                                                  fmt_rate(items) if items else "—", other or "—"))
    return lines


def crowd_table(rows):
    """bm_crowd rows (ArgNames agents/dofs/k/interval/threads) -> throughput and speed-up over one thread."""
    parsed = {}
    for name, real, cpu, items, counters, n in rows:
        args = dict(re.findall(r"(\w+):(\d+)", name))
        if "threads" not in args:
            continue
        key = (int(args["agents"]), int(args["dofs"]), int(args["k"]), int(args["interval"]))
        parsed.setdefault(key, {})[int(args["threads"])] = (items, cpu / key[0])
    lines = ["| agents | DOFs | K | pose interval | threads | agent-steps/s (wall) | speed-up over 1 thread (wall) | CPU per agent-step | per core |",
             "|---|---|---|---|---|---|---|---|---|"]
    speedups = []
    for key in parsed:
        for t in sorted(parsed[key]):
            rate, cpu_ns = parsed[key][t]
            one = parsed[key].get(1, (None,))[0]
            sp = "×%.2f" % (rate / one) if one and t > 1 else "—"
            if one and t > 1:
                speedups.append((key, t, rate / one))
            lines.append("| %d | %d | %d | %d | %d | %s | %s | %s | %s |" % (key + (t, fmt_rate(rate), sp, fmt_ns(cpu_ns), fmt_rate(1e9 / cpu_ns))))
    return lines, speedups


def render(args):
    info = json.loads(read_text(os.path.join(args.results, "machine.json")))
    m = info["machine"]
    order = list(info["builds"])
    jobs = sorted(info["jobs"], key=lambda j: order.index(j["build"]) if j["build"] in order else len(order))
    rounds = info["rounds"]
    loads = [x["before"][0] for x in info["loads"]] + [x["after"][0] for x in info["loads"]]
    out = []
    w = out.append
    w("# Performance")
    w("")
    w("<!-- Generated by bench/make_performance_md.py from the JSON of `make_performance_md.py collect`; do not edit by")
    w("     hand: rerun the two commands at the end of this page. -->")
    w("")
    w("Figures of the code as it is, written by `bench/make_performance_md.py` from the benchmarks' JSON output. Every")
    w("benchmark ran %d times in alternating rounds (every program once, then every program again, and so on);" % rounds)
    w("a figure is the median over the rounds of the program's own figure (Google Benchmark: its CPU time, or wall time")
    w("where threads are involved; the peer benchmark: the median of its own alternating repetitions, CPU time of its")
    w("thread). The machine is shared with other work, so figures move with its load (below): compare figures within")
    w("a table, and rerun the commands on your machine for yours.")
    w("")
    w("## Building and running the benchmarks")
    w("")
    w("`bench/` has one Google Benchmark program per kernel (`bench/bench_<kernel>.cpp` → `loco_bench_<kernel>`) and")
    w("`bench/peers/`, loco against CGAL (built when CGAL is installed; Debian `libcgal-dev`). The `bench` preset builds")
    w("them with `-O3 -DNDEBUG -march=native` (the peer programs: one at `-O2`, one at `-O3 -march=native`), and")
    w("`cmake --workflow --preset bench` also runs the peer comparison once and prints its ratios. Any library file can")
    w("also be timed with the tool (`loco bench-step`, `loco bench-locate`: [tool](tool.md#measures-and-timings)). For a")
    w("comparison of two builds, run their programs alternately in the same session, as `collect` does.")
    w("")
    w("## Machine")
    w("")
    w("| | |")
    w("|---|---|")
    w("| CPU | %s (%s logical CPUs; %s) |" % (m["cpu"], m["logical_cpus"], ", ".join(m["isa"]) or "—"))
    w("| memory, kernel | %s, %s |" % (m["memory"], m["kernel"]))
    dates = m["date"].split(" and ")
    w("| measured | %s |" % (dates[0] if len(dates) == 1 else "%s to %s" % (dates[0], dates[-1].split(" ", 1)[1])))
    if loads:
        w("| 1-minute load average around the runs | median %.2f, range %.2f–%.2f |" % (median(loads), min(loads), max(loads)))
    for tag, b in info["builds"].items():
        w("| build `%s` | %s, `%s` (%s) |" % (tag, b["compiler"], b["flags"] or "(none)", b["build_type"]))
    w("")

    peers = [j for j in jobs if j["kind"] == "peers"]
    w("## Control space")
    w("")
    w("Delaunay construction and point location with barycentric weights, loco against CGAL's")
    w("`Delaunay_triangulation_3` (exact predicates, inexact constructions) in the same program, on the same point")
    w("sets and query streams from one generator (`bench/peers/`): the 68-point set has the shape of a motion library's")
    w("velocity samples; the others are uniform in the unit cube and the 10 × 10 × 10 integer grid. \"drift\" queries")
    w("move by about 0.5 % of the diagonal per query (a joystick), \"random\" ones are uniform; all lie inside the hull.")
    w("\"previous cell\" starts each walk from the last answer; \"cold\" starts from each library's own default (loco: its")
    w("jump grid; CGAL: its infinite cell). The program checks, before timing, that both find every query inside with")
    w("weights that reconstruct it (and the same cell on the uniform sets). CGAL / loco > 1: loco is faster.")
    w("")
    for j in peers:
        runs = load_rounds(args.results, j["name"])
        if not runs:
            continue
        w("### %s, `%s`" % ("-O2, generic x86-64" if runs[0]["variant"] == "o2" else "-O3 -march=native (bench preset)", runs[0]["flags"]))
        w("")
        w("loco and %s, both built with these flags by %s." % (runs[0]["peer"], ("GCC " if runs[0]["compiler"][:1].isdigit() else "") + runs[0]["compiler"].split(" (")[0]))
        w("")
        lines, missed = peers_table(runs)
        out.extend(lines)
        w("")
        w("Targets missed: %s." % ("; ".join(missed) if missed else "none"))
        w("")
    if peers:
        w("For random inputs loco's construction spends its time in the conflict search (about half, memory-bound from")
        w("1e5 points on), the linking of new cells, the walks, the new cells and the jump grid; for the library shape,")
        w("in the in-sphere tests, half of them in the exact and symbolic stages of nearly cospherical samples.")
        w("")
    for j in jobs:
        if j["kind"] == "gbench" and re.match(r"(locate|triangulation)@", j["name"]):
            runs = load_rounds(args.results, j["name"])
            if runs:
                w("`%s` (loco only; more streams, e.g. queries outside the hull clamped to it):" % j["command"].split()[0].split("/")[-1])
                w("")
                out.extend(gbench_table(gbench_rows(runs)))
                w("")

    w("## Controller step and crowd")
    w("")
    w("A full step = input filter, location from the previous cell, weights, T_d and phase, fused blend, closed-form")
    w("root and residual, channel scatter; the foot lock is off. `loco::crowd` steps many agents sharing one library;")
    w("with threads, its agents are split by `crowd::partition` over the crowd example's std::thread pool")
    w("(`examples/crowd/frame_pool.hpp`, one fork-join per frame), and the poses are bit for bit those of one thread.")
    w("")
    for j in jobs:
        if j["kind"] == "gbench" and j["name"].startswith("crowd@"):
            runs = load_rounds(args.results, j["name"])
            if not runs:
                continue
            b = info["builds"].get(j["build"], {})
            w("`bench/bench_crowd.cpp`, build `%s` (`%s`), random libraries of 27 samples, drifting inputs:" % (j["build"], b.get("flags", "")))
            w("")
            lines, speedups = crowd_table(gbench_rows(runs))
            out.extend(lines)
            w("")
            for key, t, s in speedups:
                if key[0] == 10000 and key[3] == 1 and t == 2:
                    w("Speed-up on %d threads at 10 000 agents, (%d DOFs, K = %d): ×%.2f (target ≥ ×1.8: %s)." % (
                        t, key[1], key[2], s, "met" if s >= 1.8 else "**missed**"))
            w("")
        elif j["kind"] == "gbench" and j["name"].startswith("controller@"):
            if "-march" not in info["builds"].get(j["build"], {}).get("flags", ""):
                w("In a build for generic x86-64 (SSE2, no FMA) the (60, 8) blend kernel is at the SSE2 floor:")
                w("4 · 64 · 17 = 4 352 multiply-adds (60 channels padded to 64 columns), 1 088 four-wide multiplies and")
                w("adds; the kernel uses Eigen packets, so an AVX or AVX-512 build runs it 8 or 16 wide.")
                w("")
            runs = load_rounds(args.results, j["name"])
            if runs:
                b = info["builds"].get(j["build"], {})
                w("`bench/bench_controller.cpp`, build `%s` (`%s`):" % (j["build"], b.get("flags", "")))
                w("")
                out.extend(gbench_table(gbench_rows(runs)))
                w("")
    steps = [j for j in jobs if j["kind"] == "step"]
    if steps:
        w("`loco bench-step` on real libraries, float, foot lock off: agent-steps per second of wall time (the speed-up")
        w("needs as many idle cores as threads) and the CPU time of all threads per agent-step, which gives the")
        w("throughput per busy core whatever the load%s:" % ((" (" + args.library_note + ")") if args.library_note else ""))
        w("")
        w("| library | build | flags | DOFs | K | agents | threads | agent-steps/s (wall) | speed-up (wall) | CPU per agent-step | per core |")
        w("|---|---|---|---|---|---|---|---|---|---|---|")
        single = {}
        per_core = {}
        for j in steps:
            runs = load_rounds(args.results, j["name"])
            if not runs:
                continue
            rate = median([r["agent_steps_per_second"] for r in runs])
            r0 = runs[0]
            key = (r0["library"], j["build"])
            if r0["threads"] == 1:
                single[key] = rate
            sp = "×%.2f" % (rate / single[key]) if r0["threads"] > 1 and key in single else "—"
            cpu = [r["cpu_ns_per_agent_step_median"] for r in runs if "cpu_ns_per_agent_step_median" in r]
            cpu_ns = median(cpu) if cpu else None
            w("| %s | `%s` | `%s` | %d | %d | %d | %d | %s | %s | %s | %s |" % (
                os.path.basename(r0["library"]), j["build"], info["builds"].get(j["build"], {}).get("flags", ""), r0["dofs"],
                r0["harmonics"], r0["agents"], r0["threads"], fmt_rate(rate), sp, fmt_ns(cpu_ns) if cpu_ns else "—",
                fmt_rate(1e9 / cpu_ns) if cpu_ns else "—"))
            if r0["threads"] == 1 and cpu_ns:
                flags = info["builds"].get(j["build"], {}).get("flags", "")
                per_core[(os.path.basename(r0["library"]), j["build"])] = (cpu_ns, flags)
        w("")
        # The step targets, one thread: >= 3 M agent-steps/s per core in the -O2 builds, and an -O2 build within
        # 10 % of the -O3 build of the same instruction set (-march).
        def level(flags):
            m = re.search(r"-O(\d)", flags)
            return m.group(1) if m else ""

        def isa(flags):
            return " ".join(x for x in flags.split() if x.startswith("-m"))

        for (lib, build), (ns, flags) in sorted(per_core.items()):
            if level(flags) != "2":
                continue
            w("- `%s`, build `%s` (`%s`), one thread: %s per core (target ≥ 3 M agent-steps/s: %s)." % (
                lib, build, flags, fmt_rate(1e9 / ns), "met" if 1e9 / ns >= 3e6 else "**missed**"))
            for (lib3, build3), (ns3, flags3) in sorted(per_core.items()):
                if lib3 == lib and level(flags3) == "3" and isa(flags3) == isa(flags):
                    w("  Against build `%s` (`%s`): %s against %s per agent-step, -O2 / -O3 = %.2f (target ≤ 1.10: %s)." % (
                        build3, flags3, fmt_ns(ns), fmt_ns(ns3), ns / ns3, "met" if ns / ns3 <= 1.10 else "**missed**"))
        w("")

    offline = [j for j in jobs if j["kind"] == "offline"]
    if offline:
        w("## Offline build")
        w("")
        w("`loco build --synthetic`: generating and building the 68 synthetic clips, the forward kinematics of every frame")
        w("included (the whole command: loading, building, writing the library):")
        w("")
        w("| build | wall | CPU |")
        w("|---|---|---|")
        for j in offline:
            runs = load_rounds(args.results, j["name"])
            if runs:
                w("| `%s` | %.2f s | %.2f s |" % (j["build"], median([r["wall_s"] for r in runs]), median([r["cpu_s"] for r in runs])))
        w("")

    def kernel_tables(selected):
        for j in selected:
            runs = load_rounds(args.results, j["name"])
            if runs:
                b = info["builds"].get(j["build"], {})
                w("`bench/bench_%s.cpp`, build `%s` (`%s`):" % (j["name"].split("@")[0], j["build"], b.get("flags", "")))
                w("")
                out.extend(gbench_table(gbench_rows(runs)))
                w("")

    lock = [j for j in jobs if j["kind"] == "gbench" and j["name"].startswith("foot_lock@")]
    if lock:
        w("## Foot lock")
        w("")
        w("`step/*/plain` is a controller step with the lock off, `step/*/with_foot_lock` the same step with it on. What a")
        w("locked frame costs is one long dependent chain — the leg's sines and cosines, nine dependent elementary")
        w("rotations, the IK's square roots and divisions, the Euler stage's atan2 — rather than the number of its")
        w("instructions ([how it is computed](foot-lock.md#how-it-is-computed)).")
        w("")
        kernel_tables(lock)
    other = [j for j in jobs if j["kind"] == "gbench" and not re.match(r"(locate|triangulation|crowd|controller|foot_lock)@", j["name"])]
    if other:
        w("## Signals, kinematics, BVH and planning")
        w("")
        w("BVH parse and write, forward kinematics per frame, Fourier evaluation per DOF, one full `plan_goal` solve:")
        w("")
        kernel_tables(other)

    w("## Reproducing this page")
    w("")
    w("```sh")
    w("cmake --workflow --preset bench      # builds everything, then runs bench/peers once (prints the ratios)")
    w("bench/make_performance_md.py collect --build build/bench [--build OTHER_BUILD] [--library LIB.loco] \\")
    w("      --rounds %d --results RESULTS" % rounds)
    w("bench/make_performance_md.py render --results RESULTS -o docs/performance.md")
    w("```")
    w("")
    w("The jobs of this run, each run once per round:")
    w("")
    w("```sh")
    for j in jobs:
        w(j["command"])
    w("```")
    text = "\n".join(out) + "\n"
    if args.output == "-":
        sys.stdout.write(text)
    else:
        with open(args.output, "w", encoding="utf-8") as f:
            f.write(text)
        print("wrote", args.output)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="command", required=True)
    c = sub.add_parser("collect", help="run the benchmarks in alternating rounds, store their JSON")
    c.add_argument("--build", action="append", required=True, help="a build tree (repeatable; the first one runs bench/peers)")
    c.add_argument("--results", required=True, help="folder for the JSON")
    c.add_argument("--rounds", type=int, default=5)
    c.add_argument("--update", action="store_true", help="keep the results of the jobs not run this time")
    c.add_argument("--jobs", default="peers,gbench,step,offline", help="comma-separated subset of peers,gbench,step,offline")
    c.add_argument("--gbench-filter", default="", help="regular expression on the loco_bench_* program names")
    c.add_argument("--min-time", type=float, default=0.2, help="Google Benchmark --benchmark_min_time")
    c.add_argument("--peer-reps", type=int, default=7)
    c.add_argument("--skip-1e6", action="store_true", help="peers: no 1e6-point build")
    c.add_argument("--library", action="append", default=[], help="library file for `loco bench-step` (repeatable)")
    c.add_argument("--threads", type=lambda s: [int(x) for x in s.split(",")], default=[1, 2])
    c.add_argument("--agents", type=int, default=10000)
    c.add_argument("--steps", type=int, default=140)
    r = sub.add_parser("render", help="write the page from stored JSON")
    r.add_argument("--results", required=True)
    r.add_argument("-o", "--output", default="docs/performance.md")
    r.add_argument("--library-note", default="", help="how the libraries given to bench-step were made (one sentence)")
    args = ap.parse_args()
    if args.command == "collect":
        args.jobs = set(args.jobs.split(","))
        collect(args)
    else:
        render(args)


if __name__ == "__main__":
    main()
