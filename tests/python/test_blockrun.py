# import blockrun (tools/python/, docs/python.md): the same results and messages as the program,
# logs as NumPy views, reruns, stepping, the GIL released, blocks written in Python, sweeps.
import json
import os
import signal
import subprocess
import threading

import numpy as np
import pytest

import blockrun

SCARA = "diagrams/scara/jacobian_inverse.json"


def read_csv(path):
    with open(path) as f:
        header = f.readline().rstrip("\n").split(",")
        rows = [[float(x) for x in line.split(",")] for line in f if line.strip()]
    return header, np.array(rows, dtype=np.float64)


def run_program(program, *args, cwd=None):
    return subprocess.run([program, *args], capture_output=True, text=True, cwd=cwd)


# ---- the same results and messages as the program ----------------------------------------------

def test_scara_part_1_logs_are_bit_identical_to_the_programs_csv(source, program, tmp_path):
    done = run_program(program, SCARA, "--out", str(tmp_path), "--quiet", cwd=source)
    assert done.returncode == 0, done.stderr
    r = blockrun.load(source / SCARA).run()
    assert sorted(r.logs) == ["log_error", "log_q", "log_x", "scope_error", "scope_q"]
    for name, log in r.logs.items():
        header, rows = read_csv(tmp_path / f"{name}.csv")
        assert header == ["t"] + log.labels
        assert log.values.shape == (5001, len(log.labels))
        assert np.array_equal(log.t, rows[:, 0]), name
        assert np.array_equal(log.values, rows[:, 1:]), name


def test_logs_are_read_only_views_of_the_runs_memory(source):
    log = blockrun.load(source / SCARA).run(t_final=0.01)["log_q"]
    t, values = log.t, log.values
    assert t.dtype == values.dtype == np.float64
    assert not values.flags.owndata and not values.flags.writeable
    # one block of rows [t, q1..q4], where the run wrote them
    assert values.__array_interface__["data"][0] == t.__array_interface__["data"][0] + 8
    assert values.strides == (5 * 8, 8) and t.strides == (5 * 8,)
    assert t.tolist() == pytest.approx([0.001 * k for k in range(11)], abs=1e-15)
    frame = log.to_pandas()
    assert list(frame.columns) == ["q1", "q2", "q3", "q4"] and frame.index.name == "t"
    assert frame["q3"].iloc[0] == values[0, 2]


def test_a_refused_diagram_is_a_diagram_error_with_the_programs_message(source, program):
    bad = "tests/cli/bad/bad_param_type.json"
    done = run_program(program, bad, cwd=source)
    with pytest.raises(blockrun.DiagramError) as caught:
        blockrun.load(bad).run()
    e = caught.value
    assert isinstance(e, ValueError)
    assert done.returncode == 2
    assert done.stderr == "blockrun: error: " + str(e) + "\n"
    assert (e.file, e.line, e.column, e.block, e.parameter, e.port) == (bad, 7, 23, "g", "gain", None)


def test_an_unknown_type_names_the_nearest_one():
    with pytest.raises(blockrun.DiagramError) as caught:
        blockrun.loads('{"blockrun": 1, "name": "x", "simulation": {"dt": 0.1, "t_final": 1},\n'
                       ' "blocks": [{"name": "g", "type": "Gian"}], "links": []}')
    e = caught.value
    assert e.file == "<string>" and e.line == 2 and e.block == "g"
    assert "Gain" in e.hint


def test_a_failing_run_is_a_run_error_with_the_logs_up_to_the_failing_step(source, program, tmp_path):
    bad = "tests/cli/bad/singular_midway.json"
    done = run_program(program, bad, "--quiet", "--out", str(tmp_path), cwd=source)
    with pytest.raises(blockrun.RunError) as caught:
        blockrun.load(bad).run()
    e = caught.value
    assert isinstance(e, RuntimeError)
    assert done.returncode == 1
    assert done.stderr == "blockrun: run failed: " + str(e) + "\n"
    assert (e.block, e.step, e.time) == ("solve", 5, 0.5)
    x = e.result["x"]
    assert x.t.tolist() == pytest.approx([0, 0.1, 0.2, 0.3, 0.4])
    assert x.values[4, 1] == pytest.approx(1 / (1 - 2 * 0.4), rel=1e-12)


