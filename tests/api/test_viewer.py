"""GET /, the live page: served without a token (a browser opening it cannot send one), with
its script; the page holds no data, and what it asks for goes through the usual checks."""

from porthos_testing import Server


def test_the_page_and_its_script_are_served(client):
    page = client.get("/")
    assert page.status == 200 and page.content_type.startswith("text/html")
    assert b'src="viewer.js"' in page.body
    script = client.get("/viewer.js")
    assert script.status == 200 and script.content_type.startswith("text/javascript")
    assert b"/v1/stream" in script.body


def test_the_page_needs_no_token_but_the_state_still_does(binary, spec):
    process = Server(binary, extra=("--token", "viewer-secret"))
    try:
        anonymous = process.client(spec)
        assert anonymous.get("/").status == 200
        assert anonymous.get("/viewer.js").status == 200
        assert anonymous.get("/v1/state").status == 401
    finally:
        assert process.stop() == 0, process.stderr_text()
