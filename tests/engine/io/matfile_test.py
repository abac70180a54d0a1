#!/usr/bin/python3
"""MAT-files with SciPy (Debian's python3-scipy) on the real blockrun binary (docs/diagram-format.md#41-sources and #44-sinks, #6-running-blockrun).

- Round trip: a run with `--format mat`, read back by scipy.io.loadmat, equals the same run's CSV
  logs exactly (time, values, labels, blockName, the variable's name), for a ToWorkspace, one
  inside a subsystem, one with decimation and a Scope; after a failed run, the logs up to the
  failing step, again equal to the CSV ones.
- FromWorkspace on files SciPy writes, level 5 (savemat) and level 7 (savemat with
  do_compression=True: level 5's format with compressed elements, which is what MATLAB's -v7 is),
  a [t, u] matrix and Simulink's structure with time: the same log, bit for bit, as from the CSV
  equivalent.
- The shipped diagrams/scara/data/circle.mat holds exactly circle.csv's numbers.
- Bad inputs refused with exit status 2 and the culprit named.

usage: matfile_test.py BLOCKRUN_BINARY SOURCE_DIR
Exit status 0 when all is well, 1 when a check fails.
"""
import json
import math
import pathlib
import shutil
import subprocess
import sys
import tempfile

import numpy as np
import scipy.io as sio

BINARY = pathlib.Path(sys.argv[1])
SOURCE = pathlib.Path(sys.argv[2])
failures = []


def check(condition, what):
    if not condition:
        failures.append(what)
        print("FAIL:", what)