# ---- compiled once, run many times; stepped ---------------------------------------------------

def test_a_compiled_diagram_runs_again_from_its_initial_states(source):
    sim = blockrun.load(source / SCARA).compile(set={"K": 500}, t_final=0.2)
    first = sim.run()
    kept = first["log_error"].values.copy()
    second = sim.run()
    assert np.array_equal(second["log_error"].values, kept)
    assert np.array_equal(first["log_error"].values, kept)  # the first result is its own
    other_k = blockrun.load(source / SCARA).run(set={"K": 100}, t_final=0.2)
    assert not np.array_equal(other_k["log_error"].values, kept)


def test_set_re_sets_parameters_without_compiling_and_runs_as_a_fresh_compile(source):
    d = blockrun.load(source / SCARA)
    sim = d.compile(set={"K": 500}, t_final=0.2)
    before = sim.run()["log_error"].values.copy()
    sim.set(K=100)
    assert sim.parameters == {"K": 100}
    again = sim.run()
    fresh = d.run(set={"K": 100}, t_final=0.2)
    for name in fresh.logs:
        assert np.array_equal(again[name].values, fresh[name].values), name
    assert not np.array_equal(again["log_error"].values, before)
    # run(set=...) re-sets too, and keeps the value; a dict does what keywords do
    q0 = [0.9, -0.9, 0.6, 0.0]
    sim.run(set={"K": 500, "q0": np.array(q0)})
    assert sim.parameters == {"K": 500, "q0": q0}
    sim.set({"q0": [0.95170261203685502, -0.94610728878163164, 0.6, -0.0055953232552233834]})
    assert np.array_equal(sim.run()["log_error"].values, before)


def test_a_value_that_changes_a_size_is_refused_and_the_compiled_diagram_kept():
    d = blockrun.from_dict({
        "blockrun": 1, "name": "sized", "simulation": {"dt": 0.1, "t_final": 1},
        "parameters": {"v": [1, 2], "K": 2},
        "blocks": [{"name": "c", "type": "Constant", "params": {"value": "$v"}},
                   {"name": "g", "type": "Gain", "params": {"gain": "$K"}}, {"name": "log", "type": "ToWorkspace"}],
        "links": [{"from": "c", "to": "g"}, {"from": "g", "to": "log"}]})
    sim = d.compile()
    sim.set(v=[3, 4])
    assert sim.run()["log"].values[-1].tolist() == [6, 8]
    with pytest.raises(blockrun.DiagramError) as caught:
        sim.set(K=3, v=[1, 2, 3])
    assert str(caught.value).startswith("<string>:16:6: block 'c' (Constant): the new parameter values change the size of "
                                        "its output 'out' from 2x1 to 3x1; compile again")
    assert caught.value.block == "c"
    assert caught.value.hint == "a compiled diagram keeps its signals' sizes, ports, states and sample times"
    assert sim.parameters == {"v": [3, 4]}  # neither K nor v changed
    assert sim.run()["log"].values[-1].tolist() == [6, 8]
    with pytest.raises(blockrun.DiagramError, match="unknown parameter 'Kp'"):
        sim.set(Kp=3)


def test_a_dropped_results_log_memory_is_reused_by_the_next_run(source):
    sim = blockrun.load(source / SCARA).compile(t_final=0.05)
    address = sim.run()["log_q"].values.__array_interface__["data"][0]  # the Result is dropped here
    again = sim.run()["log_q"].values
    assert again.__array_interface__["data"][0] == address
    kept = sim.run()  # held: the next run takes memory of its own
    other = sim.run()
    assert kept["log_q"].values.__array_interface__["data"][0] != other["log_q"].values.__array_interface__["data"][0]
    assert np.array_equal(kept["log_q"].values, other["log_q"].values)


