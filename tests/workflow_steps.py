"""Reads a GitHub Actions workflow with an independent YAML parser (PyYAML) and prints what tests/it/init.rs
runs of it, as JSON: each job in file order with its `needs`, its matrix (the `shard` values, or null) and its
steps (`run` commands; `uses` actions with their `with` inputs).

    python3 tests/workflow_steps.py .github/workflows/xcheck.yml
"""

import json
import sys

import yaml

with open(sys.argv[1], encoding="utf-8") as f:
    workflow = yaml.safe_load(f)

jobs = []
for name, job in workflow["jobs"].items():
    matrix = (job.get("strategy") or {}).get("matrix") or {}
    steps = []
    for step in job["steps"]:
        if "run" in step:
            steps.append({"run": step["run"]})
        else:
            steps.append({"uses": step["uses"], "with": step.get("with") or {}})
    needs = job.get("needs") or []
    jobs.append({
        "name": name,
        "needs": [needs] if isinstance(needs, str) else needs,
        "shards": matrix.get("shard"),
        "steps": steps,
    })
# `on` is read by YAML 1.1 as the boolean True: print its keys under either spelling.
triggers = workflow.get("on", workflow.get(True))
print(json.dumps({"name": workflow["name"], "on": sorted(triggers), "jobs": jobs}))
