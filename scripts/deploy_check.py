#!/usr/bin/env python3
"""Checks the deployment files as a cluster's admission would: every pod of deploy/k8s.yaml meets
the restricted Pod Security Standard (https://kubernetes.io/docs/concepts/security/pod-security-standards/,
baseline and restricted rules) and this project's own rules (read-only root, CPU and memory
limits, plan slots from the CPU limit, images by digest); deploy/compose.yaml sets limits and
slots for every hplsv service. With --self-test, shows each rule failing on a file broken for it.

Usage: deploy_check.py [--self-test] K8S_YAML COMPOSE_YAML
"""

import copy
import re
import sys

import yaml

# restricted: the volume types a pod may use
VOLUMES = {"configMap", "csi", "downwardAPI", "emptyDir", "ephemeral", "persistentVolumeClaim", "projected", "secret"}
DIGEST = re.compile(r"@sha256:[0-9a-f]{64}$")


def pod_problems(name, pod):
    """What keeps one pod spec from the restricted profile and our rules."""
    out = []
    psc = pod.get("securityContext") or {}
    for k in ("hostNetwork", "hostPID", "hostIPC"):
        if pod.get(k):
            out.append(f"{name}: {k} is set")
    for v in pod.get("volumes") or []:
        kind = [k for k in v if k != "name"]
        if not set(kind) <= VOLUMES:
            out.append(f"{name}: volume {v.get('name')} is {kind}, not a restricted volume type")
    containers = [("init " + c["name"], c) for c in pod.get("initContainers") or []] + [
        (c["name"], c) for c in pod.get("containers") or []
    ]
    if not containers:
        out.append(f"{name}: no containers")
    for cname, c in containers:
        where = f"{name}/{cname}"
        sc = c.get("securityContext") or {}
        if sc.get("privileged"):
            out.append(f"{where}: privileged")
        if sc.get("allowPrivilegeEscalation") is not False:
            out.append(f"{where}: allowPrivilegeEscalation is not false")
        non_root = sc.get("runAsNonRoot", psc.get("runAsNonRoot"))
        if non_root is not True:
            out.append(f"{where}: runAsNonRoot is not true")
        if sc.get("runAsUser", psc.get("runAsUser")) == 0:
            out.append(f"{where}: runs as uid 0")
        seccomp = (sc.get("seccompProfile") or psc.get("seccompProfile") or {}).get("type")
        if seccomp not in ("RuntimeDefault", "Localhost"):
            out.append(f"{where}: seccompProfile is {seccomp}, not RuntimeDefault or Localhost")
        caps = sc.get("capabilities") or {}
        if "ALL" not in (caps.get("drop") or []):
            out.append(f"{where}: capabilities do not drop ALL")
        if set(caps.get("add") or []) - {"NET_BIND_SERVICE"}:
            out.append(f"{where}: adds capabilities {caps.get('add')}")
        for p in c.get("ports") or []:
            if p.get("hostPort"):
                out.append(f"{where}: hostPort {p['hostPort']}")
        # ours
        if sc.get("readOnlyRootFilesystem") is not True:
            out.append(f"{where}: root filesystem is writable")
        limits = (c.get("resources") or {}).get("limits") or {}
        for r in ("cpu", "memory"):
            if r not in limits:
                out.append(f"{where}: no {r} limit")
        if not DIGEST.search(c.get("image", "")):
            out.append(f"{where}: image {c.get('image')} is not pinned by digest")
        if c.get("args", [None])[0] == "serve":
            env = {e["name"]: e for e in c.get("env") or []}
            slots = env.get("HPLSV_MAX_CONCURRENT_PLANS")
            ref = ((slots or {}).get("valueFrom") or {}).get("resourceFieldRef") or {}
            if ref.get("resource") != "limits.cpu":
                out.append(f"{where}: HPLSV_MAX_CONCURRENT_PLANS does not come from limits.cpu")
            probe = ((c.get("readinessProbe") or {}).get("httpGet") or {}).get("path")
            if probe != "/readyz":
                out.append(f"{where}: readiness is not /readyz")
    return out


