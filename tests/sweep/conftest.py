import os
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]


def pytest_addoption(parser):
    parser.addoption("--server", default=None, help="path to porthos-server")


@pytest.fixture(scope="session")
def server_binary(pytestconfig):
    path = pytestconfig.getoption("--server") or os.environ.get("PORTHOS_SERVER") or str(
        REPO / "build" / "bin" / "porthos-server")
    if not Path(path).exists():
        raise RuntimeError(f"server binary {path} not found; build first or pass --server")
    return str(Path(path).resolve())