def test_ctrl_c_interrupts_a_run_with_the_logs_so_far():
    d = blockrun.from_dict({
        "blockrun": 1, "name": "long", "simulation": {"dt": 1e-3, "t_final": 1e6},
        "blocks": [{"name": "clk", "type": "Clock"}, {"name": "log", "type": "ToWorkspace", "params": {"decimation": 1000}}],
        "links": [{"from": "clk", "to": "log"}]})
    timer = threading.Timer(0.2, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt) as caught:
            d.run()  # 10^9 steps: many seconds without Ctrl-C, however fast the machine
    finally:
        timer.cancel()
    r = caught.value.result
    assert not r.completed and 0 < r.steps_run < 1_000_000_001
    t = r["log"].t
    assert len(t) >= 1 and t[-1] <= r.steps_run * 1e-3
    assert "interrupted after t = " in str(caught.value)


def interrupted_after(seconds, call):
    """call() with a SIGINT sent to the process after `seconds`: its KeyboardInterrupt."""
    timer = threading.Timer(seconds, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt) as caught:
            call()
    finally:
        timer.cancel()
    return caught.value


def test_ctrl_c_pauses_advance_to_where_it_stopped_and_the_run_goes_on():
    d = blockrun.from_dict({
        "blockrun": 1, "name": "long", "simulation": {"dt": 1e-3, "t_final": 1e6},
        "blocks": [{"name": "clk", "type": "Clock"}, {"name": "log", "type": "ToWorkspace", "params": {"decimation": 1000}}],
        "links": [{"from": "clk", "to": "log"}]})
    sim = d.compile()
    e = interrupted_after(0.2, lambda: sim.advance_to(1e6))  # 10^9 steps: many seconds without Ctrl-C
    assert "interrupted after t = " in str(e) and e.result is None
    stopped = sim.time
    assert 0 < stopped < 1e6
    assert sim.signal("clk") == stopped  # the clock's output at the last step run
    sim.advance_to(stopped + 1.0)  # goes on from there: 1000 steps more
    assert sim.time == pytest.approx(stopped + 1.0)
    r = sim.end()
    assert not r.completed and r.steps_run == round(sim.time / 1e-3) + 1
    t = r["log"].t
    assert np.array_equal(t, np.arange(len(t)) * 1.0)  # every 1000th step, none lost or doubled at the pause
    assert t[-1] <= sim.time


def test_ctrl_c_stops_a_sweep_keeping_the_cases_that_finished(tmp_path):
    diagram = tmp_path / "d.json"
    diagram.write_text(json.dumps({
        "blockrun": 1, "name": "d", "simulation": {"dt": 1e-3, "t_final": 10}, "parameters": {"a": 1},
        "blocks": [{"name": "c", "type": "Constant", "params": {"value": "$a"}},
                   {"name": "log", "type": "ToWorkspace", "params": {"decimation": 1000}}],
        "links": [{"from": "c", "to": "log"}]}))
    sweep = tmp_path / "s.json"
    sweep.write_text(json.dumps({  # 10^5 cases of 10^4 steps: 10^9 steps, many seconds without Ctrl-C
        "blockrun_sweep": 1, "diagram": str(diagram),
        "random": {"cases": 100000, "seed": 1, "params": {"a": {"uniform": [0, 1]}}},
        "metrics": {"a_final": {"log": "log", "reduce": "final"}}}))
    out = tmp_path / "out"
    e = interrupted_after(0.5, lambda: blockrun.sweep(sweep, jobs=1, out=out))
    columns = e.result
    finished = len(columns["case"])
    assert 0 < finished < 100000
    assert f"the sweep was interrupted: {finished} of 100000 cases finished, kept in {out / 'journal.csv'}" == str(e)
    assert columns["case"].tolist() == list(range(finished))  # one thread: the first cases, in order
    assert columns["status"].tolist() == ["ok"] * finished
    assert np.array_equal(columns["a_final"], columns["a"])
    assert not (out / "results.csv").exists()  # as blockrun sweep: the rows are in the journal
    with open(out / "journal.csv") as f:
        lines = [line for line in f.read().split("\n") if line.strip("\0")]
    assert len(lines) == 1 + finished


