#!/usr/bin/python3
"""Checks `blockrun --schema` against the shipped diagrams (docs/diagram-format.md#1-a-diagram-file and #6-running-blockrun).

Every diagram under diagrams/ (recursively; diagrams/robots/ and JSON files without a
"blockrun" key are not diagrams) must validate against the schema the binary prints, and the
schema must refuse a few bad diagrams (an unknown block type, an unknown parameter, ...).

usage: check_schema.py BLOCKRUN_BINARY SOURCE_DIR
Exit status 0 when all is well, 1 when a check fails, 2 when it cannot run.
Run it with Debian's /usr/bin/python3, which has python3-jsonschema.
"""
import copy
import json
import pathlib
import subprocess
import sys

try:
    import jsonschema
except ImportError:  # pragma: no cover
    print("check_schema.py: the jsonschema module is missing (use /usr/bin/python3)", file=sys.stderr)
    sys.exit(2)

GOOD = {
    "blockrun": 1,
    "name": "schema_good",
    "simulation": {"dt": 0.01, "t_final": 1},
    "parameters": {"K": 2},
    "blocks": [
        {"name": "c", "type": "Constant", "params": {"value": [1, "pi/2"]}},
        {"name": "g", "type": "Gain", "params": {"gain": "$K"}, "sample_time": [0.02, 0.01]},
        {"name": "sub", "type": "Subsystem", "params": {"diagram": {
            "parameters": {"k": 1},
            "blocks": [{"name": "u", "type": "Inport"},
                       {"name": "d", "type": "UnitDelay", "params": {"initial": [0, 0]}},
                       {"name": "y", "type": "Outport"}],
            "links": [{"from": "u", "to": "d"}, {"from": "d", "to": "y"}]},
            "parameters": {"k": "2*$K"}}},
        {"name": "log", "type": "ToWorkspace", "params": {"decimation": 2}},
    ],
    "links": [{"from": "c", "to": "g"}, {"from": "g", "to": "sub"}, {"from": "sub.y", "to": ["log.in"]}],
}


def bad_cases():
    """(what, diagram) pairs the schema must refuse."""
    def mutate(f):
        d = copy.deepcopy(GOOD)
        f(d)
        return d

    yield "unknown block type", mutate(lambda d: d["blocks"][1].update(type="Gian"))
    yield "unknown parameter name", mutate(lambda d: d["blocks"][1].update(params={"gian": 2}))
    yield "unknown parameter name inside a subsystem", mutate(
        lambda d: d["blocks"][2]["params"]["diagram"]["blocks"][1].update(params={"inital": 0}))
    yield "unknown key in a block", mutate(lambda d: d["blocks"][1].update(sampletime=0.02))
    yield "unknown top-level key", mutate(lambda d: d.update(link=[]))
    yield "wrong format version", mutate(lambda d: d.update(blockrun=2))
    yield "missing simulation", mutate(lambda d: d.pop("simulation"))
    yield "missing a required parameter", mutate(lambda d: d["blocks"][0].update(params={}))
    yield "a bad choice", mutate(lambda d: d["blocks"][1]["params"].update(multiplication="matmul"))


def is_diagram(path):
    try:
        with open(path, encoding="utf-8") as f:
            data = json.load(f)
    except (OSError, ValueError):
        return False, None
    return isinstance(data, dict) and "blockrun" in data, data


def main(argv):
    if len(argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    binary, source = argv[1], pathlib.Path(argv[2])
    run = subprocess.run([binary, "--schema"], capture_output=True, text=True)
    if run.returncode != 0:
        print(f"blockrun --schema exited with {run.returncode}: {run.stderr}", file=sys.stderr)
        return 1
    schema = json.loads(run.stdout)
    validator_class = jsonschema.validators.validator_for(schema)
    validator_class.check_schema(schema)
    validator = validator_class(schema)
    failures = 0

    def check(name, instance, want_valid, against=None):
        nonlocal failures
        errors = sorted((against or validator).iter_errors(instance), key=lambda e: [str(p) for p in e.absolute_path])
        if want_valid and errors:
            failures += 1
            print(f"FAIL {name}: the schema refuses it:", file=sys.stderr)
            for e in errors[:5]:
                where = "/".join(str(p) for p in e.absolute_path)
                print(f"    at /{where}: {e.message[:300]}", file=sys.stderr)
        elif not want_valid and not errors:
            failures += 1
            print(f"FAIL {name}: the schema accepts it", file=sys.stderr)
        else:
            print(f"ok   {name}")

    check("a good inline diagram", GOOD, True)
    for what, instance in bad_cases():
        check(f"refuses: {what}", instance, False)

    diagrams = source / "diagrams"
    robots = diagrams / "robots"
    count = 0
    for path in sorted(diagrams.rglob("*.json")) if diagrams.is_dir() else []:
        if robots in path.parents:
            continue
        ok, data = is_diagram(path)
        if not ok:
            continue
        count += 1
        if "simulation" not in data and "subdiagram" in schema.get("definitions", {}):
            # A subsystem's diagram file (run only inside a parent): the schema's subdiagram.
            sub = dict(schema["definitions"]["subdiagram"])
            sub["definitions"] = schema["definitions"]
            check(str(path.relative_to(source)) + " (a subsystem)", data, True, validator_class(sub))
        else:
            check(str(path.relative_to(source)), data, True)
    print(f"{count} shipped diagram(s) checked, {failures} failure(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
