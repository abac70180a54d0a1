"""blockrun, the block-diagram engine, from Python (docs/python.md).

    import blockrun
    d = blockrun.load("diagrams/scara/jacobian_inverse.json")
    r = d.run(set={"K": 500})
    r["log_q"].t, r["log_q"].values, r["log_q"].labels

The same diagrams, the same results bit for bit and the same messages as the blockrun program:
this is a thin layer over the engine's library (the extension _blockrun).
"""
import csv as _csv
import io as _io
import json as _json
import os as _os

from . import _blockrun
from ._blockrun import Diagram, Log, Result, Simulation, blocks, describe, __version__

__all__ = ["load", "loads", "from_dict", "Diagram", "Simulation", "Result", "Log", "DiagramError", "RunError",
           "register", "blocks", "describe", "schema", "sweep", "linearize", "trim", "__version__"]


class DiagramError(ValueError):
    """A refused diagram, parameter or call: what the blockrun program exits 2 for.

    str(e) is the program's message (after its "blockrun: error: "); the attributes say where, each
    None when not known: file, line, column, block, port, parameter, and hint (what was probably
    meant).
    """

    def __init__(self, message, file=None, line=None, column=None, block=None, port=None, parameter=None, hint=None):
        super().__init__(message)
        self.file, self.line, self.column = file, line, column
        self.block, self.port, self.parameter, self.hint = block, port, parameter, hint


class RunError(RuntimeError):
    """A run that failed midway: what the blockrun program exits 1 for.

    Besides DiagramError's attributes: step and time (of the failing step, as the message names
    them) and result, the Result with the logs up to the failing step.
    """

    def __init__(self, message, file=None, line=None, column=None, block=None, port=None, parameter=None, hint=None,
                 step=None, time=None, result=None):
        super().__init__(message)
        self.file, self.line, self.column = file, line, column
        self.block, self.port, self.parameter, self.hint = block, port, parameter, hint
        self.step, self.time, self.result = step, time, result


_blockrun._set_error_types(DiagramError, RunError)


def load(path):
    """Loads and checks a diagram file (and every subsystem and data file it names)."""
    return _blockrun.load(_os.fspath(path))


def loads(text, base=None):
    """Loads a diagram from JSON text; its relative paths start in `base` (default: the current
    folder), and messages name it "<string>" there."""
    file = "<string>" if base is None else _os.path.join(_os.fspath(base), "<string>")
    return _blockrun._load_text(text, file)


def _plain(value):
    if hasattr(value, "tolist"):  # NumPy arrays and numbers
        return value.tolist()
    raise TypeError(f"a {type(value).__name__} is not a JSON value")


def from_dict(obj, base=None):
    """Loads a diagram from a dict as json.load gives it (NumPy arrays become lists); its relative
    paths start in `base`. Messages name the lines of the dict written with json.dumps(indent=2)."""
    return loads(_json.dumps(obj, indent=2, default=_plain), base=base)


def schema():
    """The JSON Schema of diagrams (blockrun --schema), registered Python blocks included."""
    return _json.loads(_blockrun._schema_text())


def sweep(path, jobs=None, out=None):
    """Runs a sweep file's cases (docs/sweeps.md) on `jobs` threads (default: the machine's cores)
    and returns results.csv as a dict of columns: NumPy arrays, float64 for the numbers (case and
    seed as integers), strings for status and message. With `out`, also writes results.csv,
    timings.csv and shard.json there, as `blockrun sweep --out` does, each case in journal.csv as
    it finishes. Ctrl-C hands out no further case, lets the running ones finish and raises
    KeyboardInterrupt with the finished cases' columns as its `result` (with `out`, they are in
    journal.csv, and `blockrun sweep --resume` runs the rest; no results.csv is written)."""
    import numpy

    header, rows, interrupted, cases = _blockrun._sweep_rows(_os.fspath(path), int(jobs or 0), out)
    names = next(_csv.reader([header.rstrip("\n")]))
    values = list(_csv.reader(_io.StringIO("".join(rows))))
    columns = {}
    for i, name in enumerate(names):
        column = [row[i] for row in values]
        if name == "case":
            columns[name] = numpy.array([int(v) for v in column], dtype=numpy.int64)
        elif name == "seed":
            columns[name] = numpy.array([int(v) for v in column], dtype=numpy.uint64)
        elif name in ("status", "message"):
            columns[name] = numpy.array(column, dtype=str)
        else:
            try:
                columns[name] = numpy.array([float(v) if v != "" else float("nan") for v in column], dtype=numpy.float64)
            except ValueError:
                columns[name] = numpy.array(column, dtype=str)
    if interrupted:
        kept = f", kept in {_os.path.join(_os.fspath(out), 'journal.csv')}" if out is not None else ""
        e = KeyboardInterrupt(f"the sweep was interrupted: {len(rows)} of {cases} cases finished{kept}")
        e.result = columns
        raise e
    return columns


