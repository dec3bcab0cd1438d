#!/usr/bin/env python3
"""Checks that every workspace crate's `rust-version` is at least the highest `rust-version`
among the crates it depends on (normal and build dependencies, transitively, as resolved in
Cargo.lock). Prints one line per crate; exits 1 when a crate claims a minimum that a dependency
does not support, or has none.

Usage: python3 .ci/check_msrv.py [--manifest-path Cargo.toml]
"""
import json
import subprocess
import sys


def version_tuple(v):
    parts = [int(x) for x in v.split(".")]
    return tuple(parts + [0] * (3 - len(parts)))


def main(argv):
    cmd = ["cargo", "metadata", "--format-version", "1", "--locked"] + argv
    meta = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
    packages = {p["id"]: p for p in meta["packages"]}
    nodes = {n["id"]: n for n in meta["resolve"]["nodes"]}
    failures = 0
    for member in meta["workspace_members"]:
        pkg = packages[member]
        seen, stack, highest, why = set(), [member], (0, 0, 0), "no dependency declares one"
        while stack:
            for dep in nodes[stack.pop()]["deps"]:
                if all(k["kind"] == "dev" for k in dep["dep_kinds"]) or dep["pkg"] in seen:
                    continue
                seen.add(dep["pkg"])
                stack.append(dep["pkg"])
                d = packages[dep["pkg"]]
                if d.get("rust_version") and version_tuple(d["rust_version"]) > highest:
                    highest = version_tuple(d["rust_version"])
                    why = f"{d['name']} {d['version']} needs {d['rust_version']}"
        own = pkg.get("rust_version")
        if own is None:
            print(f"FAIL {pkg['name']}: no rust-version ({why})")
            failures += 1
        elif version_tuple(own) < highest:
            print(f"FAIL {pkg['name']}: rust-version {own} is below its dependencies' ({why})")
            failures += 1
        else:
            print(f"ok   {pkg['name']}: rust-version {own} ({why})")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
