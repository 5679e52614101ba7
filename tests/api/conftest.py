import pytest

from porthos_testing import SLOWDOWN, Server, Spec, server_binary


@pytest.fixture(autouse=True)
def stop_leftover_servers(request):
    """Servers a test started and did not stop (it failed first) are killed after it."""
    before = len(Server.all_started)
    request.node.servers_at_start = [s for s in Server.all_started if s.alive()]
    request.node.servers_before = before
    yield
    for server in Server.all_started[before:]:
        if server.alive():
            server.process.kill()
            server.process.wait()


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    """A test that fails (or whose set-up fails) shows the stderr tail of every server it could
    have used: those running when it began (the module's shared servers, even if one died
    during it) and those started during it."""
    outcome = yield
    report = outcome.get_result()
    if report.when in ("setup", "call") and report.failed:
        before = getattr(item, "servers_before", len(Server.all_started))
        used = getattr(item, "servers_at_start", []) + Server.all_started[before:]
        if not hasattr(item, "servers_before"):  # set-up failed before the fixture: the newest
            used = Server.all_started[-3:]
        for server in used:
            tail = "\n".join(server.stderr_text().splitlines()[-30:])
            report.sections.append((f"server {server.args[1:]} stderr (tail)", tail))


def pytest_addoption(parser):
    parser.addoption("--server", default=None, help="path to porthos-server")


@pytest.fixture(scope="session")
def spec():
    return Spec()


@pytest.fixture(scope="session")
def binary(pytestconfig):
    return server_binary(pytestconfig)


@pytest.fixture(scope="module")
def server(binary):
    """A server on the empty scene at real time, shared by a module's tests."""
    process = Server(binary)
    yield process
    assert process.stop() == 0, process.stderr_text()


@pytest.fixture
def client(server, spec):
    c = server.client(spec)
    yield c
    c.close()


@pytest.fixture
def start_server(binary, spec):
    """Starts extra servers (scene, rtf) for one test; stops them after it."""
    started = []

    def start(scene="empty", rtf="1", extra=()):
        process = Server(binary, scene=scene, rtf=rtf, extra=extra)
        started.append(process)
        return process, process.client(spec)

    yield start
    for process in started:
        assert process.stop() == 0, process.stderr_text()


def pytest_collection_modifyitems(config, items):
    """A sanitized server runs several times slower (PORTHOS_TEST_SLOWDOWN): so may each test,
    within pytest.ini's per-test timeout scaled alike."""
    ini = config.getini("timeout")
    if SLOWDOWN <= 1 or not ini or config.getoption("timeout", None) is not None:
        return  # no slowdown, no per-test timeout, or one given on the command line
    timeout = float(ini) * SLOWDOWN
    for item in items:
        if item.get_closest_marker("timeout") is None:
            item.add_marker(pytest.mark.timeout(timeout))