# ---- Control design (docs/diagram-format.md#linearization-and-trim) ----------------------------

def _names(points, what):
    if isinstance(points, str):
        return [points]
    if points is None:
        return []
    names = list(points)
    for p in names:
        if not isinstance(p, str):
            raise DiagramError(f"{what}: {p!r} is not a signal's name", hint='"BLOCK.PORT" or "BLOCK"')
    return names


def _values(mapping, what):
    """{"name": number or list or array} as [(name, [floats])], in the mapping's order."""
    pairs = []
    for name, value in (mapping or {}).items():
        if hasattr(value, "tolist"):
            value = value.tolist()
        flat = value if isinstance(value, (list, tuple)) else [value]
        try:
            pairs.append((str(name), [float(v) for v in flat]))
        except (TypeError, ValueError):
            raise DiagramError(f"{what}: '{name}': {value!r} is not a number or a list of numbers",
                               hint=f'{what}={{"{name}": 1.5}}') from None
    return pairs


def linearize(diagram, inputs, outputs, op=None, at=None, set=None):
    """The linear model of `diagram` around an operating point, as `blockrun linearize`: a dict
    with A, B, C, D (NumPy float64 matrices), sample_time (0: x' = A x + B u; T: x[k+1] = A x[k] +
    B u[k]), states, inputs, outputs (the names) and t. `inputs` and `outputs` are "BLOCK.PORT" (or
    "BLOCK", its first output), a name or a list; the point is the initial states, an op.json's
    (`op`, a path: its states and its inputs held at their signals) or the run's at grid time
    `at`; `set` as Diagram.run's. Releases the GIL."""
    return _blockrun._linearize(diagram, _names(inputs, "inputs"), _names(outputs, "outputs"), op, at, set)


def trim(diagram, free=(), targets=None, fix=None, op=None, at=None, set=None, out=None):
    """An equilibrium of `diagram`, as `blockrun trim`: x' = 0 and every target output at its value,
    choosing the continuous states (those of the blocks in `fix` held at their values) and the
    `free` input points' values. `targets` = {"BLOCK.PORT": value}, `fix` = {"BLOCK": value}, a
    value a number (for every element) or a list. Returns a dict: converged, x and u (NumPy),
    states and inputs (their names), largest_derivative, largest_target_error, unknowns,
    equations, method, remaining, and op (the operating point as op.json has it; `out`: also
    written to that file). Not converged: RunError, with that dict as its `result`. Releases the
    GIL."""
    return _blockrun._trim(diagram, _names(free, "free"), _values(targets, "targets"), _values(fix, "fix"), op, at, set, out)


# ---- Blocks written in Python ------------------------------------------------------------------

def _size(name, size, owner):
    if size is None:
        return None
    if isinstance(size, int) and size >= 1:
        return (size, 1)
    if isinstance(size, (tuple, list)) and len(size) == 2 and all(isinstance(n, int) and n >= 1 for n in size):
        return (size[0], size[1])
    raise DiagramError(f"{owner}: port '{name}': size {size!r} is not a whole number >= 1 or (rows, columns)",
                       port=name, hint="inputs = {'u': 3} (a 3-vector) or {'A': (2, 2)}, or a list of names for any size")


def _ports(declared, owner):
    if declared is None:
        return []
    if isinstance(declared, str):
        declared = [declared]
    if isinstance(declared, dict):
        return [(str(name), _size(name, size, owner)) for name, size in declared.items()]
    return [(str(name), None) for name in declared]


