#!/usr/bin/env python3
"""Runs the examples of examples/distributed/ as each engine would, on a small suite.

Each example is parsed (PyYAML for the GitHub Actions workflow and the Kubernetes manifest; the
Slurm scripts run under a stand-in `sbatch` that executes an array's tasks with the variables
Slurm sets), and its valo commands run with the environment the engine would give each shard.
Then, for every engine: the shards' results cover every case of the unsharded run exactly once,
each shard says it is K of N as the engine numbered it, and the merged results equal the
unsharded run (statuses, failures and metrics).

usage: run_distributed_examples.py VALO SOURCE_DIR SCRATCH SUITE
Prints one line per engine; exits 1 with the reason on the first mismatch.
"""
import glob
import json
import os
import re
import subprocess
import sys

import yaml

valo, source, scratch, suite = sys.argv[1:5]
examples = os.path.join(source, "examples", "distributed")
valo_dir = os.path.dirname(os.path.abspath(valo))


def fail(message):
    print(message)
    sys.exit(1)


# What an engine sets to number shards: none may leak from the machine running this test.
SHARD_VARIABLES = ["VALO_SHARD", "VALO_SHARD_COUNT", "CI_NODE_INDEX", "CI_NODE_TOTAL", "BUILDKITE_PARALLEL_JOB",
                   "BUILDKITE_PARALLEL_JOB_COUNT", "JOB_COMPLETION_INDEX", "SLURM_ARRAY_TASK_ID",
                   "SLURM_ARRAY_TASK_MIN", "SLURM_ARRAY_TASK_MAX", "SLURM_ARRAY_TASK_COUNT", "SLURM_ARRAY_TASK_STEP"]
for name in SHARD_VARIABLES:
    os.environ.pop(name, None)


def run(command, env, cwd):
    full = dict(os.environ)
    full.update(env)
    result = subprocess.run(command, env=full, cwd=cwd, capture_output=True, text=True)
    if result.returncode != 0:
        fail(f"{command!r} in {cwd} exited {result.returncode}:\n{result.stdout}{result.stderr}")
    return result.stdout


def comparable(results_file):
    with open(results_file) as f:
        results = json.load(f)
    return {c["id"]: (c["status"], c.get("failures"), c.get("metrics")) for c in results["cases"]}, results


def check(engine, shard_dirs, merged_dir, count):
    expected, _ = comparable(os.path.join(scratch, "unsharded", "results.json"))
    if len(shard_dirs) != count:
        fail(f"{engine}: {len(shard_dirs)} shard outputs, expected {count}: {shard_dirs}")
    seen = {}
    numbers = set()
    for d in shard_dirs:
        cases, results = comparable(os.path.join(d, "results.json"))
        shard = results["shards"][0]
        if shard["count"] != count:
            fail(f"{engine}: {d} says it is a shard of {shard['count']}, not {count}")
        numbers.add(shard["index"])
        for case_id in cases:
            if case_id in seen:
                fail(f"{engine}: case {case_id} ran in {seen[case_id]} and {d}")
            seen[case_id] = d
    if numbers != set(range(1, count + 1)):
        fail(f"{engine}: shard numbers {sorted(numbers)}, expected 1..{count}")
    if set(seen) != set(expected):
        fail(f"{engine}: the shards ran {sorted(set(seen) ^ set(expected))} differently from the unsharded run")
    merged, _ = comparable(os.path.join(merged_dir, "results.json"))
    if merged != expected:
        different = [k for k in expected if merged.get(k) != expected[k]]
        fail(f"{engine}: merged results differ from the unsharded run in {different}")
    print(f"{engine}: {count} shards, {len(seen)} cases, each once; merged equals unsharded")


def github_actions():
    with open(os.path.join(examples, "github-actions.yml")) as f:
        workflow = yaml.safe_load(f)
    work = os.path.join(scratch, "github")
    os.makedirs(work)
    env = {k: str(v) for k, v in workflow["env"].items()}
    env.update({"VALO": os.path.abspath(valo), "SUITE": suite})
    shard_job, merge_job = workflow["jobs"]["shard"], workflow["jobs"]["merge"]
    if merge_job.get("needs") != "shard" or merge_job.get("if") != "always()":
        fail("github: the merge job must need the shards and run even when one failed (if: always())")
    values = shard_job["strategy"]["matrix"]["shard"]

    def expand(text, value):
        text = str(text).replace("${{ matrix.shard }}", str(value))
        if "${{" in text:
            fail(f"github: an expression this test cannot evaluate: {text}")
        return text

    def valo_steps(job):
        steps = [s["run"] for s in job["steps"] if "run" in s and "$VALO" in s["run"]]
        if not steps:
            fail("github: a job runs no valo command")
        return steps

    for value in values:
        job_env = {k: expand(v, value) for k, v in shard_job["env"].items()}
        for step in valo_steps(shard_job):
            run(["bash", "-e", "-c", expand(step, value)], {**env, **job_env}, work)
    # upload-artifact/download-artifact: every job here shares the working directory.
    for step in valo_steps(merge_job):
        run(["bash", "-e", "-c", step], env, work)
    check("GitHub Actions", sorted(glob.glob(os.path.join(work, "out", "shard-*"))), os.path.join(work, "out", "all"),
          len(values))


