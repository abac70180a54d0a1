# The Python module's tests (tools/python/), run by ctest's python_tests: PYTHONPATH holds the built
# package (build/python), BLOCKRUN_PROGRAM is build/blockrun, and they run in the source folder.
import os
import pathlib

import pytest

SOURCE = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture
def source():
    return SOURCE


@pytest.fixture
def program():
    return os.environ.get("BLOCKRUN_PROGRAM", str(SOURCE / "build" / "blockrun"))
