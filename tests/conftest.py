import numpy as np
import pytest

import litterlab as ll

SMALL = {
    "name": "small",
    "bounds": [[5, 38], [0, 24]],
    "depth": -18.0,
    "seafloor": {"z": -21.0, "relief": 0.2, "seed": 1},
    "objects": [
        {"class": "cube", "center": [14.0, 6.0], "size": 0.5},
        {"class": "sphere", "center": [30.0, 18.0], "size": 0.5},
    ],
}


@pytest.fixture
def small_dict():
    import copy

    return copy.deepcopy(SMALL)


@pytest.fixture(scope="session")
def scene1():
    return ll.Scene.paper("scene1")


@pytest.fixture(scope="session")
def small():
    return ll.Scene.from_dict(SMALL)


@pytest.fixture(scope="session")
def load_script():
    """``load_script(NAME, folder="scripts")``: the module ``FOLDER/NAME.py`` (``scripts/`` or
    ``benchmarks/``), imported from its file (the scripts are not a package; their folder goes
    on ``sys.path`` as running one puts it), for tests of what a script computes."""
    import importlib.util
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]

    def load(name: str, folder: str = "scripts"):
        where = root / folder
        if str(where) not in sys.path:  # as `python FOLDER/NAME.py` has it: the shared modules import
            sys.path.append(str(where))
        path = where / f"{name}.py"
        spec = importlib.util.spec_from_file_location(name, path)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        return module

    return load


@pytest.fixture
def rng():
    return np.random.default_rng(0)
