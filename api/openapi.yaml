openapi: 3.0.3
info:
  title: Porthos simulation server
  version: 0.1.0
  description: |
    Simulates the Porthos mobile manipulator (Pioneer P3-AT base, Cyton I 7-DOF arm with a
    2-finger gripper, Kinect v1) in MuJoCo and serves it over HTTP/JSON.

    Conventions
    - SI units: m, rad, s, kg, N, N*m. Angles in radians; quaternions are [x, y, z, w].
    - Simulated time (`sim_time`) is the simulation's own clock; durations in commands are in
      simulated seconds.
    - Every error is `{"error": {"code": "...", "message": "..."}}` with the HTTP status:
      400 malformed JSON, wrong types, NaN/infinite numbers, unknown fields; 404 unknown route or
      resource; 405 method not allowed on a known route; 409 conflict with the current state;
      413 body over the route's limit; 422 well-formed but out of limits or unknown names;
      503 shutting down. Errors never change the simulation.
    - Any route may also answer the HTTP layer's own errors: 400 `malformed_http` (not HTTP, or a
      bad percent-encoding), 413 `payload_too_large`, 431 `headers_too_large` (over 16 KiB).
    - Request bodies are JSON objects whatever the Content-Type (so plain `curl -d` works).
servers:
  - url: http://127.0.0.1:8080
tags:
  - name: meta
  - name: state
  - name: commands
  - name: simulation
  - name: perception
  - name: planning
  - name: scene

