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
c -X POST "$BASE/v1/base/velocity" --json '{"v": 0.3, "omega": 0.2, "duration": 2.0}'
# Without a duration the watchdog stops the base 0.5 s after the last command.
c -X POST "$BASE/v1/base/velocity" --json '{"v": 0.2, "omega": 0.0}'

# Arm hold targets (rad) and the gripper.
c -X POST "$BASE/v1/arm/joints" --json '{"positions": {"shoulder_pitch": 0.3, "elbow_pitch": 0.5}}'
c -X POST "$BASE/v1/gripper" --json '{"command": "open"}'
c -X POST "$BASE/v1/gripper" --json '{"opening": 0.02}'

# Simulation control: pause, step 500 steps (1 s), change the rate, resume, reset.
c -X POST "$BASE/v1/sim/pause"
c -X POST "$BASE/v1/sim/step" --json '{"steps": 500}'
c -X PUT "$BASE/v1/sim/rate" --json '{"rtf": 2.0}'
c -X POST "$BASE/v1/sim/resume"
c -X PUT "$BASE/v1/sim/rate" --json '{"rtf": 1}'
c -X PUT "$BASE/v1/control" --json '{"arm_mode": "feedforward"}'
c -X POST "$BASE/v1/sim/reset" --json '{"keyframe": "home"}'

# Errors are JSON with a status: this one is a 422 (beyond the speed limit).
curl -sS -X POST "$BASE/v1/base/velocity" --json '{"v": 9, "omega": 0}' -w ' -> HTTP %{http_code}\n'

# Perception: a Kinect depth image (16-bit PNG, mm), the point cloud, the OctoMap's figures.
c "$BASE/v1/render?camera=kinect&kind=depth&width=320&height=240" -o /dev/null
c "$BASE/v1/pointcloud?frame=world&stride=4" -o /dev/null
c "$BASE/v1/octomap/stats"
c "$BASE/v1/octomap?format=bt" -o /dev/null   # octovis reads it

# Plan the arm to joint targets, waiting for the result, then execute the plan.
job=$(c -X POST "$BASE/v1/plan" --json '{"goal": {"joints": {"elbow_pitch": 0.6, "wrist_pitch": 0.3}},
                                     "planner": "RRTConnect", "seed": 1, "wait": true}')
id=$(printf '%s' "$job" | grep -o '"id":"job-[0-9]*"' | head -1 | cut -d'"' -f4)
run=$(c -X POST "$BASE/v1/execute" --json "{\"plan\": \"$id\", \"wait\": true}")
c "$BASE/v1/jobs/$id" -o /dev/null
# Every job (oldest first), and the execution's desired and actual joint positions (a page of 5).
c "$BASE/v1/jobs" -o /dev/null
run_id=$(printf '%s' "$run" | grep -o '"id":"job-[0-9]*"' | head -1 | cut -d'"' -f4)
c "$BASE/v1/jobs/$run_id/trace?limit=5" -o /dev/null
# A gripper pose goal (base frame, quaternion x y z w), solved by IK first.
c -X POST "$BASE/v1/ik" --json '{"pose": {"position": [0.45406, 0.18, 0.4447], "orientation": [-0.5, -0.5, 0.5, -0.5]}}'
c -X POST "$BASE/v1/collision/check" --json '{"joints": {"elbow_pitch": 1.0}}'

# The planning scene: add a box (for the planners and physically), list, export, remove.
c -X POST "$BASE/v1/scene/objects" --json '{"name": "crate", "shape": {"type": "box", "size": [0.2, 0.2, 0.2]},
                                       "pose": {"position": [1.5, 0.8, 0.1]}}' -o /dev/null
c "$BASE/v1/scene?format=scene"
c -X DELETE "$BASE/v1/scene/objects/crate" -o /dev/null
# MoveIt .scene text: name line, "* object", shape count, shape, sizes, position, quaternion, rgba.
c -X POST "$BASE/v1/scene/import" -H 'Content-Type: text/plain' --data-binary $'demo\n* post\n1\ncylinder\n0.05 0.6\n1.2 -0.8 0.3\n0 0 0 1\n0.5 0.5 0.5 1\n.\n' -o /dev/null
c -X DELETE "$BASE/v1/scene/objects/post" -o /dev/null
c "$BASE/v1/robot/urdf" -o /dev/null

# Plan the base (a Dubins path: arcs and lines), drive it with the smooth controller, come back.
job=$(c -X POST "$BASE/v1/plan" --json '{"group": "base", "goal": {"pose2d": {"x": 0.5, "y": 0.2, "theta": 0.4}},
                                     "base": {"mode": "dubins"}, "wait": true}')
id=$(printf '%s' "$job" | grep -o '"id":"job-[0-9]*"' | head -1 | cut -d'"' -f4)
c -X POST "$BASE/v1/execute" --json "{\"plan\": \"$id\", \"controller\": \"smooth\", \"wait\": true}" -o /dev/null
c -X POST "$BASE/v1/sim/reset" -o /dev/null