def kubernetes():
    with open(os.path.join(examples, "kubernetes-indexed-job.yaml")) as f:
        docs = [d for d in yaml.safe_load_all(f) if d]
    claims = [d for d in docs if d["kind"] == "PersistentVolumeClaim"]
    if not claims or "ReadWriteMany" not in claims[0]["spec"]["accessModes"]:
        fail("kubernetes: the shards need a ReadWriteMany volume to share the cache and results")
    jobs = [d for d in docs if d["kind"] == "Job"]
    indexed = [j for j in jobs if j["spec"].get("completionMode") == "Indexed"]
    if len(indexed) != 1 or len(jobs) != 2:
        fail("kubernetes: expected one Indexed Job for the shards and one Job for the merge")
    shards = indexed[0]
    merge = next(j for j in jobs if j is not shards)
    work = os.path.join(scratch, "kubernetes")
    shared = os.path.join(work, "shared")
    os.makedirs(shared)

    def container_command(job):
        c = job["spec"]["template"]["spec"]["containers"][0]
        command = list(c["command"]) + list(c.get("args", []))
        # The volume's mount path is a folder of this test's.
        for mount in c["volumeMounts"]:
            path = mount["mountPath"]
            command = [re.sub(r"(?<![\w/])" + re.escape(path) + r"(?=/|\b)", shared, part) for part in command]
        env = {e["name"]: str(e["value"]) for e in c.get("env", [])}
        return command, env

    count = shards["spec"]["completions"]
    if shards["spec"].get("parallelism", 1) < 1:
        fail("kubernetes: parallelism must be at least 1")
    command, env = container_command(shards)
    env.update({"SUITE": suite, "PATH": valo_dir + os.pathsep + os.environ["PATH"]})
    for index in range(count):
        run(command, {**env, "JOB_COMPLETION_INDEX": str(index)}, work)
    command, env = container_command(merge)
    run(command, {**env, "PATH": valo_dir + os.pathsep + os.environ["PATH"]}, work)
    check("Kubernetes Indexed Job", sorted(glob.glob(os.path.join(shared, "results", "shard-*"))),
          os.path.join(shared, "results", "all"), count)


# A stand-in for Slurm's sbatch: records the submission, then runs the script at once, each task of
# an --array with the variables Slurm sets (sbatch(1), "OUTPUT ENVIRONMENT VARIABLES"), their
# output to stderr (a real job's goes to its log, never to sbatch's stdout).
FAKE_SBATCH = r'''#!/usr/bin/env python3
import os, re, subprocess, sys
log = os.environ["FAKE_SBATCH_LOG"]
args = sys.argv[1:]
script = args[-1]
with open(log, "a") as f:
    f.write(" ".join(args) + "\n")
job = str(1000 + sum(1 for _ in open(log)))
text = open(script).read()
array = re.search(r"^#SBATCH --array=(\d+)-(\d+)(?::(\d+))?$", text, re.M)
env = dict(os.environ, SLURM_JOB_ID=job)
if array:
    lo, hi, step = int(array[1]), int(array[2]), int(array[3] or 1)
    ids = list(range(lo, hi + 1, step))
    for i in ids:
        task = dict(env, SLURM_ARRAY_JOB_ID=job, SLURM_ARRAY_TASK_ID=str(i), SLURM_ARRAY_TASK_MIN=str(lo),
                    SLURM_ARRAY_TASK_MAX=str(hi), SLURM_ARRAY_TASK_COUNT=str(len(ids)), SLURM_ARRAY_TASK_STEP=str(step))
        if subprocess.run(["bash", script], env=task, stdout=sys.stderr).returncode != 0:
            sys.exit(f"task {i} of {script} failed")
elif subprocess.run(["bash", script], env=env, stdout=sys.stderr).returncode != 0:
    sys.exit(f"{script} failed")
print(job if "--parsable" in args else f"Submitted batch job {job}")
'''


def slurm():
    work = os.path.join(scratch, "slurm")
    bin_dir = os.path.join(work, "bin")
    os.makedirs(bin_dir)
    sbatch = os.path.join(bin_dir, "sbatch")
    with open(sbatch, "w") as f:
        f.write(FAKE_SBATCH)
    os.chmod(sbatch, 0o755)
    shared = os.path.join(work, "shared")
    log = os.path.join(work, "sbatch.log")
    env = {"PATH": bin_dir + os.pathsep + valo_dir + os.pathsep + os.environ["PATH"], "FAKE_SBATCH_LOG": log,
           "SUITE": suite, "SHARED": shared, "VALO": "valo"}
    run(["bash", os.path.join(examples, "slurm-submit.sh")], env, work)
    submissions = open(log).read().splitlines()
    if len(submissions) != 2 or not submissions[1].startswith("--dependency=afterany:1001 "):
        fail(f"slurm: expected the array, then the merge depending on it (afterany), got {submissions}")
    with open(os.path.join(examples, "slurm-shard.sh")) as f:
        array = re.search(r"^#SBATCH --array=(\d+)-(\d+)$", f.read(), re.M)
    check("Slurm job array", sorted(glob.glob(os.path.join(shared, "results", "shard-*"))),
          os.path.join(shared, "results", "all"), int(array[2]) - int(array[1]) + 1)


unsharded = subprocess.run([valo, "suite", suite, "-o", os.path.join(scratch, "unsharded"), "-q"], capture_output=True,
                           text=True)
if unsharded.returncode not in (0, 1):
    fail(f"the unsharded run exited {unsharded.returncode}:\n{unsharded.stdout}{unsharded.stderr}")
github_actions()
kubernetes()
slurm()