paths:
  /openapi.yaml:
    get:
      tags: [meta]
      summary: This document.
      operationId: getOpenApi
      responses:
        '200':
          description: The OpenAPI document.
          content:
            application/yaml:
              schema: {type: string}

  /v1/health:
    get:
      tags: [meta]
      summary: Liveness and version.
      operationId: getHealth
      responses:
        '200':
          description: The server is up.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Health'}
        '405': {$ref: '#/components/responses/MethodNotAllowed'}

  /v1/robot:
    get:
      tags: [meta]
      summary: The robot's joints (with limits), links, cameras and drive parameters.
      operationId: getRobot
      responses:
        '200':
          description: Robot description.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Robot'}
        '405': {$ref: '#/components/responses/MethodNotAllowed'}

  /v1/state:
    get:
      tags: [state]
      summary: The latest published state of the simulation.
      operationId: getState
      responses:
        '200':
          description: State snapshot.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/State'}
        '405': {$ref: '#/components/responses/MethodNotAllowed'}

  /v1/control:
    get:
      tags: [state]
      summary: Controller configuration.
      operationId: getControl
      responses:
        '200':
          description: Current configuration.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/ControlConfig'}
    put:
      tags: [state]
      summary: Change controller configuration (fields not given stay as they are).
      description: |
        `arm_mode`: `feedforward` (default; PID with the thesis gains plus MuJoCo inverse-dynamics
        feedforward) or `thesis` (the thesis's PIDs alone). Switching clears the integrators.
        `slip_compensation`: adapt the wheel speeds so the measured twist follows the command.
        `watchdog_timeout`: seconds of simulated time a velocity command without duration lasts.
        `odometry_heading`: `gyro` (default) or `wheels`.
      operationId: putControl
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/ControlConfigRequest'}
      responses:
        '200':
          description: The configuration now in force.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/ControlConfig'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '413': {$ref: '#/components/responses/PayloadTooLarge'}
        '422': {$ref: '#/components/responses/Unprocessable'}

  /v1/base/velocity:
    post:
      tags: [commands]
      summary: Drive the base with a (v, omega) command.
      description: |
        The command is ramped within the acceleration limits and held until `duration` seconds of
        simulated time have passed; without `duration` the watchdog stops the base when no new
        command arrives within `watchdog_timeout` (default 0.5 s). Commands beyond the speed limits
        of `GET /v1/robot` (`base.limits`) are refused with 422; 409 base_busy while a base plan
        executes (cancel its job first).
      operationId: postBaseVelocity
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/BaseVelocityRequest'}
            example: {v: 0.3, omega: 0.2, duration: 2.0}
      responses:
        '200':
          description: Command accepted.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/BaseVelocityResponse'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '405': {$ref: '#/components/responses/MethodNotAllowed'}
        '413': {$ref: '#/components/responses/PayloadTooLarge'}
        '409': {$ref: '#/components/responses/Conflict'}
        '422': {$ref: '#/components/responses/Unprocessable'}

  /v1/arm/joints:
    post:
      tags: [commands]
      summary: Set hold targets of arm joints.
      description: |
        Each named joint moves to its target on a trapezoidal profile within its velocity limit
        (scaled by `velocity_scale`) and acceleration limit, tracked by its PID. Unknown joints,
        the gripper's joints (use /v1/gripper) and targets outside the limits are refused with 422.
      operationId: postArmJoints
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/ArmJointsRequest'}
            example: {positions: {elbow_pitch: 0.5, shoulder_pitch: 0.3}}
      responses:
        '200':
          description: Targets set.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/ArmJointsResponse'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '413': {$ref: '#/components/responses/PayloadTooLarge'}
        '422': {$ref: '#/components/responses/Unprocessable'}

  /v1/gripper:
    post:
      tags: [commands]
      summary: Open or close the gripper, or set the opening between the fingers.
      operationId: postGripper
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/GripperRequest'}
            examples:
              close: {value: {command: close}}
              opening: {value: {opening: 0.02}}
      responses:
        '200':
          description: Target set.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/GripperResponse'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '413': {$ref: '#/components/responses/PayloadTooLarge'}
        '422': {$ref: '#/components/responses/Unprocessable'}

  /v1/sim/pause:
    post:
      tags: [simulation]
      summary: Pause the simulation.
      operationId: postSimPause
      requestBody:
        required: false
        content:
          application/json:
            schema: {$ref: '#/components/schemas/EmptyObject'}
      responses:
        '200':
          description: Paused.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/PausedResponse'}
        '400': {$ref: '#/components/responses/BadRequest'}

  /v1/sim/resume:
    post:
      tags: [simulation]
      summary: Resume the simulation (pacing restarts from now).
      operationId: postSimResume
      requestBody:
        required: false
        content:
          application/json:
            schema: {$ref: '#/components/schemas/EmptyObject'}
      responses:
        '200':
          description: Running.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/PausedResponse'}
        '400': {$ref: '#/components/responses/BadRequest'}

  /v1/sim/step:
    post:
      tags: [simulation]
      summary: Advance a paused simulation by N steps; answers when they have run.
      operationId: postSimStep
      requestBody:
        required: false
        content:
          application/json:
            schema: {$ref: '#/components/schemas/StepRequest'}
      responses:
        '200':
          description: The steps ran.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/StepResponse'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '409': {$ref: '#/components/responses/Conflict'}
        '422': {$ref: '#/components/responses/Unprocessable'}

  /v1/sim/reset:
    post:
      tags: [simulation]
      summary: Reset to a keyframe (default `home`); controllers restart with it.
      operationId: postSimReset
      requestBody:
        required: false
        content:
          application/json:
            schema: {$ref: '#/components/schemas/ResetRequest'}
      responses:
        '200':
          description: Reset done.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/ResetResponse'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '422': {$ref: '#/components/responses/Unprocessable'}

  /v1/sim/rate:
    put:
      tags: [simulation]
      summary: Set the real-time factor, or "max" to run as fast as possible.
      operationId: putSimRate
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/RateRequest'}
      responses:
        '200':
          description: Rate set.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/RateResponse'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '422': {$ref: '#/components/responses/Unprocessable'}

  /v1/render:
    get:
      tags: [perception]
      summary: Render a camera image (PNG), off-screen.
      description: |
        `kind=rgb` gives an 8-bit RGB PNG; `kind=depth` a 16-bit grayscale PNG in millimetres
        along the optical axis (Kinect convention, 0 = no reading). The `kinect` camera's depth
        follows the Kinect model of `/v1/kinect/config` (range 0.5-4 m, noise and disparity
        quantisation) unless `realism=false`. The free `overview` camera orbits `lookat`
        (default: near the robot) at `distance`, `azimuth` and `elevation` (degrees).
        Headers: `X-Sim-Time`, `X-Sim-Step` (the state rendered), `X-Render-Ms`, and for depth
        `X-Depth-Units: mm`.
      operationId: getRender
      parameters:
        - {name: camera, in: query, schema: {type: string, default: kinect}, description: 'kinect, overview or a model camera'}
        - {name: kind, in: query, schema: {type: string, enum: [rgb, depth], default: rgb}}
        - {name: width, in: query, schema: {type: integer, minimum: 1, maximum: 1280, default: 640}}
        - {name: height, in: query, schema: {type: integer, minimum: 1, maximum: 960, default: 480}}
        - {name: lookat, in: query, schema: {type: string, example: '0.5,0,0.4'}, description: 'x,y,z (overview)'}
        - {name: distance, in: query, schema: {type: number, default: 3.0}}
        - {name: azimuth, in: query, schema: {type: number, default: 135}}
        - {name: elevation, in: query, schema: {type: number, default: -25}}
        - {name: realism, in: query, schema: {type: boolean}, description: Kinect depth model on or off}
      responses:
        '200':
          description: The image.
          content:
            image/png:
              schema: {type: string, format: binary}
        '400': {$ref: '#/components/responses/BadRequest'}
        '422': {$ref: '#/components/responses/Unprocessable'}
        '429': {$ref: '#/components/responses/Busy'}
        '503': {$ref: '#/components/responses/Unavailable'}

  /v1/pointcloud:
    get:
      tags: [perception]
      summary: A camera's depth as a point cloud, binary PCD (PCL's format).
      description: |
        One point per valid depth pixel, every `stride`-th pixel in both directions, in the world
        frame or the camera's optical frame (x right, y down, z forward). `rgb=true` adds PCL's
        packed `rgb` field. The PCD VIEWPOINT is the sensor's pose in the cloud's frame.
        Header `X-Points` gives the point count.
      operationId: getPointCloud
      parameters:
        - {name: camera, in: query, schema: {type: string, default: kinect}}
        - {name: frame, in: query, schema: {type: string, enum: [world, camera], default: world}}
        - {name: stride, in: query, schema: {type: integer, minimum: 1, maximum: 64, default: 1}}
        - {name: rgb, in: query, schema: {type: boolean, default: false}}
        - {name: width, in: query, schema: {type: integer, minimum: 1, maximum: 1280, default: 640}}
        - {name: height, in: query, schema: {type: integer, minimum: 1, maximum: 960, default: 480}}
        - {name: realism, in: query, schema: {type: boolean}}
      responses:
        '200':
          description: The cloud.
          content:
            application/x-pcd:
              schema: {type: string, format: binary}
        '400': {$ref: '#/components/responses/BadRequest'}
        '422': {$ref: '#/components/responses/Unprocessable'}
        '429': {$ref: '#/components/responses/Busy'}
        '503': {$ref: '#/components/responses/Unavailable'}

  /v1/kinect/config:
    get:
      tags: [perception]
      summary: The Kinect depth model.
      operationId: getKinectConfig
      responses:
        '200':
          description: Current model.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/KinectConfig'}
    put:
      tags: [perception]
      summary: Change the Kinect depth model (fields not given stay).
      operationId: putKinectConfig
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/KinectConfigRequest'}
      responses:
        '200':
          description: The model now in force.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/KinectConfig'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '422': {$ref: '#/components/responses/Unprocessable'}

  /v1/octomap:
    get:
      tags: [perception]
      summary: The current OctoMap, as OctoMap's binary `.bt` (default) or full `.ot` file.
      description: Readable by octovis and the octomap tools. Header `X-Octomap-Version`.
      operationId: getOctomap
      parameters:
        - {name: format, in: query, schema: {type: string, enum: [bt, ot], default: bt}}
      responses:
        '200':
          description: The tree.
          content:
            application/octet-stream:
              schema: {type: string, format: binary}
        '400': {$ref: '#/components/responses/BadRequest'}
        '422': {$ref: '#/components/responses/Unprocessable'}

  /v1/octomap/stats:
    get:
      tags: [perception]
      summary: Size and integration figures of the OctoMap.
      operationId: getOctomapStats
      responses:
        '200':
          description: Stats.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/OctomapStats'}

  /v1/octomap/reset:
    post:
      tags: [perception]
      summary: Empty the OctoMap.
      operationId: postOctomapReset
      requestBody:
        required: false
        content:
          application/json:
            schema: {$ref: '#/components/schemas/EmptyObject'}
      responses:
        '200':
          description: Emptied; the stats after it.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/OctomapStats'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '503': {$ref: '#/components/responses/Unavailable'}

  /v1/octomap/integrate:
    post:
      tags: [perception]
      summary: Integrate one Kinect frame of the current state now (whatever the rate).
      operationId: postOctomapIntegrate
      requestBody:
        required: false
        content:
          application/json:
            schema: {$ref: '#/components/schemas/EmptyObject'}
      responses:
        '200':
          description: Integrated; the stats after it.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/OctomapStats'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '503': {$ref: '#/components/responses/Unavailable'}

  /v1/octomap/config:
    get:
      tags: [perception]
      summary: OctoMap integration settings.
      operationId: getOctomapConfig
      responses:
        '200':
          description: Current settings.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/OctomapConfig'}
    put:
      tags: [perception]
      summary: Change OctoMap integration settings (fields not given stay; a new resolution empties the map).
      operationId: putOctomapConfig
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/OctomapConfigRequest'}
      responses:
        '200':
          description: The settings now in force.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/OctomapConfig'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '422': {$ref: '#/components/responses/Unprocessable'}
        '503': {$ref: '#/components/responses/Unavailable'}

  /v1/robot/urdf:
    get:
      tags: [meta]
      summary: The robot as URDF (generated from the MJCF model), for ROS tools.
      operationId: getRobotUrdf
      responses:
        '200':
          description: URDF text.
          content:
            application/xml:
              schema: {type: string}

  /v1/planners:
    get:
      tags: [planning]
      summary: Planner names per group, base modes and base controllers.
      description: >
        `arm` and `base_geometric` - OMPL geometric planners; `base` - OMPL control planners
        (mode control); `base_modes`, `base_controllers` - the choices of POST /v1/plan's
        `base.mode` and POST /v1/execute's `controller`.
      operationId: getPlanners
      responses:
        '200':
          description: Planner names.
          content:
            application/json:
              schema:
                type: object
                required: [arm, base, base_geometric, base_modes, base_controllers]
                additionalProperties:
                  type: array
                  items: {type: string}

  /v1/plan:
    post:
      tags: [planning]
      summary: Plan a motion (a job run by the planning workers).
      description: |
        The goal is validated before any planning starts (limits, IK reachability, start and goal
        collisions) and refused at once with 422 and the reason. Otherwise a job is created:
        202 with the job, or, with `"wait": true`, 200 with the finished job (its `status` may be
        `failed` with an `error`; the job id is always returned). 429 when the planning queue is
        full.
      operationId: postPlan
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/PlanRequest'}
            examples:
              joints: {value: {group: arm, goal: {joints: {shoulder_pitch: 0.5, elbow_pitch: 0.6}}, wait: true}}
              pose:
                value:
                  goal: {pose: {position: [0.45406, 0.18, 0.4447], orientation: [-0.5, -0.5, 0.5, -0.5], frame: base}}
                  planner: RRTConnect
                  collision: {sources: octomap}
              base:
                summary: thesis experiment 2 (cylinder scene)
                value: {group: base, goal: {pose2d: {x: 1.8, y: 0.55, theta: 1.5708}}, planner: RRT, seed: 3, wait: true}
              base_dubins:
                value: {group: base, goal: {pose2d: {x: 1.8, y: 0.55, theta: 1.5708}}, base: {mode: dubins, turning_radius: 0.5}, wait: true}
      responses:
        '200':
          description: The finished job (wait).
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Job'}
        '202':
          description: The job, queued.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Job'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '413': {$ref: '#/components/responses/PayloadTooLarge'}
        '422': {$ref: '#/components/responses/Unprocessable'}
        '429': {$ref: '#/components/responses/Busy'}
        '503': {$ref: '#/components/responses/Unavailable'}

  /v1/jobs:
    get:
      tags: [planning]
      summary: Jobs (plans and executions), oldest first, without requests and results.
      operationId: getJobs
      responses:
        '200':
          description: Job summaries.
          content:
            application/json:
              schema:
                type: object
                additionalProperties: false
                required: [jobs, workers, queued, queue_capacity]
                properties:
                  jobs:
                    type: array
                    items: {$ref: '#/components/schemas/JobSummary'}
                  workers: {type: integer}
                  queued: {type: integer}
                  queue_capacity: {type: integer}

  /v1/jobs/{id}:
    parameters:
      - {name: id, in: path, required: true, schema: {type: string}}
    get:
      tags: [planning]
      summary: One job, with its request and result.
      operationId: getJob
      responses:
        '200':
          description: The job.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Job'}
        '404': {$ref: '#/components/responses/NotFound'}
    delete:
      tags: [planning]
      summary: Cancel a job (a plan stops planning; an execution brakes to a stop).
      operationId: cancelJob
      responses:
        '202':
          description: Cancellation requested; poll the job for its final state.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Job'}
        '404': {$ref: '#/components/responses/NotFound'}
        '409': {$ref: '#/components/responses/Conflict'}

  /v1/jobs/{id}/trace:
    parameters:
      - {name: id, in: path, required: true, schema: {type: string}}
    get:
      tags: [planning]
      summary: Desired and actual joint positions over an execution (50 Hz).
      operationId: getJobTrace
      responses:
        '200':
          description: The trace.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Trace'}
        '404': {$ref: '#/components/responses/NotFound'}

  /v1/execute:
    post:
      tags: [planning]
      summary: Execute a plan (by job id) or an explicit arm trajectory, in the simulation.
      description: |
        The arm follows the trajectory with its PIDs (with feedforward); the job reports progress
        and, when done, the goal and tracking errors. 404 for an unknown plan, 409 when the plan is
        still running, the arm is busy or not at the trajectory's start, 422 for a failed plan or a
        trajectory outside the limits.

        A base plan is driven by the base `controller` (smooth or waypoint) in the simulation
        thread; its job reports progress (fraction, cross-track error, phase), and when done the
        final pose error, execution time and cross-track errors; the trace holds desired and
        actual (x, y, theta). While it runs a monitor re-checks the rest of the path against the
        world a few times a second and stops the base (job failed, the reason naming what blocks
        it) when something appears in it. 409 base_busy when a base execution runs, 409
        start_mismatch when the base is more than 0.1 m from the plan's start; 422 wrong_group for an arm plan with `controller`
        or `group: base`, and the reverse. Manual base commands are refused (409) meanwhile.
      operationId: postExecute
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/ExecuteRequest'}
      responses:
        '200':
          description: The finished job (wait).
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Job'}
        '202':
          description: The execution job, started.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Job'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '404': {$ref: '#/components/responses/NotFound'}
        '409': {$ref: '#/components/responses/Conflict'}
        '413': {$ref: '#/components/responses/PayloadTooLarge'}
        '422': {$ref: '#/components/responses/Unprocessable'}
        '503': {$ref: '#/components/responses/Unavailable'}

  /v1/ik:
    post:
      tags: [planning]
      summary: Inverse kinematics of the gripper (link7) pose.
      operationId: postIk
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/IkRequest'}
      responses:
        '200':
          description: Solutions, nearest to the current configuration first.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/IkResponse'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '422': {$ref: '#/components/responses/Unprocessable'}

  /v1/collision/check:
    post:
      tags: [planning]
      summary: Validity and clearance of an arm configuration (others at their current values).
      operationId: postCollisionCheck
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/CollisionCheckRequest'}
      responses:
        '200':
          description: The check.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/CollisionCheckResponse'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '422': {$ref: '#/components/responses/Unprocessable'}

  /v1/scene:
    get:
      tags: [scene]
      summary: The planning scene (known objects, held objects); format=scene gives the added objects as MoveIt .scene text.
      operationId: getScene
      parameters:
        - {name: format, in: query, schema: {type: string, enum: [json, scene], default: json}}
      responses:
        '200':
          description: The scene.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/SceneDescription'}
            text/plain:
              schema: {type: string}
        '400': {$ref: '#/components/responses/BadRequest'}
        '422': {$ref: '#/components/responses/Unprocessable'}

  /v1/scene/objects:
    post:
      tags: [scene]
      summary: Add an object, for the planners and physically in the simulation (the Kinect sees it).
      description: >-
        An object that would overlap the robot where it stands now is refused (409 overlaps_robot):
        the physics would shove the arm out of it. Replacing an added object of the same name is
        a 409 name_taken; use the .scene import to replace objects.
      operationId: postSceneObject
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/ObjectRequest'}
            example: {name: box1, shape: {type: box, size: [0.1, 0.1, 0.2]}, pose: {position: [0.6, 0.3, 0.48]}, dynamic: true}
      responses:
        '201':
          description: The scene with the object.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/SceneDescription'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '409': {$ref: '#/components/responses/Conflict'}
        '422': {$ref: '#/components/responses/Unprocessable'}

  /v1/scene/objects/{name}:
    parameters:
      - {name: name, in: path, required: true, schema: {type: string}}
    delete:
      tags: [scene]
      summary: Remove an added object.
      operationId: deleteSceneObject
      responses:
        '200':
          description: The scene without it.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/SceneDescription'}
        '404': {$ref: '#/components/responses/NotFound'}
        '409': {$ref: '#/components/responses/Conflict'}
        '422': {$ref: '#/components/responses/Unprocessable'}

  /v1/scene/attach:
    post:
      tags: [scene]
      summary: The gripper (or a link) holds an object; it moves with the link and is part of the robot for planning.
      operationId: postSceneAttach
      requestBody:
        required: true
        content:
          application/json:
            schema:
              type: object
              additionalProperties: false
              required: [object]
              properties:
                object: {type: string}
                link: {type: string, default: link7}
                touch_links:
                  type: array
                  items: {type: string}
      responses:
        '200':
          description: The scene after it.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/SceneDescription'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '404': {$ref: '#/components/responses/NotFound'}
        '409': {$ref: '#/components/responses/Conflict'}
        '422': {$ref: '#/components/responses/Unprocessable'}

  /v1/scene/detach:
    post:
      tags: [scene]
      summary: Let go of a held object where it is.
      operationId: postSceneDetach
      requestBody:
        required: true
        content:
          application/json:
            schema:
              type: object
              additionalProperties: false
              required: [object]
              properties:
                object: {type: string}
      responses:
        '200':
          description: The scene after it.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/SceneDescription'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '409': {$ref: '#/components/responses/Conflict'}

  /v1/scene/import:
    post:
      tags: [scene]
      summary: Add (or replace) objects from MoveIt's text .scene format.
      description: The body is the .scene text (up to 8 MiB); a malformed one is a 400 naming the line.
      operationId: postSceneImport
      requestBody:
        required: true
        content:
          text/plain:
            schema: {type: string}
      responses:
        '200':
          description: The scene with the objects.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/SceneDescription'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '409': {$ref: '#/components/responses/Conflict'}
        '413': {$ref: '#/components/responses/PayloadTooLarge'}
        '422': {$ref: '#/components/responses/Unprocessable'}

