#!/usr/bin/env python3
"""The Python module's costs (docs/python.md), measured, not tested:

1. d.run() of SCARA Part 1 (5 s, 5001 steps) against the same compile + Simulator::run in C++
   alone (blockrun._blockrun._cpp_seconds_per_run: no Python in its loop).
2. SCARA Part 1 cut to t_final = 0.1 s run 100 times: a compiled diagram's sim.run() against
   load + compile + run each time; and with a new K each run, sim.run(set=) (no recompile)
   against d.run(set=) (compile + run).
3. Four runs of SCARA Part 1 on two Python threads against one (best of 5 each), and 40 runs in
   11 one-against-two pairs (median), with the longest a thread waited on the other.
4. A Python block's cost per call: a stateless square, and x' = -a x (ode4: 4 calls of
   derivatives() and 1 of output() per step), against the same in C++ blocks (Fcn; Integrator
   with a Gain), each less the same diagram without the block.

    PYTHONPATH=build/python /usr/bin/python3 benchmarks/python_bench.py
"""
import os
import threading
import time

import blockrun
from blockrun import _blockrun

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCARA = os.path.join(root, "diagrams", "scara", "jacobian_inverse.json")


def best(f, repeats=7):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        f()
        times.append(time.perf_counter() - start)
    return min(times)


d = blockrun.load(SCARA)
d.run()  # warm: the data files' cache, the pages of the logs

# 1
python = best(lambda: d.run())
cpp = min(_blockrun._cpp_seconds_per_run(SCARA, None, None, 1, False) for _ in range(7))
print(f"1. SCARA Part 1, compile + run: d.run() {python * 1e3:.3f} ms, C++ {cpp * 1e3:.3f} ms ({python / cpp - 1:+.1%})")

# 2
runs = 100
sim = d.compile(t_final=0.1)
compiled = best(lambda: [sim.run() for _ in range(runs)], 3) / runs
each = best(lambda: [blockrun.load(SCARA).run(t_final=0.1) for _ in range(runs)], 3) / runs
cpp_each = _blockrun._cpp_seconds_per_run(SCARA, None, 0.1, runs, True)
print(f"2. t_final = 0.1 s, {runs} runs: compiled sim.run() {compiled * 1e6:.0f} us per run, load + compile + run "
      f"{each * 1e6:.0f} us ({each / compiled:.1f}x; C++ load + compile + run {cpp_each * 1e6:.0f} us)")

ks = [100 + 10 * i for i in range(runs)]
reset = best(lambda: [sim.run(set={"K": k}) for k in ks], 3) / runs
fresh = best(lambda: [d.run(set={"K": k}, t_final=0.1) for k in ks], 3) / runs
print(f"   a new K each run: sim.run(set={{'K': k}}) {reset * 1e6:.0f} us per run, d.run(set=..., t_final=0.1) "
      f"(compile + run) {fresh * 1e6:.0f} us ({fresh / reset:.1f}x)")