def run(diagram_path, *args):
    p = subprocess.run([str(BINARY), str(diagram_path), "--quiet", *args], capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


def write_diagram(folder, name, blocks, links, simulation=None):
    d = {"blockrun": 1, "name": name, "simulation": simulation or {"dt": 0.01, "t_final": 1}, "blocks": blocks,
         "links": links}
    path = folder / (name + ".json")
    path.write_text(json.dumps(d, indent=1))
    return path


def read_csv(path):
    lines = path.read_text().splitlines()
    header = lines[0].split(",")
    rows = [[float(x) for x in line.split(",")] for line in lines[1:] if line]
    return header, np.array(rows, dtype=float).reshape(len(rows), len(header))


def cell_strings(cell):
    return [str(c[0]) if c.size else "" for c in cell.ravel()]


def same_as_csv(mat_path, csv_path, variable, block_name, what):
    header, m = read_csv(csv_path)
    data = sio.loadmat(str(mat_path))
    names = [k for k in data if not k.startswith("__")]
    check(names == [variable], f"{what}: variables {names}, expected [{variable}]")
    if variable not in data:
        return
    s = data[variable][0, 0]
    check(set(s.dtype.names) == {"time", "signals", "blockName"}, f"{what}: fields {s.dtype.names}")
    time = s["time"]
    signals = s["signals"][0, 0]
    values = signals["values"]
    check(time.shape == (m.shape[0], 1), f"{what}: time is {time.shape}, the CSV has {m.shape[0]} rows")
    check(values.shape == (m.shape[0], m.shape[1] - 1), f"{what}: values are {values.shape}, the CSV {m.shape}")
    if time.shape == (m.shape[0], 1) and values.shape == (m.shape[0], m.shape[1] - 1):
        check(np.array_equal(time[:, 0], m[:, 0]), f"{what}: time differs from the CSV's")
        check(np.array_equal(values, m[:, 1:]), f"{what}: values differ from the CSV's")
    check(time.dtype == np.float64 and values.dtype == np.float64, f"{what}: not doubles")
    check(cell_strings(signals["labels"]) == header[1:], f"{what}: labels {cell_strings(signals['labels'])} != {header[1:]}")
    check(signals["labels"].shape == (1, len(header) - 1), f"{what}: labels shape {signals['labels'].shape}")
    check(float(signals["dimensions"][0, 0]) == len(header) - 1, f"{what}: dimensions {signals['dimensions']}")
    check(str(s["blockName"][0]) == block_name, f"{what}: blockName {s['blockName']} != {block_name}")


def round_trip(tmp):
    blocks = [
        {"name": "sine", "type": "Sine", "params": {"amplitude": [1, 2.5, 1e-7], "frequency": [3, 7.1, 0.3],
                                                     "phase": [0, 0.1, 1], "bias": [0, 1 / 3, -2]}},
        {"name": "log", "type": "ToWorkspace", "params": {"labels": ["a", "b", "c"]}},
        {"name": "slow", "type": "ToWorkspace", "params": {"decimation": 7}},
        {"name": "arm", "type": "Subsystem", "params": {"diagram": {
            "blocks": [{"name": "in", "type": "Inport"}, {"name": "g", "type": "Gain", "params": {"gain": math.pi}},
                       {"name": "log_q", "type": "ToWorkspace"}],
            "links": [{"from": "in", "to": "g"}, {"from": "g", "to": "log_q"}]}}},
        {"name": "9lives", "type": "ToWorkspace"},
    ]
    links = [{"from": "sine", "to": ["log", "slow", "arm", "9lives"]}]
    if shutil.which("gnuplot"):
        blocks.append({"name": "scope", "type": "Scope", "params": {"labels": ["x", "y", "z"]}})
        links[0]["to"].append("scope")
    diagram = write_diagram(tmp, "roundtrip", blocks, links, {"dt": 0.001, "t_final": 2})
    csv_dir, mat_dir = tmp / "csv", tmp / "mat"
    status, out, err = run(diagram, "--out", str(csv_dir))
    check(status == 0, f"round trip: the CSV run exits {status}: {err}")
    status, out, err = run(diagram, "--out", str(mat_dir), "--format", "mat")
    check(status == 0, f"round trip: the MAT run exits {status}: {err}")
    sinks = [("log", "log", "log"), ("slow", "slow", "slow"), ("arm.log_q", "arm_log_q", "arm/log_q"),
             ("9lives", "x9lives", "9lives")]
    if shutil.which("gnuplot"):
        sinks.append(("scope", "scope", "scope"))
        check((mat_dir / "scope.png").exists(), "round trip: the Scope with --format mat still draws scope.png")
    for file_name, variable, block_name in sinks:
        check(not (mat_dir / (file_name + ".csv")).exists(), f"round trip: --format mat also wrote {file_name}.csv")
        check((mat_dir / (file_name + ".mat")).exists(), f"round trip: no {file_name}.mat")
        if (mat_dir / (file_name + ".mat")).exists():
            same_as_csv(mat_dir / (file_name + ".mat"), csv_dir / (file_name + ".csv"), variable, block_name,
                        "round trip " + file_name)
    # The file is level 5, uncompressed (docs/diagram-format.md#44-sinks): its header says so and its first element is miMATRIX (14).
    raw = (mat_dir / "log.mat").read_bytes()
    check(raw[:10] == b"MATLAB 5.0", "round trip: log.mat's header is not level 5's")
    check(int.from_bytes(raw[128:132], "little") == 14, "round trip: log.mat's first element is not miMATRIX")
    # A sink's own format: "mat" without --format.
    blocks2 = [{"name": "c", "type": "Clock"}, {"name": "own", "type": "ToWorkspace", "params": {"format": "mat"}},
               {"name": "other", "type": "ToWorkspace"}]
    d2 = write_diagram(tmp, "own", blocks2, [{"from": "c", "to": ["own", "other"]}], {"dt": 0.5, "t_final": 2})
    status, out, err = run(d2, "--out", str(tmp / "own"))
    check(status == 0, f"own format: exits {status}: {err}")
    check((tmp / "own" / "own.mat").exists() and (tmp / "own" / "other.csv").exists(),
          "own format: expected own.mat and other.csv")
    if (tmp / "own" / "own.mat").exists():
        s = sio.loadmat(str(tmp / "own" / "own.mat"))["own"][0, 0]
        check(np.array_equal(s["time"][:, 0], [0, 0.5, 1, 1.5, 2]), f"own format: time {s['time'][:, 0]}")
        check(np.array_equal(s["signals"][0, 0]["values"][:, 0], [0, 0.5, 1, 1.5, 2]), "own format: values")
    # --format csv overrides the sink's own mat.
    status, out, err = run(d2, "--out", str(tmp / "own_csv"), "--format", "csv")
    check(status == 0 and (tmp / "own_csv" / "own.csv").exists() and not (tmp / "own_csv" / "own.mat").exists(),
          "--format csv: expected own.csv and no own.mat")


def failed_run(tmp):
    diagram = SOURCE / "tests" / "cli" / "bad" / "singular_midway.json"
    status, _, err = run(diagram, "--out", str(tmp / "fail_csv"))
    check(status == 1, f"failed run (CSV): exit {status}")
    status, _, err = run(diagram, "--out", str(tmp / "fail_mat"), "--format", "mat")
    check(status == 1, f"failed run (MAT): exit {status}: {err}")
    check("run failed" in err, f"failed run (MAT): {err}")
    check((tmp / "fail_mat" / "x.mat").exists(), "failed run: no x.mat")
    if (tmp / "fail_mat" / "x.mat").exists():
        header, m = read_csv(tmp / "fail_csv" / "x.csv")
        check(m.shape[0] == 5, f"failed run: the CSV has {m.shape[0]} rows, expected steps 0..4")
        same_as_csv(tmp / "fail_mat" / "x.mat", tmp / "fail_csv" / "x.csv", "x", "x", "failed run")


def samples():
    # 60 samples at uneven times; three signals of different scales.
    t = np.cumsum(np.r_[0.0, 0.013 + 0.007 * (np.arange(59) % 3)])
    return np.column_stack([t, np.sin(3 * t) + 0.1, 1e-3 * np.cos(2 * t), np.exp(t) / 3])


def write_csv(path, m, names):
    with open(path, "w") as f:
        f.write(",".join(names) + "\n")
        for row in m:
            f.write(",".join(repr(float(x)) for x in row) + "\n")


def playback(tmp, name, params):
    """The log of FromWorkspace(params) -> ToWorkspace on a grid that is not the samples'."""
    blocks = [{"name": "src", "type": "FromWorkspace", "params": params}, {"name": "log", "type": "ToWorkspace"}]
    d = write_diagram(tmp, name, blocks, [{"from": "src", "to": "log"}], {"dt": 0.0037, "t_final": 1.3})
    status, _, err = run(d, "--out", str(tmp / ("out_" + name)))
    check(status == 0, f"{name}: exits {status}: {err}")
    if status != 0:
        return None
    return (tmp / ("out_" + name) / "log.csv").read_text()


def scipy_files(tmp):
    m = samples()
    write_csv(tmp / "traj.csv", m, ["t", "a", "b", "c"])
    t, u = m[:, :1], m[:, 1:]
    structure = {"time": t, "signals": {"values": u, "dimensions": 3}, "blockName": "model/To Workspace"}
    sio.savemat(str(tmp / "v5.mat"), {"traj": m})
    sio.savemat(str(tmp / "v7.mat"), {"traj": m, "simout": structure}, do_compression=True)
    sio.savemat(str(tmp / "v5s.mat"), {"simout": structure})
    raw = (tmp / "v7.mat").read_bytes()
    check(int.from_bytes(raw[128:132], "little") == 15, "v7.mat's first element is not miCOMPRESSED (15)")
    for interpolation in ("linear", "zoh"):
        for after in ("hold", "extrapolate"):
            common = {"interpolation": interpolation, "after_final": after}
            want = playback(tmp, f"csv_{interpolation}_{after}", {"file": "traj.csv", **common})
            want_cols = playback(tmp, f"csvc_{interpolation}_{after}", {"file": "traj.csv", "columns": ["c", "a"], **common})
            cases = [("v5", {"file": "v5.mat"}, want),
                     ("v7", {"file": "v7.mat", "variable": "traj"}, want),
                     ("v7s", {"file": "v7.mat", "variable": "simout"}, want),
                     ("v5s", {"file": "v5s.mat"}, want),
                     ("v7cols", {"file": "v7.mat", "variable": "traj", "columns": [3, 1]}, want_cols),
                     ("v5scols", {"file": "v5s.mat", "columns": [3, 1]}, want_cols)]
            for label, params, expected in cases:
                got = playback(tmp, f"{label}_{interpolation}_{after}", {**params, **common})
                check(got is not None and got == expected,
                      f"FromWorkspace {label} ({interpolation}, {after}): the log differs from the CSV file's")


def shipped_circle(tmp):
    csv = SOURCE / "diagrams" / "scara" / "data" / "circle.csv"
    mat = SOURCE / "diagrams" / "scara" / "data" / "circle.mat"
    header, m = read_csv(csv)
    data = sio.loadmat(str(mat))
    names = [k for k in data if not k.startswith("__")]
    check(names == ["circle"], f"circle.mat holds {names}")
    if "circle" in data:
        check(np.array_equal(data["circle"], m), "circle.mat differs from circle.csv")
    # The variant reading circle.mat runs bit for bit as the one reading circle.csv (a short run:
    # the same steps, the same numbers; its logs are MAT-files).
    scara = SOURCE / "diagrams" / "scara"
    status, _, err = run(scara / "jacobian_inverse.json", "--t-final", "0.3", "--out", str(tmp / "ji_csv"))
    check(status == 0, f"jacobian_inverse.json exits {status}: {err}")
    status, _, err = run(scara / "jacobian_inverse_mat.json", "--t-final", "0.3", "--out", str(tmp / "ji_mat"))
    check(status == 0, f"jacobian_inverse_mat.json exits {status}: {err}")
    if status == 0:
        for log in ("log_q", "log_x", "log_error"):
            same_as_csv(tmp / "ji_mat" / (log + ".mat"), tmp / "ji_csv" / (log + ".csv"), log, log,
                        "jacobian_inverse_mat " + log)


def refusals(tmp):
    m = samples()
    bad = m.copy()
    bad[4, 0] = bad[2, 0]
    nan = m.copy()
    nan[6, 2] = np.nan
    sio.savemat(str(tmp / "bad_time.mat"), {"traj": bad})
    sio.savemat(str(tmp / "bad_nan.mat"), {"traj": nan}, do_compression=True)
    sio.savemat(str(tmp / "two.mat"), {"traj": m, "gains": np.ones((1, 2))})
    sio.savemat(str(tmp / "int.mat"), {"traj": m.astype(np.int32)})
    sio.savemat(str(tmp / "cells.mat"), {"traj": np.array([[1.0, "a"]], dtype=object)})
    sio.savemat(str(tmp / "nosignals.mat"), {"simout": {"time": m[:, :1], "values": m[:, 1:]}})
    sio.savemat(str(tmp / "rows.mat"), {"simout": {"time": m[:5, :1], "signals": {"values": m[:, 1:]}}})
    (tmp / "text.mat").write_text("t,x\n0,1\n")
    cases = [
        ({"file": "text.mat"}, ["text.mat", "is not a MAT-file", "block 'src'", "parameter 'file'"]),
        ({"file": "two.mat", "variable": "trajj"}, ["two.mat", "has no variable 'trajj'", "did you mean 'traj'",
                                                     "parameter 'variable'"]),
        ({"file": "two.mat"}, ["holds 2 variables", "'variable'"]),
        ({"file": "int.mat"}, ["int.mat", "variable 'traj' is a 60 x 4 int32 matrix, not a real double matrix"]),
        ({"file": "cells.mat"}, ["variable 'traj' is a 1 x 2 cell array"]),
        ({"file": "nosignals.mat"}, ["variable 'simout' is a struct without the field signals"]),
        ({"file": "rows.mat"}, ["signals.values has 60 rows but time has 5 samples"]),
        ({"file": "bad_time.mat"}, ["bad_time.mat", "variable 'traj', row 5", "does not come after"]),
        ({"file": "bad_nan.mat"}, ["bad_nan.mat", "variable 'traj', row 7", "column 3 (data column 2) is NaN"]),
        ({"file": "two.mat", "variable": "traj", "columns": [4]}, ["parameter 'columns'", "4 is not a data column"]),
    ]
    for i, (params, expected) in enumerate(cases):
        blocks = [{"name": "src", "type": "FromWorkspace", "params": params}, {"name": "log", "type": "ToWorkspace"}]
        d = write_diagram(tmp, f"refused{i}", blocks, [{"from": "src", "to": "log"}])
        status, _, err = run(d, "--out", str(tmp / f"refused{i}"))
        check(status == 2, f"refusal {params}: exit {status}, expected 2: {err}")
        for text in expected:
            check(text in err, f"refusal {params}: expected '{text}' in: {err}")
    d = write_diagram(tmp, "fmt", [{"name": "c", "type": "Clock"}, {"name": "log", "type": "ToWorkspace"}],
                      [{"from": "c", "to": "log"}])
    status, _, err = run(d, "--format", "matt")
    check(status == 2 and "--format" in err and "did you mean 'mat'" in err, f"--format matt: exit {status}: {err}")


def main():
    with tempfile.TemporaryDirectory(prefix="blockrun_matfile_") as folder:
        tmp = pathlib.Path(folder)
        round_trip(tmp)
        failed_run(tmp)
        scipy_files(tmp)
        shipped_circle(tmp)
        refusals(tmp)
    if failures:
        print(f"{len(failures)} check(s) failed")
        return 1
    print("all MAT-file checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
