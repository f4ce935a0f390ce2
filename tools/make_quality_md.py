#!/usr/bin/env python3
"""Regenerates the figures of docs/quality.md: builds the six libraries with `loco build` defaults, runs
`loco quality LIB CLIPS --loo` on each, and writes the results into the page: each library's table under its
"### " heading, its row of the leave-one-out table, and the SVG snapshots of every script on the CMU-16 and synthetic
libraries (docs/images/quality/; not Bandai, whose licence forbids sharing adaptations). Prose is left alone.

    python3 tools/make_quality_md.py [--tool build/test/tools/loco] [--mocap ../shared/mocap]

Needs the shared clips; takes a few minutes (the 42-clip Bandai "normal" library is most of it). Writes docs/quality.md
only when every library ran (a temporary file renamed over it), and the snapshots' folder only for the libraries that
have them.
"""
import argparse
import glob
import os
import re
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PAGE = os.path.join(ROOT, "docs", "quality.md")


def libraries(m):
    bandai = sorted(glob.glob(os.path.join(m, "bandai", "*.bvh")))
    cmu16 = sorted(glob.glob(os.path.join(m, "cmu16_retarget30", "*.bvh")))
    return [
        # key, heading in the page (also the leave-one-out row's label), clips to build from, raw clips, snapshots
        ("bandai", "Bandai, 10 clips", bandai, bandai, False),
        ("bandai9", "Bandai without walk-back, 9 clips", [f for f in bandai if "walk-back" not in f],
         [f for f in bandai if "walk-back" not in f], False),
        ("bandai_normal", 'Bandai "normal", 42 clips', sorted(glob.glob(os.path.join(m, "bandai_normal", "*.bvh"))),
         sorted(glob.glob(os.path.join(m, "bandai_normal", "*.bvh"))), False),
        ("cmu16", "CMU subject 16, 30 fps (library: 10 clips; baseline: all 11)", [f for f in cmu16 if "16_33" not in f],
         cmu16, True),
        ("cmu07", "CMU cgspeed subject 07, 4 straight walks", sorted(glob.glob(os.path.join(m, "cmu_cgspeed", "07_*.bvh"))),
         sorted(glob.glob(os.path.join(m, "cmu_cgspeed", "07_*.bvh"))), False),
        ("synthetic", "Synthetic walker (not motion capture)", None, None, True),
    ]


def run(cmd):
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if p.returncode != 0:
        sys.exit("make_quality_md: %s failed (exit %d):\n%s" % (" ".join(cmd[:3]) + " ...", p.returncode, p.stderr))
    return p.stdout


def tables(md):
    """The motion table's lines and the leave-one-out row of one `loco quality --table` file."""
    lines = md.splitlines()
    start = next(i for i, l in enumerate(lines) if l.startswith("| motion |"))
    end = next((i for i in range(start, len(lines)) if not lines[i].startswith("|")), len(lines))
    loo = [l for l in lines[end:] if l.startswith("| ") and re.match(r"\| \d+ \|", l)]
    return lines[start:end], loo[0] if loo else None


def replace_table_after(page, heading, table):
    h = page.index("\n### " + heading + "\n")
    start = page.index("\n| motion |", h) + 1
    end = start
    while end < len(page) and page.startswith("|", end):
        end = page.index("\n", end) + 1
    return page[:start] + "\n".join(table) + "\n" + page[end:]


LOO_LABELS = {"bandai": "Bandai, 10 clips", "bandai9": "Bandai without walk-back", "bandai_normal": 'Bandai "normal"',
              "cmu16": "CMU subject 16", "cmu07": "CMU cgspeed subject 07", "synthetic": "Synthetic walker"}


def replace_loo_row(page, key, row):
    cells = row.strip("|").split("|")  # samples, inside, blend, nearest, improvement
    pat = re.compile(r"^\| " + re.escape(LOO_LABELS[key]) + r"[^\n]*$", re.M)
    start = page.index("## Leave-one-out fidelity")
    m = pat.search(page, start)
    if not m:
        sys.exit("make_quality_md: no leave-one-out row for '%s' in docs/quality.md" % LOO_LABELS[key])
    first = m.group(0).split("|")[1].strip()
    new = "| " + first + " |" + "|".join(" %s " % c.strip() for c in cells) + "|"
    return page[:m.start()] + new + page[m.end():]


def snapshot_section(shots):
    out = ["<!-- snapshots: written by tools/make_quality_md.py -->", ""]
    for key, title, names in shots:
        out.append("**%s**" % title)
        out.append("")
        for n in names:
            out.append("![%s](images/quality/%s/%s.svg)" % (n, key, n))
        out.append("")
    out.append("<!-- end of snapshots -->")
    return "\n".join(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tool", default=os.path.join(ROOT, "build", "test", "tools", "loco"))
    ap.add_argument("--mocap", default=os.path.join(os.path.dirname(ROOT), "shared", "mocap"))
    a = ap.parse_args()
    if not os.access(a.tool, os.X_OK):
        sys.exit("make_quality_md: no loco tool at %s (build it: cmake --workflow --preset test, or --tool PATH)" % a.tool)
    if not os.path.isdir(a.mocap):
        sys.exit("make_quality_md: no mocap folder at %s (--mocap DIR)" % a.mocap)
    page = open(PAGE, encoding="utf-8").read()
    shots = []
    with tempfile.TemporaryDirectory() as work:
        for key, heading, build, raw, snapshots in libraries(a.mocap):
            t0 = time.time()
            print("make_quality_md: %s ..." % heading, file=sys.stderr, flush=True)
            table_md = os.path.join(work, key + ".md")
            svg = []
            if snapshots:
                d = os.path.join(ROOT, "docs", "images", "quality", key)
                os.makedirs(d, exist_ok=True)
                for old in glob.glob(os.path.join(d, "*.svg")):
                    os.remove(old)
                svg = ["--svg", d]
            if build is None:
                run([a.tool, "quality", "--synthetic", "--loo", "--table", table_md] + svg)
            else:
                if not build:
                    sys.exit("make_quality_md: no clips for %s under %s" % (heading, a.mocap))
                lib = os.path.join(work, key + ".loco")
                run([a.tool, "build", "-o", lib] + build)
                run([a.tool, "quality", lib] + raw + ["--loo", "--table", table_md] + svg)
            motion, loo = tables(open(table_md, encoding="utf-8").read())
            page = replace_table_after(page, heading, motion)
            if loo:
                page = replace_loo_row(page, key, loo)
            if snapshots:
                names = sorted(os.path.splitext(os.path.basename(f))[0]
                               for f in glob.glob(os.path.join(svg[1], "*.svg")))
                shots.append((key, heading, names))
            print("make_quality_md: %s done in %.0f s" % (heading, time.time() - t0), file=sys.stderr, flush=True)
    begin, end = "<!-- snapshots: written by tools/make_quality_md.py -->", "<!-- end of snapshots -->"
    if begin in page:
        page = page[:page.index(begin)] + snapshot_section(shots) + page[page.index(end) + len(end):]
    else:
        sys.exit("make_quality_md: docs/quality.md has no snapshot markers")
    tmp = PAGE + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(page)
    os.replace(tmp, PAGE)
    print("make_quality_md: wrote docs/quality.md", file=sys.stderr)


if __name__ == "__main__":
    main()
