#!/usr/bin/env bash
# Lints the API contract, api/openapi.yaml, with Redocly CLI (the version pinned in
# tools/package-lock.json) and the rules of redocly.yaml. Exits non-zero on any error or warning
# (and on problems hidden by an ignore file); prints nothing on success.
# Needs Node.js >= 20.19 and npm; the first run installs the linter into tools/node_modules.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"

tools=tools
redocly="$tools/node_modules/.bin/redocly"
stamp="$tools/node_modules/.package-lock.json"  # written by npm at each install

# (Re)install only when the linter is missing or older than the lock file / package.json.
if [[ ! -x "$redocly" || ! -e "$stamp" || "$tools/package-lock.json" -nt "$stamp" ||
      "$tools/package.json" -nt "$stamp" ]]; then
  if ! log="$(npm ci --prefix "$tools" --no-audit --no-fund --loglevel=error 2>&1)"; then
    printf '%s\n' "$log" >&2
    echo "lint_spec: npm ci --prefix $tools failed" >&2
    exit 2
  fi
fi

# No usage data and no update checks from CI or developer machines.
export REDOCLY_TELEMETRY=off REDOCLY_SUPPRESS_UPDATE_NOTICE=true

lint() {
  "$redocly" lint api/openapi.yaml --config redocly.yaml --lint-config error "$@"
}

status=0
report="$(lint --format=json 2>/dev/null)" || status=$?
# Counts from the JSON report: errors fail the lint by themselves; warnings and ignored problems
# must fail it too.
if ! totals="$(printf '%s' "$report" | node -e '
  let s = ""; process.stdin.on("data", d => s += d).on("end", () => {
    const t = JSON.parse(s).totals;
    process.stdout.write(`${t.errors} ${t.warnings} ${t.ignored}`);
  });' 2>/dev/null)"; then
  totals="? ? ?"
fi
read -r errors warnings ignored <<<"$totals"
# Problems may be ignored only one by one in .redocly.lint-ignore.yaml, each with its reason
# beside it: exactly those, no more.
listed=0
if [[ -f .redocly.lint-ignore.yaml ]]; then
  listed=$(grep -c "^ *- '#/" .redocly.lint-ignore.yaml || true)
fi

if [[ $status -ne 0 || "$errors" != 0 || "$warnings" != 0 || "$ignored" != "$listed" ]]; then
  # The readable report (the JSON one was for counting).
  lint --format=codeframe || true
  echo "lint_spec: api/openapi.yaml has ${errors} errors, ${warnings} warnings," \
       "${ignored} ignored problems (${listed} listed; redocly exit ${status})" >&2
  exit 1
fi
