"""The package's surface: the type stubs match the functions, and long calls release the GIL."""

from __future__ import annotations

import ast
import inspect
import threading
import time
from pathlib import Path

import rmct

STUB = Path(rmct.__file__).with_name("__init__.pyi")


def stub_functions() -> dict:
    """Public function name -> parameter names, from the installed ``__init__.pyi`` (the last
    ``@overload`` of a name wins; they share their parameters)."""
    out = {}
    for node in ast.parse(STUB.read_text()).body:
        if isinstance(node, ast.FunctionDef):
            a = node.args
            out[node.name] = [p.arg for p in a.posonlyargs + a.args + a.kwonlyargs]
    return out


def test_stubs_cover_every_public_function():
    stubs = stub_functions()
    assert (STUB.parent / "py.typed").is_file()
    for name in rmct.__all__:
        obj = getattr(rmct, name)
        if inspect.isclass(obj):
            assert f"class {name}" in STUB.read_text() or f"import {name}" in STUB.read_text() \
                or f"{name} as {name}" in STUB.read_text(), name
            continue
        assert name in stubs, f"{name} has no stub"
        assert stubs[name] == list(inspect.signature(obj).parameters), name
        assert obj.__doc__, f"{name} has no docstring"


def test_long_calls_release_the_gil():
    # a Python thread keeps counting while run_study works: with the GIL held it could not
    ticks = 0
    done = threading.Event()

    def count():
        nonlocal ticks
        while not done.is_set():
            ticks += 1
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    t0 = time.perf_counter()
    try:
        # long enough to count on, however fast the machine: repeat the call for 0.5 s
        while time.perf_counter() - t0 < 0.5:
            rmct.run_study("magnet_count", jobs=1)
    finally:
        elapsed = time.perf_counter() - t0
        done.set()
        t.join()
    assert elapsed >= 0.5
    # at 1 ms a tick the thread gets at least a tenth of its ticks on a loaded machine
    assert ticks > 0.1 * elapsed / 0.001, (ticks, elapsed)
