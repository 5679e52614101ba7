#!/usr/bin/env bash
# curl examples for the Porthos server; runs top to bottom against $PORTHOS (default :8080).
# Every command fails loudly on an HTTP error (--fail-with-body), so this is also a smoke test.
set -euo pipefail
BASE=${PORTHOS:-http://127.0.0.1:8080}
c() { curl -sS --fail-with-body "$@"; echo; }

c "$BASE/v1/health"
c "$BASE/v1/robot" -o /dev/null
c "$BASE/v1/state"

# Drive forward at 0.3 m/s while turning at 0.2 rad/s for 2 s of simulated time.
c -X POST "$BASE/v1/base/velocity" -d '{"v": 0.3, "omega": 0.2, "duration": 2.0}'
# Without a duration the watchdog stops the base 0.5 s after the last command.
c -X POST "$BASE/v1/base/velocity" -d '{"v": 0.2, "omega": 0.0}'

# Arm hold targets (rad) and the gripper.
c -X POST "$BASE/v1/arm/joints" -d '{"positions": {"shoulder_pitch": 0.3, "elbow_pitch": 0.5}}'
c -X POST "$BASE/v1/gripper" -d '{"command": "open"}'
c -X POST "$BASE/v1/gripper" -d '{"opening": 0.02}'

# Simulation control: pause, step 500 steps (1 s), change the rate, resume, reset.
c -X POST "$BASE/v1/sim/pause"
c -X POST "$BASE/v1/sim/step" -d '{"steps": 500}'
c -X PUT "$BASE/v1/sim/rate" -d '{"rtf": 2.0}'
c -X POST "$BASE/v1/sim/resume"
c -X PUT "$BASE/v1/sim/rate" -d '{"rtf": 1}'
c -X PUT "$BASE/v1/control" -d '{"arm_mode": "feedforward"}'
c -X POST "$BASE/v1/sim/reset" -d '{"keyframe": "home"}'

# Errors are JSON with a status: this one is a 422 (beyond the speed limit).
curl -sS -X POST "$BASE/v1/base/velocity" -d '{"v": 9, "omega": 0}' -w ' -> HTTP %{http_code}\n'