components:
  responses:
    BadRequest:
      description: Malformed JSON, wrong types, non-finite numbers or unknown fields.
      content:
        application/json:
          schema: {$ref: '#/components/schemas/Error'}
    NotFound:
      description: Unknown route or resource.
      content:
        application/json:
          schema: {$ref: '#/components/schemas/Error'}
    MethodNotAllowed:
      description: The route exists but not with this method (see the Allow header).
      content:
        application/json:
          schema: {$ref: '#/components/schemas/Error'}
    Conflict:
      description: The request conflicts with the current state.
      content:
        application/json:
          schema: {$ref: '#/components/schemas/Error'}
    PayloadTooLarge:
      description: The body exceeds the route's limit (1 MiB unless stated).
      content:
        application/json:
          schema: {$ref: '#/components/schemas/Error'}
    Unprocessable:
      description: Well-formed but outside limits or naming something unknown.
      content:
        application/json:
          schema: {$ref: '#/components/schemas/Error'}
    Busy:
      description: A bounded queue is full; retry later.
      content:
        application/json:
          schema: {$ref: '#/components/schemas/Error'}
    Unavailable:
      description: The service needed cannot run now (rendering failed, shutting down).
      content:
        application/json:
          schema: {$ref: '#/components/schemas/Error'}

  schemas:
    Error:
      type: object
      additionalProperties: false
      required: [error]
      properties:
        error:
          type: object
          additionalProperties: false
          required: [code, message]
          properties:
            code: {type: string, example: out_of_range}
            message: {type: string}

    EmptyObject:
      type: object
      additionalProperties: false

    Vector3:
      type: array
      items: {type: number}
      minItems: 3
      maxItems: 3
    Quaternion:
      description: Unit quaternion [x, y, z, w].
      type: array
      items: {type: number}
      minItems: 4
      maxItems: 4
    Pose2D:
      type: object
      additionalProperties: false
      required: [x, y, theta]
      properties:
        x: {type: number}
        y: {type: number}
        theta: {type: number, description: 'heading, rad in (-pi, pi]'}
    Twist2D:
      type: object
      additionalProperties: false
      required: [v, omega]
      properties:
        v: {type: number, description: forward speed (m/s)}
        omega: {type: number, description: yaw rate (rad/s)}
    Rate:
      description: A real-time factor, or "max" for as fast as possible.
      oneOf:
        - {type: number, exclusiveMinimum: true, minimum: 0}
        - {type: string, enum: [max]}

    Health:
      type: object
      additionalProperties: false
      required: [status, version, scene, sim_time, uptime]
      properties:
        status: {type: string, enum: [ok]}
        version: {type: string}
        scene: {type: string}
        sim_time: {type: number}
        uptime: {type: number, description: seconds since start (wall clock)}

    Robot:
      type: object
      additionalProperties: false
      required: [name, scene, timestep, joints, links, cameras, keyframes, end_effector, gripper, base]
      properties:
        name: {type: string}
        scene: {type: string}
        timestep: {type: number}
        joints:
          type: array
          items:
            type: object
            additionalProperties: false
            required: [name, type, group, lower, upper, effort, velocity, acceleration]
            properties:
              name: {type: string}
              type: {type: string, enum: [revolute, prismatic]}
              group: {type: string, enum: [arm, gripper]}
              lower: {type: number}
              upper: {type: number}
              effort: {type: number, description: torque (N*m) or force (N) limit}
              velocity: {type: number}
              acceleration: {type: number, description: limit used for setpoints and trajectories}
        links:
          type: array
          items:
            type: object
            additionalProperties: false
            required: [name, parent, mass]
            properties:
              name: {type: string}
              parent: {type: string}
              mass: {type: number}
        cameras:
          type: array
          items:
            type: object
            additionalProperties: false
            required: [name, body, fovy, width, height]
            properties:
              name: {type: string}
              body: {type: string}
              fovy: {type: number, description: vertical field of view (degrees)}
              width: {type: integer}
              height: {type: integer}
        keyframes:
          type: array
          items: {type: string}
        end_effector: {type: string}
        gripper:
          type: object
          additionalProperties: false
          required: [max_opening]
          properties:
            max_opening: {type: number}
        base:
          type: object
          additionalProperties: false
          required: [wheel_radius, wheel_separation, wheels, limits]
          properties:
            wheel_radius: {type: number}
            wheel_separation: {type: number}
            wheels:
              type: array
              items:
                type: object
                additionalProperties: false
                required: [name, side, torque_limit]
                properties:
                  name: {type: string}
                  side: {type: string, enum: [left, right]}
                  torque_limit: {type: number}
            limits:
              type: object
              additionalProperties: false
              required: [v, omega, linear_acceleration, angular_acceleration]
              properties:
                v: {type: number}
                omega: {type: number}
                linear_acceleration: {type: number}
                angular_acceleration: {type: number}

    JointState:
      type: object
      additionalProperties: false
      required: [position, velocity, effort, target, reference]
      properties:
        position: {type: number}
        velocity: {type: number}
        effort: {type: number, description: actuator output (N*m or N)}
        target: {type: number, description: hold goal}
        reference: {type: number, description: setpoint tracked this step}

    State:
      type: object
      additionalProperties: false
      required: [sim_time, step, real_time_factor, rtf, paused, base, joints, gripper,
                 end_effector, control, instability_resets]
      properties:
        sim_time: {type: number}
        step: {type: integer, minimum: 0}
        real_time_factor: {type: number, description: measured over the last second}
        rtf: {$ref: '#/components/schemas/Rate'}
        paused: {type: boolean}
        base:
          type: object
          additionalProperties: false
          required: [pose, height, twist, odometry, command, slip_factor]
          properties:
            pose: {$ref: '#/components/schemas/Pose2D'}
            height: {type: number}
            twist: {$ref: '#/components/schemas/Twist2D'}
            odometry:
              type: object
              additionalProperties: false
              required: [x, y, theta, heading_source]
              properties:
                x: {type: number}
                y: {type: number}
                theta: {type: number}
                heading_source: {type: string, enum: [gyro, wheels]}
            command:
              type: object
              additionalProperties: false
              required: [v, omega, reference, active, has_duration, expires_at, last_stop]
              properties:
                v: {type: number}
                omega: {type: number}
                reference: {$ref: '#/components/schemas/Twist2D'}
                active: {type: boolean}
                has_duration: {type: boolean}
                expires_at: {type: number}
                last_stop:
                  type: string
                  enum: ['', watchdog, duration, stop, reset, execution]
            slip_factor:
              $ref: '#/components/schemas/Twist2D'
        joints:
          type: object
          description: Keyed by joint name (7 arm joints, claw_right, claw_left).
          additionalProperties: {$ref: '#/components/schemas/JointState'}
        gripper:
          type: object
          additionalProperties: false
          required: [opening, target_opening]
          properties:
            opening: {type: number}
            target_opening: {type: number}
        end_effector:
          type: object
          additionalProperties: false
          required: [link, pose]
          properties:
            link: {type: string}
            pose:
              type: object
              additionalProperties: false
              required: [frame, position, orientation]
              properties:
                frame: {type: string, enum: [world]}
                position: {$ref: '#/components/schemas/Vector3'}
                orientation: {$ref: '#/components/schemas/Quaternion'}
        control: {$ref: '#/components/schemas/ControlConfig'}
        instability_resets:
          type: integer
          description: Times the physics diverged and the simulation reset itself.

    ControlConfig:
      type: object
      additionalProperties: false
      required: [arm_mode, slip_compensation, watchdog_timeout, odometry_heading]
      properties:
        arm_mode: {type: string, enum: [feedforward, thesis]}
        slip_compensation: {type: boolean}
        watchdog_timeout: {type: number}
        odometry_heading: {type: string, enum: [gyro, wheels]}
    ControlConfigRequest:
      type: object
      additionalProperties: false
      properties:
        arm_mode: {type: string, enum: [feedforward, thesis]}
        slip_compensation: {type: boolean}
        watchdog_timeout: {type: number, exclusiveMinimum: true, minimum: 0}
        odometry_heading: {type: string, enum: [gyro, wheels]}

    BaseVelocityRequest:
      type: object
      additionalProperties: false
      required: [v, omega]
      properties:
        v: {type: number, description: m/s}
        omega: {type: number, description: rad/s}
        duration: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 3600}
    BaseVelocityResponse:
      type: object
      additionalProperties: false
      required: [v, omega, has_duration, expires_at]
      properties:
        v: {type: number}
        omega: {type: number}
        has_duration: {type: boolean}
        expires_at: {type: number, description: sim time at which the command ends}

    ArmJointsRequest:
      type: object
      additionalProperties: false
      required: [positions]
      properties:
        positions:
          type: object
          minProperties: 1
          additionalProperties: {type: number}
        velocity_scale: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 1}
    ArmJointsResponse:
      type: object
      additionalProperties: false
      required: [targets]
      properties:
        targets:
          type: object
          additionalProperties: {type: number}

    GripperRequest:
      type: object
      additionalProperties: false
      description: Exactly one of `command` and `opening`.
      properties:
        command: {type: string, enum: [open, close]}
        opening: {type: number, minimum: 0, description: distance between the fingers (m)}
    GripperResponse:
      type: object
      additionalProperties: false
      required: [target_opening]
      properties:
        target_opening: {type: number}

    PausedResponse:
      type: object
      additionalProperties: false
      required: [paused]
      properties:
        paused: {type: boolean}
    StepRequest:
      type: object
      additionalProperties: false
      properties:
        steps: {type: integer, minimum: 1, maximum: 1000000, default: 1}
    StepResponse:
      type: object
      additionalProperties: false
      required: [sim_time, step]
      properties:
        sim_time: {type: number}
        step: {type: integer}
    ResetRequest:
      type: object
      additionalProperties: false
      properties:
        keyframe: {type: string, default: home}
    ResetResponse:
      type: object
      additionalProperties: false
      required: [sim_time, keyframe]
      properties:
        sim_time: {type: number}
        keyframe: {type: string}
    RateRequest:
      type: object
      additionalProperties: false
      required: [rtf]
      properties:
        rtf: {$ref: '#/components/schemas/Rate'}
    RateResponse:
      type: object
      additionalProperties: false
      required: [rtf]
      properties:
        rtf: {$ref: '#/components/schemas/Rate'}

    KinectConfig:
      type: object
      additionalProperties: false
      required: [realism, noise, min_range, max_range, seed]
      properties:
        realism: {type: boolean, description: range limits, quantisation and noise}
        noise: {type: boolean}
        min_range: {type: number}
        max_range: {type: number}
        seed: {type: integer, minimum: 0}
    KinectConfigRequest:
      type: object
      additionalProperties: false
      properties:
        realism: {type: boolean}
        noise: {type: boolean}
        min_range: {type: number, minimum: 0}
        max_range: {type: number, exclusiveMinimum: true, minimum: 0}
        seed: {type: integer, minimum: 0}

    OctomapConfig:
      type: object
      additionalProperties: false
      required: [enabled, rate_hz, resolution, prob_hit, prob_miss, clamping_min, clamping_max,
                 max_range, self_filter_padding]
      properties:
        enabled: {type: boolean}
        rate_hz: {type: number}
        resolution: {type: number}
        prob_hit: {type: number}
        prob_miss: {type: number}
        clamping_min: {type: number}
        clamping_max: {type: number}
        max_range: {type: number}
        self_filter_padding: {type: number}
    OctomapConfigRequest:
      type: object
      additionalProperties: false
      properties:
        enabled: {type: boolean}
        rate_hz: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 30}
        resolution: {type: number, minimum: 0.005, maximum: 1}
        prob_hit: {type: number, exclusiveMinimum: true, minimum: 0.5, exclusiveMaximum: true, maximum: 1}
        prob_miss: {type: number, exclusiveMinimum: true, minimum: 0, exclusiveMaximum: true, maximum: 0.5}
        clamping_min: {type: number, exclusiveMinimum: true, minimum: 0, exclusiveMaximum: true, maximum: 1}
        clamping_max: {type: number, exclusiveMinimum: true, minimum: 0, exclusiveMaximum: true, maximum: 1}
        max_range: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 20}
        self_filter_padding: {type: number, minimum: 0, maximum: 0.2}
    OctomapStats:
      type: object
      additionalProperties: false
      required: [resolution, leaf_count, occupied_count, memory_bytes, frames_integrated, version,
                 last_frame_sim_time, last_integration_ms, mean_integration_ms, last_frame, config]
      properties:
        resolution: {type: number}
        leaf_count: {type: integer}
        occupied_count: {type: integer}
        memory_bytes: {type: integer}
        frames_integrated: {type: integer}
        version: {type: integer}
        last_frame_sim_time: {type: number, description: -1 before the first frame}
        last_integration_ms: {type: number}
        mean_integration_ms: {type: number}
        last_frame:
          type: object
          additionalProperties: false
          required: [points, self_filtered, occupied_cells, free_cells]
          properties:
            points: {type: integer}
            self_filtered: {type: integer}
            occupied_cells: {type: integer}
            free_cells: {type: integer}
        config: {$ref: '#/components/schemas/OctomapConfig'}

    Pose:
      type: object
      additionalProperties: false
      required: [position, orientation]
      properties:
        position: {$ref: '#/components/schemas/Vector3'}
        orientation: {$ref: '#/components/schemas/Quaternion'}
    PoseGoal:
      type: object
      additionalProperties: false
      required: [position]
      properties:
        position: {$ref: '#/components/schemas/Vector3'}
        orientation: {$ref: '#/components/schemas/Quaternion'}
        frame: {type: string, enum: [base, world], default: base}
        position_tolerance: {type: number, default: 0.001}
        orientation_tolerance: {type: number, default: 0.01}
    CollisionSpec:
      type: object
      additionalProperties: false
      properties:
        sources: {type: string, enum: [objects, octomap, both], default: both}
        padding: {type: number, minimum: 0, maximum: 0.1, default: 0.01}
    PlanRequest:
      type: object
      additionalProperties: false
      required: [goal]
      properties:
        group: {type: string, enum: [arm, base], default: arm}
        goal:
          type: object
          additionalProperties: false
          description: Exactly one of joints, pose (arm) or pose2d (base).
          properties:
            joints:
              type: object
              additionalProperties: {type: number}
            pose: {$ref: '#/components/schemas/PoseGoal'}
            pose2d: {$ref: '#/components/schemas/Pose2D'}
        planner: {type: string, description: 'arm default RRTConnect, base RRT (control) or RRTConnect (dubins, reeds_shepp); GET /v1/planners'}
        params:
          type: object
          description: Planner parameters, passed through to OMPL.
          additionalProperties:
            oneOf: [{type: string}, {type: number}, {type: boolean}]
        timeout: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 300, default: 5}
        seed: {type: integer, minimum: 0}
        wait: {type: boolean, default: false}
        collision: {$ref: '#/components/schemas/CollisionSpec'}
        path_constraint:
          type: object
          additionalProperties: false
          required: [orientation]
          properties:
            orientation: {$ref: '#/components/schemas/Quaternion'}
            frame: {type: string, enum: [base, world], default: base}
            tolerance:
              oneOf:
                - {type: number}
                - {type: array, items: {type: number}, minItems: 3, maxItems: 3}
        velocity_scale: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 1, default: 1}
        acceleration_scale: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 1, default: 1}
        simplify_timeout: {type: number, minimum: 0, maximum: 60, default: 0.5}
        base: {$ref: '#/components/schemas/BasePlanOptions'}
    BasePlanOptions:
      type: object
      additionalProperties: false
      description: >
        Base planning options (group base). For the base `timeout` defaults to 30 s and
        `collision` to the known objects only (`{"sources": "objects", "padding": 0.02}`); with
        sources octomap or both the OctoMap is projected to the floor (occupied voxels above 5 cm
        block their column). The whole robot, arm in its current posture, is checked.
      properties:
        mode:
          type: string
          enum: [control, dubins, reeds_shepp]
          default: control
          description: >
            control: OMPL control planners (RRT, EST, KPIECE1, SST, PDST) over SE(2) with (v, omega)
            controls. dubins / reeds_shepp: a geometric planner (default RRTConnect) in OMPL's
            Dubins or Reeds-Shepp space, shortcut, read back as arcs and lines.
        start: {$ref: '#/components/schemas/Pose2D'}
        bounds:
          type: object
          additionalProperties: false
          required: [x_low, x_high, y_low, y_high]
          description: default - the scene's walls when they enclose start and goal, else start and goal with `margin`
          properties:
            x_low: {type: number}
            x_high: {type: number}
            y_low: {type: number}
            y_high: {type: number}
        margin: {type: number, minimum: 0, default: 2.0}
        max_v: {type: number, description: 'm/s; default and maximum the drive limit (GET /v1/robot)'}
        max_omega: {type: number, default: 0.785398, description: rad/s (the thesis's pi/4)}
        reverse: {type: boolean, default: false, description: allow v < 0 (implied by reeds_shepp)}
        integrator: {type: string, enum: [euler, rk4], default: euler}
        integration_step: {type: number, default: 0.01}
        propagation_step: {type: number, default: 0.05}
        min_control_steps: {type: integer, default: 1}
        max_control_steps: {type: integer, default: 30, maximum: 10000}
        control_samples: {type: integer, default: 10, minimum: 1, maximum: 1000, description: 'random controls tried when steering towards a sample (OMPL default 1)'}
        turning_radius: {type: number, default: 0.5, description: m (dubins, reeds_shepp, and the goal connection)}
        connect_radius:
          type: number
          default: 1.0
          minimum: 0
          maximum: 10
          description: >
            control mode - a state this close (m) to the goal ends the search when a Dubins curve
            (Reeds-Shepp with reverse) from it to the goal is collision-free; the path then ends
            exactly at the goal. 0 - only states within the tolerances end it.
        position_tolerance: {type: number, default: 0.05, description: m, the path's end from the goal}
        yaw_tolerance: {type: number, default: 0.1, description: rad}
    BasePlanResult:
      type: object
      additionalProperties: false
      required: [planner, mode, planning_time, simplify_time, states_sampled, validity_checks, path,
                 controls, path_states, connected, path_length, path_duration, goal, goal_position_error,
                 goal_yaw_error, bounds, trajectory]
      properties:
        planner: {type: string}
        mode: {type: string, enum: [control, dubins, reeds_shepp]}
        planning_time: {type: number, description: s}
        simplify_time: {type: number, description: s (geometric modes)}
        states_sampled: {type: integer, description: valid states in the planner's tree or graph (the thesis's metric)}
        validity_checks: {type: integer}
        path:
          type: array
          description: states; controls[i] is held from path[i] to path[i + 1]
          items: {$ref: '#/components/schemas/Pose2D'}
        controls:
          type: array
          items:
            type: object
            additionalProperties: false
            required: [v, omega, duration]
            properties:
              v: {type: number}
              omega: {type: number}
              duration: {type: number}
        path_states: {type: integer}
        connected: {type: boolean, description: the last controls are the Dubins / Reeds-Shepp goal connection}
        path_length: {type: number, description: m in the plane}
        path_duration: {type: number, description: s, the controls' durations summed}
        goal: {$ref: '#/components/schemas/Pose2D'}
        goal_position_error: {type: number}
        goal_yaw_error: {type: number}
        bounds:
          type: object
          additionalProperties: false
          required: [x_low, x_high, y_low, y_high]
          properties:
            x_low: {type: number}
            x_high: {type: number}
            y_low: {type: number}
            y_high: {type: number}
        trajectory:
          type: object
          additionalProperties: false
          required: [duration, points]
          description: the path timed within the drive's limits (what the smooth controller tracks)
          properties:
            duration: {type: number}
            points:
              type: array
              items:
                type: object
                additionalProperties: false
                required: [t, x, y, theta, v, omega]
                properties:
                  t: {type: number}
                  x: {type: number}
                  y: {type: number}
                  theta: {type: number}
                  v: {type: number}
                  omega: {type: number}
    BasePlanFailure:
      type: object
      additionalProperties: false
      required: [planner, mode, planning_time, states_sampled]
      properties:
        planner: {type: string}
        mode: {type: string}
        planning_time: {type: number}
        states_sampled: {type: integer}
    BaseExecutionResult:
      type: object
      additionalProperties: false
      required: [duration, trajectory_duration, final_pose, position_error, yaw_error,
                 max_cross_track_error, rms_cross_track_error, contacts, started_at_sim_time]
      properties:
        duration: {type: number, description: s of simulated time until stopped at the goal}
        trajectory_duration: {type: number}
        final_pose: {$ref: '#/components/schemas/Pose2D'}
        position_error: {type: number, description: m from the requested goal}
        yaw_error: {type: number, description: rad}
        max_cross_track_error: {type: number, description: m from the planned path while following it}
        rms_cross_track_error: {type: number}
        contacts:
          type: array
          description: robot body / other geom pairs that touched (the floor excepted)
          items: {type: string}
        started_at_sim_time: {type: number}
    TrajectoryPoints:
      type: object
      additionalProperties: false
      required: [joint_names, points]
      properties:
        joint_names:
          type: array
          items: {type: string}
        duration: {type: number}
        points:
          type: array
          items:
            type: object
            additionalProperties: false
            required: [t, positions]
            properties:
              t: {type: number}
              positions:
                type: array
                items: {type: number}
              velocities:
                type: array
                items: {type: number}
    ArmPlanResult:
      type: object
      additionalProperties: false
      required: [planner, planning_time, simplify_time, states_sampled, validity_checks, joint_names,
                 path, path_length, ee_path_length, valid, trajectory]
      properties:
        planner: {type: string}
        planning_time: {type: number, description: s}
        simplify_time: {type: number, description: s}
        states_sampled: {type: integer, description: states in the planner's graph}
        validity_checks: {type: integer}
        joint_names:
          type: array
          items: {type: string}
        path:
          type: array
          items:
            type: array
            items: {type: number}
        path_length: {type: number, description: joint space (rad)}
        ee_path_length: {type: number, description: the gripper's origin (m)}
        valid: {type: boolean}
        max_orientation_deviation: {type: number}
        trajectory: {$ref: '#/components/schemas/TrajectoryPoints'}
    ArmExecutionResult:
      type: object
      additionalProperties: false
      required: [duration, trajectory_duration, goal_error, max_tracking_error, rms_tracking_error,
                 contacts, started_at_sim_time]
      properties:
        duration: {type: number}
        trajectory_duration: {type: number}
        goal_error: {type: number, description: largest joint error at the end (rad)}
        max_tracking_error: {type: number}
        rms_tracking_error: {type: number}
        contacts:
          type: array
          description: arm body / other body pairs that touched during the execution
          items: {type: string}
        started_at_sim_time: {type: number}
    JobSummary:
      type: object
      additionalProperties: false
      required: [id, kind, group, status, created_at]
      properties:
        id: {type: string}
        kind: {type: string, enum: [plan, execute]}
        group: {type: string, enum: [arm, base]}
        status: {type: string, enum: [queued, running, succeeded, failed, canceled]}
        created_at: {type: number, description: unix time (s)}
        started_at: {type: number}
        finished_at: {type: number}
        error: {type: string}
        progress:
          type: object
          additionalProperties: false
          properties:
            fraction: {type: number}
            tracking_error: {type: number}
            cross_track_error: {type: number}
            phase: {type: string, enum: [following, correcting, stopping, done]}
    Job:
      type: object
      additionalProperties: false
      required: [id, kind, group, status, created_at, request]
      properties:
        id: {type: string}
        kind: {type: string, enum: [plan, execute]}
        group: {type: string, enum: [arm, base]}
        status: {type: string, enum: [queued, running, succeeded, failed, canceled]}
        created_at: {type: number, description: unix time (s)}
        started_at: {type: number}
        finished_at: {type: number}
        error: {type: string}
        progress:
          type: object
          additionalProperties: false
          properties:
            fraction: {type: number}
            tracking_error: {type: number}
            cross_track_error: {type: number}
            phase: {type: string, enum: [following, correcting, stopping, done]}
        request: {type: object}
        result:
          anyOf:
            - {$ref: '#/components/schemas/ArmPlanResult'}
            - {$ref: '#/components/schemas/ArmExecutionResult'}
            - {$ref: '#/components/schemas/BasePlanResult'}
            - {$ref: '#/components/schemas/BasePlanFailure'}
            - {$ref: '#/components/schemas/BaseExecutionResult'}
    Trace:
      type: object
      additionalProperties: false
      required: [id, joints, time, desired, actual]
      properties:
        id: {type: string}
        joints:
          type: array
          items: {type: string}
        time:
          type: array
          items: {type: number}
        desired:
          type: array
          items:
            type: array
            items: {type: number}
        actual:
          type: array
          items:
            type: array
            items: {type: number}
    ExecuteRequest:
      type: object
      additionalProperties: false
      description: Exactly one of plan and trajectory.
      properties:
        plan: {type: string, description: a plan job id}
        trajectory: {$ref: '#/components/schemas/TrajectoryPoints'}
        group: {type: string, enum: [arm, base], description: when given, the plan must be of this group (422 wrong_group)}
        controller:
          type: string
          enum: [smooth, waypoint]
          default: smooth
          description: >
            Base plans only. smooth - Kanayama tracking of the timed path, stopping only at the goal,
            then a short correction onto the goal pose. waypoint - the thesis's executor (turn to
            each path state, drive to it, final yaw; K_alpha 5, K_rho 1).
        wait: {type: boolean, default: false}
        base:
          type: object
          additionalProperties: false
          description: Base execution options.
          properties:
            position_tolerance: {type: number, default: 0.01, description: m (smooth's final correction)}
            yaw_tolerance: {type: number, default: 0.005, description: rad}
            monitor: {type: boolean, default: true, description: stop and fail when the rest of the path becomes blocked}
            timeout: {type: number, description: s of simulated time}
    IkRequest:
      type: object
      additionalProperties: false
      required: [pose]
      properties:
        group: {type: string, default: arm}
        pose: {$ref: '#/components/schemas/PoseGoal'}
        collision: {$ref: '#/components/schemas/CollisionSpec'}
        check_collisions: {type: boolean, default: true}
        max_solutions: {type: integer, minimum: 1, maximum: 32, default: 1}
        timeout: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 10, default: 0.2}
        seed: {type: integer, minimum: 0}
    IkResponse:
      type: object
      additionalProperties: false
      required: [solutions, position_error, orientation_error, attempts]
      properties:
        solutions:
          type: array
          items:
            type: object
            additionalProperties: {type: number}
        position_error: {type: number}
        orientation_error: {type: number}
        attempts: {type: integer}
    CollisionCheckRequest:
      type: object
      additionalProperties: false
      properties:
        joints:
          type: object
          additionalProperties: {type: number}
        collision: {$ref: '#/components/schemas/CollisionSpec'}
        max_contacts: {type: integer, minimum: 0, maximum: 256, default: 16}
    CollisionCheckResponse:
      type: object
      additionalProperties: false
      required: [valid, min_distance, contacts]
      properties:
        valid: {type: boolean}
        min_distance: {type: number}
        closest:
          type: object
          additionalProperties: false
          required: [a, b]
          properties:
            a: {type: string}
            b: {type: string}
        contacts:
          type: array
          items:
            type: object
            additionalProperties: false
            required: [a, b, position, depth]
            properties:
              a: {type: string}
              b: {type: string}
              position: {$ref: '#/components/schemas/Vector3'}
              depth: {type: number}
    ShapeSpec:
      type: object
      additionalProperties: false
      required: [type]
      properties:
        type: {type: string, enum: [box, cylinder, sphere]}
        size: {$ref: '#/components/schemas/Vector3'}
        radius: {type: number}
        length: {type: number}
        pose:
          type: object
          additionalProperties: false
          required: [position]
          properties:
            position: {$ref: '#/components/schemas/Vector3'}
            orientation: {$ref: '#/components/schemas/Quaternion'}
        rgba:
          type: array
          items: {type: number}
          minItems: 4
          maxItems: 4
    ObjectRequest:
      type: object
      additionalProperties: false
      required: [name, pose]
      description: Exactly one of shape and shapes.
      properties:
        name: {type: string, pattern: '^[A-Za-z0-9_-]{1,64}$'}
        shape: {$ref: '#/components/schemas/ShapeSpec'}
        shapes:
          type: array
          items: {$ref: '#/components/schemas/ShapeSpec'}
        pose:
          type: object
          additionalProperties: false
          required: [position]
          properties:
            position: {$ref: '#/components/schemas/Vector3'}
            orientation: {$ref: '#/components/schemas/Quaternion'}
        frame: {type: string, enum: [world, base], default: world}
        dynamic: {type: boolean, default: false}
        mass: {type: number, default: 0.1}
        rgba:
          type: array
          items: {type: number}
          minItems: 4
          maxItems: 4
    SceneShape:
      type: object
      additionalProperties: false
      required: [type, position, orientation]
      properties:
        type: {type: string, enum: [box, cylinder, capsule, sphere, plane]}
        size: {$ref: '#/components/schemas/Vector3'}
        radius: {type: number}
        length: {type: number}
        position: {$ref: '#/components/schemas/Vector3'}
        orientation: {$ref: '#/components/schemas/Quaternion'}
    SceneDescription:
      type: object
      additionalProperties: false
      required: [scene, objects, attached]
      properties:
        scene: {type: string}
        objects:
          type: array
          items:
            type: object
            additionalProperties: false
            required: [name, source, dynamic, pose, shapes]
            properties:
              name: {type: string}
              source: {type: string, enum: [scene, added]}
              dynamic: {type: boolean}
              pose: {$ref: '#/components/schemas/Pose'}
              shapes:
                type: array
                items: {$ref: '#/components/schemas/SceneShape'}
        attached:
          type: array
          items:
            type: object
            additionalProperties: false
            required: [object, link, pose_in_link, touch_links]
            properties:
              object: {type: string}
              link: {type: string}
              pose_in_link: {$ref: '#/components/schemas/Pose'}
              touch_links:
                type: array
                items: {type: string}