# 3
def four_runs(threads):
    def work(n):
        for _ in range(n):
            d.run()
    pool = [threading.Thread(target=work, args=(4 // threads,)) for _ in range(threads)]
    for t in pool:
        t.start()
    for t in pool:
        t.join()


one, two = best(lambda: four_runs(1), 5), best(lambda: four_runs(2), 5)
print(f"3. four SCARA runs (d.run()): one thread {one * 1e3:.1f} ms, two threads {two * 1e3:.1f} ms ({one / two:.2f}x)")


def paired_ratio(runs, rounds=11):
    """One thread against two on `runs` runs, in pairs (a drifting machine moves both of a pair):
    the median of the ratios, and each thread's CPU time against its wall time (waiting on
    another thread, for the GIL or a lock, would show as wall time without CPU time)."""
    def timed(threads):
        waits = []
        def work(n):
            c0, w0 = time.thread_time(), time.perf_counter()
            for _ in range(n):
                d.run()
            waits.append((time.perf_counter() - w0) - (time.thread_time() - c0))
        pool = [threading.Thread(target=work, args=(runs // threads,)) for _ in range(threads)]
        start = time.perf_counter()
        for t in pool:
            t.start()
        for t in pool:
            t.join()
        return time.perf_counter() - start, max(waits)
    ratios, waited = [], 0.0
    for _ in range(rounds):
        one, _ = timed(1)
        two, wait = timed(2)
        ratios.append(one / two)
        waited = max(waited, wait)
    ratios.sort()
    return ratios[len(ratios) // 2], ratios[0], ratios[-1], waited


median, low, high, waited = paired_ratio(40)
print(f"   {40} runs, one thread against two, 11 pairs: median {median:.2f}x ({low:.2f}-{high:.2f}); "
      f"the longest a thread waited (wall - CPU) {waited * 1e3:.2f} ms")
sims = [d.compile(), d.compile()]


def four_compiled(threads):
    pool = [threading.Thread(target=lambda s=sims[i]: [s.run() for _ in range(4 // threads)]) for i in range(threads)]
    for t in pool:
        t.start()
    for t in pool:
        t.join()


one, two = best(lambda: four_compiled(1), 5), best(lambda: four_compiled(2), 5)
print(f"   four runs of a compiled diagram per thread's own: one thread {one * 1e3:.1f} ms, two {two * 1e3:.1f} ms ({one / two:.2f}x)")


# 4
class BenchSquare:
    inputs = ["u"]
    outputs = ["y"]

    def output(self, t, u):
        return u * u


class BenchDecay:
    outputs = ["y"]
    parameters = {"a": 1.0}
    states = {"x": 1.0}

    def derivatives(self, t, x):
        return -self.a * x

    def output(self, t, x):
        return x[0]


blockrun.register(BenchSquare)
blockrun.register(BenchDecay)
steps = 20000


def diagram(blocks, links, solver="ode4"):
    return blockrun.from_dict({"blockrun": 1, "name": "bench", "simulation": {"dt": 1e-3, "t_final": steps * 1e-3, "solver": solver},
                               "blocks": blocks, "links": links})


def per_step(dg, base):
    sim, empty = dg.compile(), base.compile()
    return (best(sim.run, 5) - best(empty.run, 5)) / (steps + 1)


sine = {"name": "s", "type": "Sine"}
end = {"name": "end", "type": "Terminator"}
square_base = diagram([sine, end], [{"from": "s", "to": "end"}], "discrete")
py_square = diagram([sine, {"name": "b", "type": "BenchSquare"}, end], [{"from": "s", "to": "b"}, {"from": "b", "to": "end"}], "discrete")
cpp_square = diagram([sine, {"name": "b", "type": "Fcn", "params": {"expression": "u1*u1"}}, end],
                     [{"from": "s", "to": "b"}, {"from": "b", "to": "end"}], "discrete")
print(f"4. a stateless square, per call: Python {per_step(py_square, square_base) * 1e9:.0f} ns, "
      f"C++ (Fcn) {per_step(cpp_square, square_base) * 1e9:.0f} ns")
decay_base = diagram([{"name": "c", "type": "Constant", "params": {"value": 1}}, end], [{"from": "c", "to": "end"}])
py_decay = diagram([{"name": "b", "type": "BenchDecay"}, end], [{"from": "b", "to": "end"}])
cpp_decay = diagram([{"name": "x", "type": "Integrator", "params": {"initial": 1}}, {"name": "k", "type": "Gain", "params": {"gain": -1}}, end],
                    [{"from": "x", "to": ["k", "end"]}, {"from": "k", "to": "x"}])
py, cc = per_step(py_decay, decay_base), per_step(cpp_decay, decay_base)
print(f"   x' = -a x with ode4, per step (4 derivatives() + 1 output()): Python {py * 1e9:.0f} ns "
      f"({py / 5 * 1e9:.0f} ns per call), C++ (Integrator + Gain) {cc * 1e9:.0f} ns")
