# Lint configuration of the API contract, api/openapi.yaml (run by scripts/lint_spec.sh, which
# fails on any error or warning). Redocly CLI's own recommended ruleset; a rule switched off or
# downgraded here says why beside it.
extends:
  - recommended

apis:
  porthos:
    root: api/openapi.yaml

rules:
  # Off: the project has not chosen a licence for its API, and the spec must not claim one it
  # does not have. Switch this back on when a licence is chosen (and name it in info.license).
  info-license: off

# No usage data sent from developer machines or CI.
telemetry: off
