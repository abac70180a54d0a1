#!/usr/bin/env python3
"""Checks that the tree keeps its layers: every #include "..." of a library's sources names a
header of that library or of one it links (directly or through others), so no library reaches up
or sideways past what its CMakeLists.txt says, and the engine knows no block and no robot.

A library is a folder whose CMakeLists.txt calls blockrun_library(NAME LINK ...): its files are
that folder's own (not its subfolders', which are libraries of their own). The program blockrun
(tools/cli/) is checked against what it links too. Prints each include that breaks a layer and
exits 1; prints the libraries and what each may use and exits 0 otherwise.

usage: tools/check_layers.py [SOURCE_DIR]
"""
import os
import re
import sys

root = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), ".."))
library_call = re.compile(r"blockrun_library\(\s*(\w+)((?:[^()]|\([^()]*\))*)\)", re.S)
link_call = re.compile(r"target_link_libraries\(\s*(\w+)([^)]*)\)", re.S)
include_line = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)

folder_of = {}    # library -> folder (relative to root)
links = {}        # library -> the blockrun libraries it links
for top in ("engine", "blocks", "tools"):
    for folder, _, files in os.walk(os.path.join(root, top)):
        if "CMakeLists.txt" not in files:
            continue
        text = open(os.path.join(folder, "CMakeLists.txt"), encoding="utf-8").read()
        text = re.sub(r"#[^\n]*", "", text)
        rel = os.path.relpath(folder, root)
        for m in library_call.finditer(text):
            folder_of[m.group(1)] = rel
            links.setdefault(m.group(1), set()).update(re.findall(r"\bblockrun_\w+", m.group(2)))
        for m in link_call.finditer(text):
            target = m.group(1)
            if target == "blockrun" or target in folder_of:
                folder_of.setdefault(target, rel)
                links.setdefault(target, set()).update(re.findall(r"\bblockrun_\w+", m.group(2)))

library_in = {folder: lib for lib, folder in folder_of.items()}
library_in["blocks/include"] = "blockrun_blocks"  # <blockrun.hpp>, the block library's umbrella header


def reachable(lib, seen=None):
    seen = set() if seen is None else seen
    for dep in links.get(lib, ()):
        if dep not in seen:
            seen.add(dep)
            reachable(dep, seen)
    return seen


def owner(header):
    folder = os.path.dirname(header)
    if header == "blockrun.hpp":
        return "blockrun_blocks"
    return library_in.get(folder)


problems = []
for lib, folder in sorted(folder_of.items()):
    allowed = reachable(lib) | {lib}
    for name in sorted(os.listdir(os.path.join(root, folder))):
        if not name.endswith((".cpp", ".hpp")):
            continue
        path = os.path.join(folder, name)
        text = open(os.path.join(root, path), encoding="utf-8").read()
        for header in include_line.findall(text):
            who = owner(header)
            if who is None:
                if os.path.exists(os.path.join(root, header)):
                    problems.append(f"{path}: includes {header}, which belongs to no library")
                continue
            if who not in allowed:
                problems.append(f"{path}: includes {header} of {who}, which {lib} does not link "
                                f"(it links {', '.join(sorted(links.get(lib, ()))) or 'nothing of blockrun'})")

if problems:
    print("\n".join(problems))
    sys.exit(1)
for lib, folder in sorted(folder_of.items(), key=lambda item: item[1]):
    print(f"{folder + '/':32} {lib:28} uses {', '.join(sorted(reachable(lib))) or '-'}")
