#!/usr/bin/env python3
"""Suites at scale (docs/performance.md, "Suites at scale"): time, peak memory and report size
of one suite of 500 and one of 5,000 small cases on this machine, the 5,000 as 4 shards on one
shared cache then `valo merge`, a merge of 100 shards, and the time headless Chromium takes to
paint each report's summary.

    bench/suite_scale.py --valo build/release/app/valo [--cases 500,5000] [--repeat 3] [--work DIR]

Needs VALO_DATA_PATH to find the shared meshes (as every valo run). Prints one JSON object.
The 5,000-case suite is the 500-case one with ten sizes instead of one: the same scenes, ten
times the cases and ten times the references, so its time should be ten times as long and its
peak memory the same.
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

DATA = Path(__file__).resolve().parent.parent / "data"
SCENES = ["thesis-sphere", "thesis-sphere-matte", "thesis-sphere-rot06", "thesis-sphere-rot12", "multi-object",
          "meshes", "mixed"]
GATES = {"same": "interior.p999<1e-4,flip.mean<0.001", "exact": "interior.rmse<0.15,flip.mean<0.2"}


def suite(cases):
    """A suite of 504 cases per size: 7 scenes x 3 techniques x 2 lighting models x 6
    tessellations x 2 references; `cases` // 500 sizes, each of 64x48 pixels within 4%, so that
    a case costs the same in every suite."""
    sizes = ["64x48", "65x48", "64x49", "66x48", "64x50", "63x48", "64x47", "62x48", "65x47", "63x49"]
    sizes = sizes[:max(1, cases // 500)]
    return {"name": f"scale-{cases}", "frames": 1,
            "defaults": {"techniques": ["flat", "gouraud", "phong"], "lighting": ["phong", "blinn-phong"],
                         "tessellations": [8, 12, 16, 24, 32, 48], "sizes": sizes, "against": ["exact", "same"],
                         "gates": GATES},
            "scenes": [{"scene": str(DATA / "scenes" / f"{s}.json")} for s in SCENES]}


def run(argv):
    """Runs argv; returns (exit code, seconds, peak resident MiB)."""
    start = time.perf_counter()
    child = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(child.pid, 0)
    seconds = time.perf_counter() - start
    code = os.waitstatus_to_exitcode(status)
    if code not in (0, 1):
        sys.exit(f"{' '.join(map(str, argv))}: exit {code}: {child.stderr.read().decode()[-2000:]}")
    return code, seconds, usage.ru_maxrss / 1024


def size_mib(path):
    return sum(f.stat().st_size for f in Path(path).rglob("*") if f.is_file()) / 2**20


def chromium(page, profile):
    """The report opened in headless Chromium (real time, no virtual time budget): the
    milliseconds from navigation to the painted summary and to the page ready (table, plots and
    the first case shown), as the page records them on <html> (data-summary-ms, data-ready-ms),
    its error count, and the wall time of the whole Chromium process. The median of three loads."""
    loads = []
    for _ in range(3):
        start = time.perf_counter()
        out = subprocess.run(
            ["/usr/bin/chromium", "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
             "--disable-background-networking", "--disable-component-update", "--disable-sync",
             f"--user-data-dir={profile}", "--dump-dom", page.absolute().as_uri()],
            capture_output=True, text=True, timeout=600).stdout
        wall = time.perf_counter() - start
        head = out[:out.find("<head>")]
        found = {k: re.search(rf'data-{k}="([\d.]+)"', head) for k in ("summary-ms", "ready-ms", "errors")}
        loads.append({"summary_ms": float(found["summary-ms"].group(1)) if found["summary-ms"] else None,
                      "ready_ms": float(found["ready-ms"].group(1)) if found["ready-ms"] else None,
                      "errors": int(found["errors"].group(1)) if found["errors"] else None,
                      "process_s": round(wall, 2)})
    loads.sort(key=lambda x: x["process_s"])
    return loads[1]


def measure(valo, work, cases, repeat):
    """The suite run `repeat` times from an empty cache: the median time and peak memory."""
    name = f"scale-{cases}"
    (work / f"{name}.json").write_text(json.dumps(suite(cases)))
    out, row = work / name, {"cases": cases}
    runs = []
    for _ in range(repeat):
        shutil.rmtree(work / f"{name}-cache", ignore_errors=True)
        shutil.rmtree(out, ignore_errors=True)
        runs.append(run([valo, "suite", work / f"{name}.json", "-o", out, "-q", "--cache", work / f"{name}-cache"]))
    row["seconds_each"] = [round(r[1], 2) for r in runs]
    row["peak_mib_each"] = [round(r[2], 1) for r in runs]
    row["seconds"] = sorted(r[1] for r in runs)[len(runs) // 2]
    row["peak_mib"] = sorted(r[2] for r in runs)[len(runs) // 2]
    row["report_mib"] = round(size_mib(out / "report"), 2)
    row["results_mib"] = round((out / "results.json").stat().st_size / 2**20, 2)
    row["chromium"] = chromium(out / "report" / "index.html", work / "profile")
    return row


def shards(valo, work, cases, count, label):
    """`count` shards of the suite, one after another on one shared cache (warm from the
    unsharded run: what is left is the shards' own work), then their merge."""
    name = f"scale-{cases}"
    row = {"cases": cases, "shards": count, "shard_seconds": [], "shard_peak_mib": []}
    outs = []
    for k in range(1, count + 1):
        outs.append(work / f"{label}-{k}")
        _, seconds, peak = run([valo, "suite", work / f"{name}.json", "-o", outs[-1], "-q", "--shard", f"{k}/{count}",
                                "--cache", work / f"{name}-cache"])
        row["shard_seconds"].append(round(seconds, 2))
        row["shard_peak_mib"].append(round(peak, 1))
    _, row["merge_seconds"], row["merge_peak_mib"] = run([valo, "merge", *outs, "-o", work / f"{label}-merged"])
    for o in outs:
        shutil.rmtree(o)
    return row


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--valo", required=True)
    parser.add_argument("--cases", default="500,5000")
    parser.add_argument("--work", help="scratch folder (default: a temporary one, removed)")
    parser.add_argument("--merge-shards", type=int, default=100, help="shards of the largest suite to merge")
    parser.add_argument("--repeat", type=int, default=3, help="runs of each suite (the median is quoted)")
    args = parser.parse_args()
    work = Path(args.work or tempfile.mkdtemp(prefix="valo-scale-"))
    if work.exists():  # every run starts with an empty cache
        shutil.rmtree(work)
    work.mkdir(parents=True)
    valo = Path(args.valo).absolute()
    counts = [int(c) for c in args.cases.split(",")]
    result = {"runs": [], "shards": []}
    for n in counts:
        result["runs"].append(measure(valo, work, n, args.repeat))
        print(json.dumps(result["runs"][-1]), file=sys.stderr)
    largest = counts[-1]
    for count in (4, args.merge_shards):
        result["shards"].append(shards(valo, work, largest, count, f"shards{count}"))
        print(json.dumps(result["shards"][-1]), file=sys.stderr)
    if len(counts) > 1:
        small, large = result["runs"][0], result["runs"][-1]
        result["time_ratio"] = round(large["seconds"] / small["seconds"], 2)
        result["peak_ratio"] = round(large["peak_mib"] / small["peak_mib"], 2)
        result["cases_ratio"] = large["cases"] / small["cases"]
    print(json.dumps(result, indent=2))
    if not args.work:
        shutil.rmtree(work)


if __name__ == "__main__":
    main()
