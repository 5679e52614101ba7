"""The contract itself: api/openapi.yaml lints clean, and its list of error codes is the server's.
These tests need no server."""

import os
import re
import shutil
import subprocess

import pytest
import yaml

from porthos_testing import REPO, SPEC_PATH

ERROR_HEADER = REPO / "common" / "include" / "porthos" / "common" / "error.hpp"
LINT_SCRIPT = REPO / "scripts" / "lint_spec.sh"


def server_error_codes():
    """The codes of the X-macro list PORTHOS_ERROR_CODES(X), one `X(code, kind)` each."""
    text = ERROR_HEADER.read_text()
    match = re.search(r"#define\s+PORTHOS_ERROR_CODES\(X\)((?:[^\n]*\\\n)*[^\n]*)", text)
    assert match, f"no PORTHOS_ERROR_CODES(X) list in {ERROR_HEADER}"
    codes = re.findall(r"\bX\(\s*(\w+)\s*,\s*\w+\s*\)", match.group(1))
    assert codes, "PORTHOS_ERROR_CODES(X) lists no code"
    assert len(codes) == len(set(codes)), "a code is listed twice in error.hpp"
    return codes


def spec_error_codes():
    document = yaml.safe_load(SPEC_PATH.read_text())
    code = document["components"]["schemas"]["Error"]["properties"]["error"]["properties"]["code"]
    assert "enum" in code, "the Error schema's code is not an enum"
    return code["enum"]


def test_error_codes_of_the_spec_are_the_servers():
    server = server_error_codes()
    spec = spec_error_codes()
    assert len(spec) == len(set(spec)), "a code is listed twice in the spec's Error enum"
    missing = sorted(set(server) - set(spec))
    unknown = sorted(set(spec) - set(server))
    assert not missing and not unknown, (
        f"api/openapi.yaml's Error.code enum differs from {ERROR_HEADER.relative_to(REPO)}: "
        f"missing {missing}, not a server code {unknown}")


def test_no_mapping_key_without_a_value():
    """An unquoted comma in a flow mapping (`{description: a, b}`) makes `b` a key with no value;
    the spec has no such key (this check needs no linter)."""
    found = []

    def walk(node, where):
        if isinstance(node, dict):
            for key, value in node.items():
                if value is None:
                    found.append(f"{where}/{key}")
                walk(value, f"{where}/{key}")
        elif isinstance(node, list):
            for i, value in enumerate(node):
                walk(value, f"{where}/{i}")

    walk(yaml.safe_load(SPEC_PATH.read_text()), "#")
    assert found == []


def test_spec_lints_clean():
    if shutil.which("npm") is None or shutil.which("node") is None:
        reason = "npm and node are needed to install and run the linter (tools/package.json)"
        if os.environ.get("CI"):  # CI's machines have them: a missing linter is a failure there
            pytest.fail(reason)
        pytest.skip(reason)
    result = subprocess.run(["bash", str(LINT_SCRIPT)], cwd=REPO, capture_output=True, text=True,
                            timeout=600)
    assert result.returncode == 0, result.stdout + result.stderr
    assert result.stdout == "", "scripts/lint_spec.sh should be quiet on success"
