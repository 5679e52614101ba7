# Findings that stay, each with its reason (Redocly CLI reads this file beside redocly.yaml).
api/openapi.yaml:
  operation-2xx-response:
    # WebSocket routes: a successful upgrade is 101 Switching Protocols, never a 2XX.
    - '#/paths/~1v1~1stream/get/responses'
    - '#/paths/~1v1~1foxglove/get/responses'