def _initial(states, owner, what):
    import numpy

    if not states:
        return []
    if not isinstance(states, dict):
        raise DiagramError(f"{owner}: `{what}` is a {type(states).__name__}, not a dict of name: initial value",
                           hint=f"{what} = {{'x': 0.0}} or {{'q': [0, 0]}}")
    values = []
    for name, value in states.items():
        values.extend(float(v) for v in numpy.ravel(numpy.asarray(value, dtype=numpy.float64)))
    return values


def register(cls, name=None):
    """Makes the class a block type that diagrams loaded afterwards in this process can use by
    `name` (default: the class's name), and that describe() documents with the class's docstring.

    The class declares `inputs` and `outputs` (a list of names, or a dict name: size, a size being
    n or (rows, columns)), `parameters` (a dict name: default; the instance's attributes, set from
    the diagram's params before its __init__ runs), and `output(self, t, *u)` returning the output
    (several: a tuple). With `states` (continuous: a dict name: initial value) it also has
    `derivatives(self, t, x, *u)` returning x'; with `discrete_states`, `update(self, t, x, *u)`
    returning the next state; either way `output(self, t, x, *u)`. `feedthrough` (default: every
    input) names the inputs output() reads. Returns the class, so it works as a decorator.
    """
    if not isinstance(cls, type):
        raise DiagramError(f"register: {cls!r} is not a class", hint="blockrun.register(MyBlock), the class itself")
    name = name or cls.__name__
    owner = f"Python block {name}"
    inputs = _ports(getattr(cls, "inputs", None), owner)
    outputs = _ports(getattr(cls, "outputs", None), owner)
    parameters = dict(getattr(cls, "parameters", None) or {})
    states = _initial(getattr(cls, "states", None), owner, "states")
    discrete = _initial(getattr(cls, "discrete_states", None), owner, "discrete_states")
    if states and discrete:
        raise DiagramError(f"{owner}: has both `states` and `discrete_states`",
                           hint="a Python block's state is continuous (derivatives) or discrete (update), not both")
    needs = [("output", bool(outputs)), ("derivatives", bool(states)), ("update", bool(discrete))]
    for method, needed in needs:
        if needed and not callable(getattr(cls, method, None)):
            raise DiagramError(f"{owner}: has no method {method}()",
                               hint={"output": "def output(self, t, *u): return the outputs",
                                     "derivatives": "def derivatives(self, t, x, *u): return x' (states are continuous)",
                                     "update": "def update(self, t, x, *u): return the next state"}[method])
    input_names = [port for port, _ in inputs]
    feedthrough = getattr(cls, "feedthrough", None)
    feedthrough = input_names if feedthrough is None else [str(f) for f in feedthrough]
    for f in feedthrough:
        if f not in input_names:
            raise DiagramError(f"{owner}: feedthrough names '{f}', which is not one of its inputs",
                               port=f, hint="inputs: " + (", ".join(input_names) or "none"))
    doc = (cls.__doc__ or "").strip() or f"A block written in Python (class {cls.__qualname__})."
    _blockrun._register(name, cls, doc, inputs, outputs, list(parameters.items()), states, discrete, feedthrough)
    return cls


# ---- NumPy's neighbours: pandas and matplotlib, when installed ---------------------------------

def _to_pandas(self):
    """The log as a pandas DataFrame indexed by t, a column per label."""
    import pandas

    return pandas.DataFrame(self.values, index=pandas.Index(self.t, name="t"), columns=list(self.labels))


def _plot(self, show=False):
    """One matplotlib figure per sink, its columns against t as the Scope draws them; returns the
    figures (show=True also shows them)."""
    import matplotlib.pyplot as plt

    figures = []
    for name, log in self.logs.items():
        figure, axes = plt.subplots()
        for column, label in enumerate(log.labels):
            axes.plot(log.t, log.values[:, column], label=label)
        axes.set_title(name)
        axes.set_xlabel("t (s)")
        axes.grid(True)
        if log.labels:
            axes.legend()
        figures.append(figure)
    if show:
        plt.show()
    return figures


Log.to_pandas = _to_pandas
Result.plot = _plot