def test_advance_to_steps_the_run_and_ends_it_as_a_whole_run(source):
    d = blockrun.load(source / SCARA)
    whole = d.run(t_final=0.2)
    sim = d.compile(t_final=0.2)
    sim.advance_to(0.1)
    assert sim.time == pytest.approx(0.1)
    assert np.array_equal(sim.signal("q"), whole["log_q"].values[100])  # q at t = 0.1
    sim.advance_to(0.2)
    stepped = sim.end()
    for name in whole.logs:
        assert np.array_equal(stepped[name].values, whole[name].values), name


def test_signal_is_an_outputs_current_value():
    d = blockrun.loads(json.dumps({
        "blockrun": 1, "name": "clock", "simulation": {"dt": 0.5, "t_final": 2},
        "blocks": [{"name": "clk", "type": "Clock"}, {"name": "v", "type": "Constant", "params": {"value": [1, 2, 3]}},
                   {"name": "log", "type": "ToWorkspace"}],
        "links": [{"from": "clk", "to": "log"}]}))
    sim = d.compile()
    sim.advance_to(1.0)
    assert sim.time == 1.0
    assert sim.signal("clk.out") == 1.0 and sim.signal("clk") == 1.0
    assert sim.signal("v").tolist() == [1, 2, 3]
    with pytest.raises(blockrun.DiagramError) as caught:
        sim.signal("clk.ot")
    assert "'out'" in caught.value.hint
    assert len(sim.end()["log"]) == 3


# ---- the GIL ------------------------------------------------------------------------------------

def test_a_run_lets_other_python_threads_run(source):
    # The Python block hits at t = 0 and at t_final only; between them 10^8 steps of C++ run
    # (seconds). With the GIL released the helper thread gets in between, marks, and presses
    # Ctrl-C, so the run ends early and the marks are in this order; with the GIL held the helper
    # could only get in at the last hit, after the whole run. No timing decides the outcome: the
    # run lasts until the helper has run.
    order = []
    inside = threading.Event()

    class Marker:
        inputs = ["u"]
        outputs = ["y"]

        def output(self, t, u):
            order.append(("run", t))
            inside.set()
            return u

    def helper():
        if inside.wait(60):
            order.append(("helper", None))
            os.kill(os.getpid(), signal.SIGINT)

    blockrun.register(Marker, name="TestMarker")
    d = blockrun.from_dict({
        "blockrun": 1, "name": "gil", "simulation": {"dt": 1e-3, "t_final": 1e5},
        "blocks": [{"name": "s", "type": "Sine"}, {"name": "g", "type": "Gain", "params": {"gain": 2}},
                   {"name": "m", "type": "TestMarker", "sample_time": 1e5}, {"name": "end", "type": "Terminator"}],
        "links": [{"from": "s", "to": "g"}, {"from": "g", "to": "m"}, {"from": "m", "to": "end"}]})
    sim = d.compile()
    other = threading.Thread(target=helper)
    other.start()
    try:
        with pytest.raises(KeyboardInterrupt) as caught:
            sim.run()
    finally:
        inside.set()
        other.join()
    assert order == [("run", 0.0), ("helper", None)]
    assert not caught.value.result.completed


