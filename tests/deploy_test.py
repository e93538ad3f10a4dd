#!/usr/bin/env python3
"""The README's recipes for many machines, checked against the files that run them: every
SLURM line in the section "Rendering on many machines" is a line of deploy/slurm/*.sbatch
or scripts/slurm-local.sh (which CI runs on a real cluster), and deploy/k8s/render-job.yaml
is valid YAML holding an Indexed Job and a merge Job with the batch scripts' commands.
Run by CTest with ROOT (the source tree) set."""
import os
import re
import shlex
import sys

import yaml

ROOT = os.environ["ROOT"]
failures = []


def read(rel):
    with open(os.path.join(ROOT, rel), encoding="utf-8") as f:
        return f.read()


def readme_recipe_lines():
    text = read("README.md")
    section = text.split("## Rendering on many machines", 1)[1].split("\n## ", 1)[0]
    code = [line[4:].strip() for line in section.splitlines() if line.startswith("    ")]
    return [line for line in code if "sbatch" in line or "SLURM" in line or "part-*" in line]


def check_readme():
    script_lines = set()
    for rel in ("deploy/slurm/render-part.sbatch", "deploy/slurm/merge.sbatch", "scripts/slurm-local.sh"):
        script_lines.update(line.strip() for line in read(rel).splitlines())
    lines = readme_recipe_lines()
    if len(lines) < 4:
        failures.append(f"README: expected at least 4 SLURM recipe lines, found {lines}")
    for line in lines:
        if line not in script_lines:
            failures.append(f"README line not in deploy/slurm or scripts/slurm-local.sh: {line}")


def octrace_line(rel):
    lines = [line.strip() for line in read(rel).splitlines() if line.strip().startswith("octrace ")]
    if len(lines) != 1:
        failures.append(f"{rel}: expected one octrace command, found {lines}")
        return ""
    return lines[0]


# A command's words with the per-system variables named alike.
def normalized(command):
    for name, same in (("SLURM_ARRAY_TASK_ID", "INDEX"), ("JOB_COMPLETION_INDEX", "INDEX"),
                       ("scene", "SCENE"), ("spp", "SPP")):
        command = re.sub(r"\b" + name + r"\b", same, command)
    return shlex.split(command)


def container_command(job):
    c = job["spec"]["template"]["spec"]["containers"][0]
    if c.get("command") != ["/bin/sh", "-c"] or len(c.get("args", [])) != 1:
        failures.append(f"{job['metadata']['name']}: expected command /bin/sh -c with one argument")
        return ""
    return c["args"][0]


def check_k8s():
    docs = [d for d in yaml.safe_load_all(read("deploy/k8s/render-job.yaml")) if d is not None]
    jobs = {d["metadata"]["name"]: d for d in docs if d.get("kind") == "Job" and d.get("apiVersion") == "batch/v1"}
    if set(jobs) != {"octrace-render", "octrace-merge"} or len(docs) != 2:
        failures.append(f"render-job.yaml: expected Jobs octrace-render and octrace-merge, found {list(jobs)}")
        return
    render, merge = jobs["octrace-render"], jobs["octrace-merge"]
    spec = render["spec"]
    if spec.get("completionMode") != "Indexed" or not isinstance(spec.get("completions"), int):
        failures.append("octrace-render: expected completionMode Indexed and a number of completions")
    env = {e["name"]: e["value"] for e in render["spec"]["template"]["spec"]["containers"][0].get("env", [])}
    if set(env) != {"SCENE", "SPP"}:
        failures.append(f"octrace-render: expected env SCENE and SPP, found {sorted(env)}")
    for job, rel in ((render, "deploy/slurm/render-part.sbatch"), (merge, "deploy/slurm/merge.sbatch")):
        want, got = normalized(octrace_line(rel)), normalized(container_command(job))
        if want != got:
            failures.append(f"{job['metadata']['name']}: command {got} differs from {rel}'s {want}")
    for job in (render, merge):
        if job["metadata"]["labels"].get("step") not in ("render", "merge"):
            failures.append(f"{job['metadata']['name']}: no step label for kubectl apply -l")


check_readme()
check_k8s()
for f in failures:
    print("FAIL:", f)
if not failures:
    print("deploy recipes: README lines, batch scripts and the Kubernetes manifest agree")
sys.exit(1 if failures else 0)