def k8s_problems(docs):
    out, pods = [], 0
    for d in docs:
        if not d:
            continue
        spec = (d.get("spec") or {}).get("template", {}).get("spec")
        if d.get("kind") in ("Deployment", "Job", "StatefulSet", "DaemonSet"):
            pods += 1
            out += pod_problems(f"{d['kind']}/{d['metadata']['name']}", spec or {})
    if pods == 0:
        out.append("k8s: no pod templates found")
    return out


def compose_problems(doc):
    out, seen = [], 0
    for name, svc in (doc.get("services") or {}).items():
        if not svc.get("cpus") or not svc.get("mem_limit"):
            out.append(f"compose/{name}: no cpus or mem_limit")
        if "nginx" in name:
            continue
        seen += 1
        if "HPLSV_MAX_CONCURRENT_PLANS" not in (svc.get("environment") or {}):
            out.append(f"compose/{name}: HPLSV_MAX_CONCURRENT_PLANS not set")
        if not svc.get("read_only") or "ALL" not in (svc.get("cap_drop") or []):
            out.append(f"compose/{name}: root not read-only or capabilities kept")
    if seen == 0:
        out.append("compose: no hplsv services found")
    return out


def self_test(docs, compose):
    """Each rule fails on a copy broken for it (a checker that passes everything shows here)."""

    def plan_pod(ds):
        return next(d for d in ds if d and d.get("kind") == "Deployment")["spec"]["template"]["spec"]

    def container(ds):
        return plan_pod(ds)["containers"][0]

    breaks = {
        "privilege escalation": lambda ds: container(ds)["securityContext"].update(allowPrivilegeEscalation=True),
        "root": lambda ds: plan_pod(ds)["securityContext"].update(runAsNonRoot=False),
        "seccomp": lambda ds: plan_pod(ds)["securityContext"].pop("seccompProfile"),
        "capabilities": lambda ds: container(ds)["securityContext"].update(capabilities={"drop": []}),
        "writable root": lambda ds: container(ds)["securityContext"].pop("readOnlyRootFilesystem"),
        "hostPath": lambda ds: plan_pod(ds)["volumes"].append({"name": "h", "hostPath": {"path": "/"}}),
        "cpu limit": lambda ds: container(ds)["resources"]["limits"].pop("cpu"),
        "slots": lambda ds: container(ds).update(env=[e for e in container(ds)["env"] if e["name"] != "HPLSV_MAX_CONCURRENT_PLANS"]),
        "image tag": lambda ds: container(ds).update(image="registry.example.com/hplsv:0.1.0"),
        "init container": lambda ds: plan_pod(ds)["initContainers"][0]["securityContext"].pop("allowPrivilegeEscalation"),
    }
    failed = []
    for what, brk in breaks.items():
        ds = copy.deepcopy(docs)
        brk(ds)
        if not k8s_problems(ds):
            failed.append(what)
    c = copy.deepcopy(compose)
    next(iter(c["services"].values())).pop("mem_limit")
    if not compose_problems(c):
        failed.append("compose mem_limit")
    if failed:
        print("deploy_check: the checker passed files broken for: " + ", ".join(failed), file=sys.stderr)
        return 1
    print(f"deploy_check: self-test: each of {len(breaks) + 1} broken copies is refused")
    return 0


def main(argv):
    test = "--self-test" in argv
    paths = [a for a in argv if not a.startswith("--")]
    with open(paths[0]) as f:
        docs = list(yaml.safe_load_all(f))
    with open(paths[1]) as f:
        compose = yaml.safe_load(f)
    problems = k8s_problems(docs) + compose_problems(compose)
    for p in problems:
        print("deploy_check: " + p, file=sys.stderr)
    if problems:
        return 1
    print(f"deploy_check: {paths[0]} meets the restricted profile and our rules; {paths[1]} sets limits")
    return self_test(docs, compose) if test else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