def test_two_threads_give_what_one_gives(source):
    d = blockrun.load(source / SCARA)
    expected = [d.run(set={"K": k}, t_final=0.3)["log_error"].values.copy() for k in (200, 800)]
    got = [None, None]

    def run(i, k):
        got[i] = d.run(set={"K": k}, t_final=0.3)["log_error"].values

    threads = [threading.Thread(target=run, args=(i, k)) for i, k in enumerate((200, 800))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert all(np.array_equal(g, e) for g, e in zip(got, expected))


# ---- blocks written in Python -----------------------------------------------------------------

def chain(source_block, block, dt=0.01, t_final=0.1, solver=None):
    simulation = {"dt": dt, "t_final": t_final}
    if solver:
        simulation["solver"] = solver
    return blockrun.from_dict({
        "blockrun": 1, "name": "chain", "simulation": simulation,
        "blocks": [dict(source_block, name="src"), dict(block, name="b"), {"name": "log", "type": "ToWorkspace"}],
        "links": [{"from": "src", "to": "b"}, {"from": "b", "to": "log"}]})


class Square:
    """y = scale * u.^2, element by element."""
    inputs = ["u"]
    outputs = ["y"]
    parameters = {"scale": 1.0}

    def output(self, t, u):
        return self.scale * u * u


def test_a_stateless_python_block_computes_what_the_cpp_blocks_do():
    blockrun.register(Square, name="TestSquare")
    assert "TestSquare" in blockrun.blocks()
    assert "y = scale * u.^2" in blockrun.describe("TestSquare")
    assert "TestSquare" in json.dumps(blockrun.schema())
    sine = {"type": "Sine", "params": {"amplitude": [1, 2]}}
    python = chain(sine, {"type": "TestSquare", "params": {"scale": 3}}).run()["log"].values
    cpp = chain(sine, {"type": "Fcn", "params": {"expression": "3*u1*u1"}}).run()["log"].values
    assert python.shape == (11, 2)
    assert np.allclose(python[:, 0], cpp[:, 0], rtol=0, atol=1e-15)
    assert np.allclose(python[:, 1], 3 * (2 * np.sin(np.arange(11) * 0.01)) ** 2, rtol=1e-14, atol=0)


class Decay:
    """x' = -a x, y = x."""
    inputs = []
    outputs = ["y"]
    parameters = {"a": 1.0}
    states = {"x": 1.0}

    def derivatives(self, t, x):
        return -self.a * x

    def output(self, t, x):
        return x[0]


def test_a_continuous_python_block_is_integrated_as_the_cpp_one():
    blockrun.register(Decay, name="TestDecay")
    d = blockrun.from_dict({
        "blockrun": 1, "name": "decay", "simulation": {"dt": 0.1, "t_final": 1, "solver": "ode4"},
        "blocks": [{"name": "b", "type": "TestDecay", "params": {"a": 2}}, {"name": "log", "type": "ToWorkspace"},
                   {"name": "x", "type": "Integrator", "params": {"initial": 1}}, {"name": "k", "type": "Gain", "params": {"gain": -2}},
                   {"name": "log_cpp", "type": "ToWorkspace"}],
        "links": [{"from": "b", "to": "log"}, {"from": "x", "to": ["k", "log_cpp"]}, {"from": "k", "to": "x"}]})
    r = d.run()
    assert np.array_equal(r["log"].values, r["log_cpp"].values)
    assert r["log"].values[-1, 0] == pytest.approx(np.exp(-2.0), rel=1e-4)  # RK4, h = 0.1


class Counter:
    """x_{k+1} = x_k + u, y = x."""
    inputs = ["u"]
    outputs = ["y"]
    discrete_states = {"x": 10}
    feedthrough = []

    def update(self, t, x, u):
        return x + u

    def output(self, t, x, u):
        return x[0]


def test_a_discrete_python_block_breaks_a_loop_and_counts():
    blockrun.register(Counter, name="TestCounter")
    d = blockrun.from_dict({
        "blockrun": 1, "name": "count", "simulation": {"dt": 1, "t_final": 4},
        "blocks": [{"name": "c", "type": "TestCounter"}, {"name": "one", "type": "Constant", "params": {"value": 1}},
                   {"name": "s", "type": "Sum"}, {"name": "log", "type": "ToWorkspace"}],
        "links": [{"from": "c", "to": ["s.in1", "log"]}, {"from": "one", "to": "s.in2"}, {"from": "s", "to": "c"}]})
    # x_{k+1} = x_k + (x_k + 1): 10, 21, 43, 87, 175
    assert d.run()["log"].values[:, 0].tolist() == [10, 21, 43, 87, 175]


def test_a_python_exception_is_a_run_failure_naming_the_block_and_step():
    class Breaks:
        inputs = ["u"]
        outputs = ["y"]

        def output(self, t, u):
            if t > 0.025:
                raise ZeroDivisionError("on purpose")
            return u

    blockrun.register(Breaks, name="TestBreaks")
    with pytest.raises(blockrun.RunError) as caught:
        chain({"type": "Clock"}, {"type": "TestBreaks"}).run()
    e = caught.value
    assert e.block == "b" and e.step == 3
    assert "output() raised ZeroDivisionError: on purpose" in str(e)
    assert len(e.result["log"]) == 3


def test_a_class_without_its_method_is_refused():
    class NoOutput:
        outputs = ["y"]

    with pytest.raises(blockrun.DiagramError, match="has no method output"):
        blockrun.register(NoOutput)


# ---- sweeps -------------------------------------------------------------------------------------

def test_sweep_returns_results_csv_as_columns(source, program, tmp_path):
    sweep = tmp_path / "k.json"
    sweep.write_text(json.dumps({
        "blockrun_sweep": 1, "diagram": str(source / SCARA), "grid": {"K": [100, 1000]},
        "metrics": {"e_final": {"log": "log_error", "reduce": "final_norm", "columns": ["ex", "ey", "ez"]}}}))
    # t_final stays the diagram's: 5 s, two cases
    columns = blockrun.sweep(sweep, jobs=2, out=tmp_path / "out")
    assert list(columns) == ["case", "seed", "K", "e_final", "status", "message"]
    assert columns["K"].tolist() == [100, 1000]
    assert columns["status"].tolist() == ["ok", "ok"]
    header, rows = read_csv_columns(tmp_path / "out" / "results.csv")
    assert columns["e_final"].tolist() == [float(v) for v in rows[header.index("e_final")]]
    assert columns["e_final"][1] < columns["e_final"][0]


def read_csv_columns(path):
    import csv
    with open(path) as f:
        lines = list(csv.reader(f))
    return lines[0], list(zip(*lines[1:]))


# ---- events ---------------------------------------------------------------------------------------

def test_events_are_the_runs_event_log():
    # A Step at 0.5005 s (between grid times) integrated twice: one time event, exactly there.
    d = blockrun.from_dict({
        "blockrun": 1, "name": "step_twice",
        "simulation": {"dt": 0.01, "t_final": 1, "solver": "ode45", "rtol": 1e-10, "atol": 1e-12},
        "blocks": [{"name": "s", "type": "Step", "params": {"time": 0.5005}},
                   {"name": "i1", "type": "Integrator"}, {"name": "i2", "type": "Integrator"},
                   {"name": "log", "type": "ToWorkspace"}],
        "links": [{"from": "s", "to": "i1"}, {"from": "i1", "to": "i2"}, {"from": "i2", "to": "log"}]})
    r = d.run()
    assert r.events == [(0.5005, "s", "time", "step")]
    assert abs(r["log"].values[-1, 0] - 0.4995 ** 2 / 2) < 1e-9


# ---- control design: linearize and trim ------------------------------------------------------------

def cubic(x0=1.5):
    """x' = u - x^3 from x0, u a Constant 0, x logged."""
    return blockrun.from_dict({
        "blockrun": 1, "name": "cubic", "simulation": {"dt": 0.1, "t_final": 1, "solver": "ode45"},
        "blocks": [{"name": "u", "type": "Constant", "params": {"value": 0}},
                   {"name": "cube", "type": "Product", "params": {"ops": "***"}},
                   {"name": "dx", "type": "Sum", "params": {"signs": "+-"}},
                   {"name": "x", "type": "Integrator", "params": {"initial": x0}},
                   {"name": "log", "type": "ToWorkspace"}],
        "links": [{"from": "u", "to": "dx.in1"}, {"from": "cube", "to": "dx.in2"}, {"from": "dx", "to": "x"},
                  {"from": "x", "to": ["cube.in1", "cube.in2", "cube.in3", "log"]}]})


def test_linearize_a_transfer_function_in_feedback_is_the_closed_loop():
    # r -> e = r - y -> 2 -> 1/(s^2 + 3s + 2) -> y: T(s) = 2/(s^2 + 3s + 4).
    d = blockrun.from_dict({
        "blockrun": 1, "name": "loop", "simulation": {"dt": 0.1, "t_final": 1, "solver": "ode45"},
        "blocks": [{"name": "r", "type": "Constant", "params": {"value": 1}},
                   {"name": "e", "type": "Sum", "params": {"signs": "+-"}},
                   {"name": "K", "type": "Gain", "params": {"gain": 2}},
                   {"name": "plant", "type": "TransferFunction", "params": {"numerator": [1], "denominator": [1, 3, 2]}}],
        "links": [{"from": "r", "to": "e.in1"}, {"from": "e", "to": "K"}, {"from": "K", "to": "plant"},
                  {"from": "plant", "to": "e.in2"}]})
    lin = blockrun.linearize(d, inputs="r", outputs=["plant.y"])
    assert lin["A"].shape == (2, 2) and lin["A"].dtype == np.float64
    assert lin["states"] == ["plant[1]", "plant[2]"]
    assert (lin["inputs"], lin["outputs"], lin["sample_time"], lin["t"]) == (["r.out[1]"], ["plant.y[1]"], 0, 0)
    for s in (0, 1j, 0.5 + 2j, 10j):
        got = (lin["C"] @ np.linalg.solve(s * np.eye(2) - lin["A"], lin["B"]) + lin["D"])[0, 0]
        assert abs(got - 2 / (s * s + 3 * s + 4)) <= 1e-10 * abs(2 / (s * s + 3 * s + 4))


def test_trim_then_linearize_about_the_operating_point(tmp_path):
    d = cubic(0)
    t = blockrun.trim(d, free="u", fix={"x": 1.5}, out=tmp_path / "op.json")
    assert t["converged"] and t["unknowns"] == t["equations"] == 1
    assert t["u"][0] == pytest.approx(3.375, abs=1e-10) and t["x"][0] == 1.5
    assert t["op"]["inputs"]["u.out"][0] == pytest.approx(3.375, abs=1e-10)
    assert json.loads((tmp_path / "op.json").read_text()) == t["op"]
    lin = blockrun.linearize(d, ["u"], ["x", "cube"], op=tmp_path / "op.json")
    assert lin["A"][0, 0] == pytest.approx(-6.75, abs=1e-9)  # -3 x^2 at x = 1.5
    assert lin["C"][1, 0] == pytest.approx(6.75, abs=1e-9)
    assert lin["B"][0, 0] == pytest.approx(1, abs=1e-9)
    # From the initial state x = 0 instead: A = -3 * 0^2.
    lin = blockrun.linearize(d, "u", "x")
    assert lin["A"][0, 0] == pytest.approx(0, abs=1e-9) and lin["t"] == 0


def test_runs_from_an_operating_point_are_the_programs_runs_with_op(program, tmp_path):
    # x_{k+1} = x_k + K from 0, logged, and a trim's free input held (op.json "inputs").
    (tmp_path / "count.json").write_text(json.dumps({
        "blockrun": 1, "name": "count", "simulation": {"dt": 0.1, "t_final": 1}, "parameters": {"K": 1},
        "blocks": [{"name": "x", "type": "UnitDelay"}, {"name": "next", "type": "Sum"},
                   {"name": "k", "type": "Constant", "params": {"value": "$K"}}, {"name": "log", "type": "ToWorkspace"}],
        "links": [{"from": "x", "to": ["next.in1", "log"]}, {"from": "k", "to": "next.in2"}, {"from": "next", "to": "x"}]}))
    saved = run_program(program, str(tmp_path / "count.json"), "--save-op", "0.5", "--out", str(tmp_path / "a"), "--quiet")
    assert saved.returncode == 0, saved.stderr
    op = tmp_path / "a" / "op.json"
    again = run_program(program, str(tmp_path / "count.json"), "--op", str(op), "--out", str(tmp_path / "b"), "--quiet")
    assert again.returncode == 0, again.stderr
    _, rows = read_csv(tmp_path / "b" / "log.csv")
    d = blockrun.load(tmp_path / "count.json")
    r = d.run(op=op)
    assert np.array_equal(r["log"].t, rows[:, 0]) and np.array_equal(r["log"].values, rows[:, 1:])
    assert r["log"].t[0] == 0.5 and r["log"].t[1] == pytest.approx(0.6) and list(r["log"].values[:2, 0]) == [5, 6]
    sim = d.compile(op=op)
    assert sim.time == 0.5
    for _ in range(2):  # each run starts from the operating point again
        r = sim.run()
        assert np.array_equal(r["log"].values, rows[:, 1:]) and sim.time == 1
    sim.advance_to(0.7)
    assert sim.time == pytest.approx(0.7) and sim.signal("x") == 7
    assert list(sim.run(set={"K": 2})["log"].values[:3, 0]) == [5, 7, 9]
    # The trim's op.json: its free input u held at 3.375 keeps x at the equilibrium 1.5.
    blockrun.trim(cubic(0), free="u", fix={"x": 1.5}, out=tmp_path / "eq.json")
    x = cubic(0).run(op=tmp_path / "eq.json")["log"].values[:, 0]
    assert np.all(np.abs(x - 1.5) < 1e-9)
    with pytest.raises(blockrun.DiagramError) as caught:
        d.compile(op=tmp_path / "missing.json")
    assert "missing.json" in str(caught.value)


def test_linearize_and_trim_refusals_are_diagram_errors():
    with pytest.raises(blockrun.DiagramError) as caught:
        blockrun.linearize(cubic(), inputs="cub", outputs="x")
    assert "no block 'cub' with an output in the diagram" in str(caught.value)
    assert caught.value.hint == "did you mean 'cube'?"
    with pytest.raises(blockrun.DiagramError) as caught:
        blockrun.trim(cubic(), targets={"x": 1}, fix={"x": 1.5})
    assert "more equations (2: 1 x' = 0 and 1 targets) than unknowns (0:" in str(caught.value)
    with pytest.raises(blockrun.DiagramError):
        blockrun.linearize(cubic(), "u", "x", op="op.json", at=0.5)


def test_a_trim_that_cannot_converge_is_a_run_error_with_its_result():
    d = blockrun.from_dict({
        "blockrun": 1, "name": "ramp", "simulation": {"dt": 0.1, "t_final": 1, "solver": "ode45"},
        "blocks": [{"name": "one", "type": "Constant", "params": {"value": 1}}, {"name": "x", "type": "Integrator"}],
        "links": [{"from": "one", "to": "x"}]})
    with pytest.raises(blockrun.RunError) as caught:
        blockrun.trim(d)
    assert caught.value.result["remaining"] == ["x' of x[1] = 1"]
    assert not caught.value.result["converged"]
