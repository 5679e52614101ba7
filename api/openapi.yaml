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
    - Frames: `world` is fixed (z up, the floor at z = 0; the README's scene table says where
      the robot starts in each scene); `base` is base_link, the robot's base body, which moves
      with it (x forward, z up, origin on the floor between the axles). Every
      pose in an answer says its frame. Defaults when a request gives none: arm pose goals,
      path constraints and Cartesian waypoints are in `base` (Cartesian also takes `tool`);
      scene objects, pick grasps, place positions and everything in GET /v1/state and
      GET /v1/scene are in `world` (the state gives the end-effector and the gripper's tcp in
      `base` too, as `pose_base`). The grasp frame is the gripper's tcp (site gripper_tcp,
      between the finger pads, 6.7 cm ahead of link7: GET /v1/robot `gripper.tcp`); pose goals
      place link7. Box `size` values are full extents (edge lengths), not MuJoCo's half-sizes.
    - Every error is `{"error": {"code": "...", "message": "..."}}` with the HTTP status:
      400 malformed JSON, wrong types, NaN/infinite numbers, unknown fields; 404 unknown route or
      resource; 405 method not allowed on a known route; 409 conflict with the current state;
      413 body over the route's limit; 422 well-formed but out of limits or unknown names;
      429 a bounded queue is full (retry later); 503 shutting down. Errors never change the
      simulation. `code` is one of the values listed in the `Error` schema.
    - Request bodies must be sent as `Content-Type: application/json` (`curl --json '{...}'`),
      except POST /v1/scene/import, whose body is `text/plain`. A body-less POST may omit the body.
    - Authentication: when the server was started with `--token` (or `PORTHOS_TOKEN`), every
      request except GET /v1/health needs `Authorization: Bearer <token>`; without it, or with a
      wrong token, the answer is 401 `unauthorized` with `WWW-Authenticate: Bearer realm="porthos"`.
      Without a token configured no request needs one.
    - OPTIONS on any known path answers 204 with an `Allow` header listing its methods. A 405
      carries `Allow: <methods>, OPTIONS`. No CORS headers are ever sent.
    - A 202 that accepts a new job (POST /v1/plan, POST /v1/execute) carries
      `Location: /v1/jobs/<id>`.
    - POST /v1/plan, POST /v1/ik, POST /v1/execute of a plan (its path checked against the world
      now) and the routes that change the scene (POST /v1/scene/objects, DELETE
      /v1/scene/objects/{name}, POST /v1/scene/attach, /detach and /import) are checked on one
      validation thread: 429 `queue_full` (with Retry-After) when 64 are pending already (GET
      /v1/health's `validation_queue`).

    Errors of the HTTP layer, which any route may answer (components/responses has each; GET
    /v1/health lists them all):
    - 400 `malformed_http`: not HTTP, or bad framing: a Transfer-Encoding other than exactly
      `chunked`, a repeated or listed Content-Length, obsolete line folding, a bad
      percent-encoding, non-UTF-8 or control characters in the target, a query key given twice.
    - 400 `missing_host` / `bad_host`: no Host header, several, or a Host that is not 127.0.0.1,
      localhost, [::1] or the bound address with the server's port, nor one given with
      `--allow-host`.
    - 401 `unauthorized`: see Authentication above.
    - 403 `forbidden_origin`: a request from a page of another origin: an `Origin` header that is
      not the server's own nor one given with `--allow-origin`, or `Sec-Fetch-Site: cross-site`
      or `same-site` without an allowed Origin. Top-level GET navigations (a link followed) pass.
    - 413 `payload_too_large`: the body is over the route's limit (1 MiB unless stated).
    - 415 `unsupported_media_type`: a non-empty body whose Content-Type is not
      `application/json` (for POST /v1/scene/import: not `text/plain`).
    - 429 `too_many_connections`: over `--max-connections` open connections, or over
      `--max-connections-per-client` from one address (has `Retry-After`).
    - 431 `headers_too_large`: the request's headers are over 16 KiB.
    - 503 `overloaded`: too many response bytes are waiting on slow clients
      (`--response-budget-mb`); has `Retry-After`.
servers:
  - url: http://127.0.0.1:8080
security:
  - bearer: []
tags:
  - name: meta
    description: Health, events, the robot's description and this document.
  - name: state
    description: The simulation's state and the controllers' configuration.
  - name: commands
    description: Direct commands to the base, the arm and the gripper.
  - name: simulation
    description: Pausing, stepping, resetting and pacing the simulation.
  - name: perception
    description: Rendered images, point clouds, the Kinect model and the OctoMap.
  - name: planning
    description: Motion planning, execution and their jobs; inverse kinematics, collision checks.
  - name: scene
    description: The planning scene's objects, attaching and importing them.
  - name: tasks
    description: Pick and place, as jobs that chain gripper commands, plans and executions.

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
        '401': {$ref: '#/components/responses/Unauthorized'}

  /:
    get:
      tags: [meta]
      summary: The live page (a browser's view of the robot, driven by /v1/stream).
      description: |
        The base on a map with its planned path, joint plots (target vs actual), the Kinect
        depth, jobs with their progress, and buttons for the common actions. No token needed to
        load it (a browser cannot send one when it opens a page); give it as `#token=...` in the
        address and the page sends it on its own requests.
      operationId: getViewer
      security: []
      responses:
        '200':
          description: The page.
          content:
            text/html:
              schema: {type: string}
        '400': {$ref: '#/components/responses/MalformedHttp'}
        '405': {$ref: '#/components/responses/MethodNotAllowed'}

  /viewer.js:
    get:
      tags: [meta]
      summary: The live page's script.
      operationId: getViewerScript
      security: []
      responses:
        '200':
          description: The script.
          content:
            text/javascript:
              schema: {type: string}
        '400': {$ref: '#/components/responses/MalformedHttp'}
        '405': {$ref: '#/components/responses/MethodNotAllowed'}

  /v1/health:
    get:
      tags: [meta]
      summary: Liveness, version and counters (needs no token).
      description: |
        Answered without the bearer token, so monitors need none. Its error responses are those of
        the HTTP layer, which every route may answer as well (see the API's description).
      operationId: getHealth
      security: []
      responses:
        '200':
          description: The server is up.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Health'}
        '400': {$ref: '#/components/responses/MalformedHttp'}
        '403': {$ref: '#/components/responses/ForbiddenOrigin'}
        '405': {$ref: '#/components/responses/MethodNotAllowed'}
        '413': {$ref: '#/components/responses/PayloadTooLarge'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '429': {$ref: '#/components/responses/TooManyConnections'}
        '431': {$ref: '#/components/responses/HeadersTooLarge'}
        '503': {$ref: '#/components/responses/Overloaded'}

  /v1/events:
    get:
      tags: [meta]
      summary: What happened to the simulation (divergences survived, buffers that overflowed).
      description: |
        The events with an `id` greater than `since`, oldest first; the server keeps the last 100.
        `count` is the number of events logged since the start (the newest event's id), so
        `?since=<count>` of one answer asks for what came after it.
      operationId: getEvents
      parameters:
        - name: since
          in: query
          description: only events with a greater id
          schema: {type: integer, default: 0}
      responses:
        '200':
          description: The events.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Events'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}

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
        '401': {$ref: '#/components/responses/Unauthorized'}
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
        '401': {$ref: '#/components/responses/Unauthorized'}
        '405': {$ref: '#/components/responses/MethodNotAllowed'}

  /v1/stream:
    get:
      tags: [state]
      summary: The live state and job events over a WebSocket (JSON text messages).
      description: |
        Upgrade to a WebSocket (`ws://127.0.0.1:8080/v1/stream?topics=state,jobs&rate=20`). Every
        message is `{"topic": ..., "data": ...}`:
        - `state`: `data` is the `GET /v1/state` document, at most `rate` times a second and only
          when the simulation has stepped since the last one (a paused simulation sends one).
          A slow reader gets the newest state, never a backlog.
        - `jobs`: `data` is `{"event": created|running|progress|succeeded|failed|canceled,
          "job": <the job as GET /v1/jobs lists it>}` for every job; all events are delivered
          (a job's unsent progress event is replaced by its newer one).
        - `error`: `data` is `{"error": <code>, "message": ...}`, the answer to a bad message.
        The client may send `{"topics": [...], "rate": N}` (either field) to change them.
        A client that stops reading is dropped once a message has waited 10 s to be written, or
        16 MiB are unsent. Authentication as any route; browsers, which cannot set headers on a
        WebSocket, may give the token as the `token` query parameter. A plain GET (no upgrade)
        answers 426 `upgrade_required`.
      operationId: getStream
      security: [{bearer: []}, {query_token: []}]
      parameters:
        - {name: topics, in: query, schema: {type: string, default: 'state,jobs'}, description: 'comma-separated: state, jobs'}
        - {name: rate, in: query, schema: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 500, default: 50}, description: 'Hz, the state topic'}
        - {name: token, in: query, schema: {type: string}, description: 'the bearer token, for browsers'}
      responses:
        '101': {description: Switching to the WebSocket protocol.}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/ForbiddenOrigin'}
        '422': {$ref: '#/components/responses/Unprocessable'}
        '426': {$ref: '#/components/responses/UpgradeRequired'}

  /v1/foxglove:
    get:
      tags: [state]
      summary: The Foxglove WebSocket protocol (foxglove.websocket.v1), for Foxglove and Lichtblick.
      description: |
        Upgrade with subprotocol `foxglove.websocket.v1` (open `ws://127.0.0.1:8080/v1/foxglove`
        in Foxglove or Lichtblick: "Open connection", "Foxglove WebSocket"). The server sends
        `serverInfo` (capability `time`: message times are simulated time) and advertises, JSON
        encoded with JSON Schemas:
        - `/tf` (`foxglove.FrameTransforms`): every body relative to its parent body (`world` ->
          `base_link` -> ... -> `claw1`, scene objects under `world`), plus `kinect` (MuJoCo's
          camera frame) and `kinect_optical` (z forward, y down), at `rate`;
        - `/joint_states` (`porthos.JointState`: name, position, velocity, effort, target), at
          `rate`;
        - `/scene` (`foxglove.SceneUpdate`): every body's collision geometry in its own frame
          (meshes as their bounding boxes), on subscription and every second;
        - `/octomap` (`foxglove.SceneUpdate`): the occupied voxels as cubes, when the map changes
          (at most twice a second);
        - `/jobs` (`porthos.JobEvent`): job events as on `/v1/stream`;
        - `/kinect/rgb` and `/kinect/depth` (`foxglove.RawImage`, 640 x 480, `rgb8` and `16UC1`
          millimetres with 0 = no reading, the Kinect model applied as on `/v1/render`, data
          base64) and `/kinect/calibration` (`foxglove.CameraCalibration`), in frame
          `kinect_optical`, at `image_rate`: rendered only while someone subscribes.
        Clients `subscribe` and `unsubscribe`; nothing is rendered or serialised for a channel
        nobody subscribes to. Without the subprotocol: 400. Authentication and slow readers as
        `/v1/stream`.
      operationId: getFoxglove
      security: [{bearer: []}, {query_token: []}]
      parameters:
        - {name: rate, in: query, schema: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 500, default: 50}, description: 'Hz, /tf and /joint_states'}
        - {name: image_rate, in: query, schema: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 30, default: 5}, description: 'Hz, the /kinect channels'}
        - {name: token, in: query, schema: {type: string}, description: 'the bearer token, for browsers'}
      responses:
        '101': {description: Switching to the WebSocket protocol.}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/ForbiddenOrigin'}
        '422': {$ref: '#/components/responses/Unprocessable'}
        '426': {$ref: '#/components/responses/UpgradeRequired'}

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
        '401': {$ref: '#/components/responses/Unauthorized'}
    put:
      tags: [state]
      summary: Change controller configuration (fields not given stay as they are).
      description: |
        `arm_mode`: `feedforward` (default; PID with the thesis gains plus MuJoCo inverse-dynamics
        feedforward) or `thesis` (the thesis's PIDs alone). Switching clears the integrators.
        `slip_compensation`: adapt the wheel speeds so the measured twist follows the command.
        `watchdog_timeout`: seconds of simulated time a velocity command without duration lasts,
        in (0, 60].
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
        '401': {$ref: '#/components/responses/Unauthorized'}
        '413': {$ref: '#/components/responses/PayloadTooLarge'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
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
        '401': {$ref: '#/components/responses/Unauthorized'}
        '405': {$ref: '#/components/responses/MethodNotAllowed'}
        '413': {$ref: '#/components/responses/PayloadTooLarge'}
        '409': {$ref: '#/components/responses/Conflict'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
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
        '401': {$ref: '#/components/responses/Unauthorized'}
        '413': {$ref: '#/components/responses/PayloadTooLarge'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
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
        '401': {$ref: '#/components/responses/Unauthorized'}
        '413': {$ref: '#/components/responses/PayloadTooLarge'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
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
        '401': {$ref: '#/components/responses/Unauthorized'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}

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
        '401': {$ref: '#/components/responses/Unauthorized'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}

  /v1/sim/step:
    post:
      tags: [simulation]
      summary: Advance a paused simulation by N steps; answers when they have run.
      description: |
        At most 50000 steps a request (422 out_of_range beyond); 429 queue_full when more than
        100000 steps are already waiting to run. 409 not_paused while the simulation runs.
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
        '401': {$ref: '#/components/responses/Unauthorized'}
        '409': {$ref: '#/components/responses/Conflict'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '422': {$ref: '#/components/responses/Unprocessable'}
        '429': {$ref: '#/components/responses/Busy'}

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
        '401': {$ref: '#/components/responses/Unauthorized'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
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
        '401': {$ref: '#/components/responses/Unauthorized'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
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
        `X-Depth-Units: mm`. For people, `colormap=gray` or `colormap=turbo` gives the depth as
        an 8-bit RGB PNG instead, near dark grey (gray) or blue (turbo) to far white or red over
        the Kinect's range (0.5-4 m) for the `kinect` camera, or the image's nearest to farthest
        reading for other cameras; no reading black; header `X-Depth-Range: near,far` (m).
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
        - {name: colormap, in: query, schema: {type: string, enum: [gray, turbo]}, description: 'kind=depth: an 8-bit RGB preview'}
      responses:
        '200':
          description: The image.
          content:
            image/png:
              schema: {type: string, format: binary}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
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
        '401': {$ref: '#/components/responses/Unauthorized'}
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
        '401': {$ref: '#/components/responses/Unauthorized'}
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
        '401': {$ref: '#/components/responses/Unauthorized'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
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
        '401': {$ref: '#/components/responses/Unauthorized'}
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
        '401': {$ref: '#/components/responses/Unauthorized'}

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
        '401': {$ref: '#/components/responses/Unauthorized'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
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
        '401': {$ref: '#/components/responses/Unauthorized'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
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
        '401': {$ref: '#/components/responses/Unauthorized'}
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
        '401': {$ref: '#/components/responses/Unauthorized'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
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
        '401': {$ref: '#/components/responses/Unauthorized'}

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
                additionalProperties: false
                required: [arm, base, base_geometric, base_modes, base_controllers]
                properties:
                  arm:
                    type: array
                    items: {type: string}
                  base:
                    type: array
                    items: {type: string}
                  base_geometric:
                    type: array
                    items: {type: string}
                  base_modes:
                    type: array
                    items: {type: string, enum: [control, dubins, reeds_shepp]}
                  base_controllers:
                    type: array
                    items: {type: string, enum: [smooth, waypoint]}
        '401': {$ref: '#/components/responses/Unauthorized'}

  /v1/plan:
    post:
      tags: [planning]
      summary: Plan a motion (a job run by the planning workers).
      description: |
        The goal is validated before any planning starts (limits, IK reachability, start and goal
        collisions) and refused at once with 422 and the reason. Otherwise a job is created:
        202 with the job, or, with `"wait": true`, 200 with the finished job (its `status` may be
        `failed` with an `error`; the job id is always returned). 429 `queue_full` when the
        planning queue is full or 64 requests are pending validation already.

        `group` is `arm` (default), `base` or `whole_body` (base and arm together).
        `base` is read only for group base, and `path_constraint`, `velocity_scale`,
        `acceleration_scale` and `simplify_timeout` only for group arm: given for the other
        group they are refused with 422 wrong_group. Angles are in radians: `goal.pose2d.theta`
        and `base.start.theta` beyond ±2π are 422 out_of_range ("angles are in radians"), and
        `x`, `y` beyond ±1000 m too. `timeout` is at most 300 s (422).

        A job's `request` echoes the request, or is `{"omitted": true, "bytes": N}` when it was
        over 64 KiB. `?fields=-result.trajectory` leaves the dense trajectory out of the answer
        (see `GET /v1/jobs/{id}`).
      operationId: postPlan
      parameters:
        - $ref: '#/components/parameters/JobFields'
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
          headers:
            Location: {$ref: '#/components/headers/JobLocation'}
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Job'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '413': {$ref: '#/components/responses/PayloadTooLarge'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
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
        '401': {$ref: '#/components/responses/Unauthorized'}

  /v1/jobs/{id}:
    parameters:
      - {name: id, in: path, required: true, schema: {type: string}}
    get:
      tags: [planning]
      summary: One job, with its request and result.
      operationId: getJob
      parameters:
        - $ref: '#/components/parameters/JobFields'
      responses:
        '200':
          description: The job.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Job'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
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
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
        '409': {$ref: '#/components/responses/Conflict'}

  /v1/jobs/{id}/trace:
    parameters:
      - {name: id, in: path, required: true, schema: {type: string}}
    get:
      tags: [planning]
      summary: Desired and actual joint positions over an execution (50 Hz), a page at a time.
      description: |
        A trace keeps at most 30000 samples: a longer execution's trace is thinned (to half its
        rate each time it fills). `total` is the number of samples recorded; `time`, `desired` and
        `actual` hold the page of at most `limit` samples from `offset`. 404 no_trace for a plan
        job; 422 out_of_range for an `offset` below 0 or a `limit` outside [1, 10000]. The traces
        of finished executions share 64 MiB: past it the oldest are let go (`dropped`, the job
        itself stays).
      operationId: getJobTrace
      parameters:
        - name: offset
          in: query
          description: index of the first sample of the page
          schema: {type: integer, minimum: 0, default: 0}
        - name: limit
          in: query
          description: samples in the page at most
          schema: {type: integer, minimum: 1, maximum: 10000, default: 10000}
      responses:
        '200':
          description: The trace's page.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Trace'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
        '422': {$ref: '#/components/responses/Unprocessable'}

  /v1/execute:
    post:
      tags: [planning]
      summary: Execute a plan (by job id) or an explicit arm trajectory, in the simulation.
      description: |
        The arm follows the trajectory with its PIDs (with feedforward); the job reports progress
        and, when done, the goal and tracking errors. 404 for an unknown plan, 409 when the plan is
        still running, the arm is busy or not at the trajectory's start, 422 for a failed plan or a
        trajectory outside the limits. An arm plan's path is re-checked against the world as it is
        when the execution starts, with the plan's collision sources and no padding, at every
        point (the swept check): 409 plan_stale when it now collides (an object added, the base
        moved or the OctoMap changed since planning).

        A base plan is driven by the base `controller` (smooth or waypoint) in the simulation
        thread; its job reports progress (fraction, cross-track error, phase), and when done the
        final pose error, execution time and cross-track errors; the trace holds desired and
        actual (x, y, theta). While it runs a monitor re-checks the rest of the path against the
        world a few times a second and stops the base (job failed, the reason naming what blocks
        it) when something appears in it. 409 base_busy when a base execution runs, 409
        start_mismatch when the base is more than 0.1 m from the plan's start or heads more than
        0.35 rad away from its start heading; 422 wrong_group for an arm plan with `controller`
        or `group: base`, and the reverse. Manual base commands are refused (409) meanwhile.
        The arm and the base do not execute at once (a base plan's footprint is checked for the
        arm's posture): an arm execution while the base executes is 409 base_busy, a base
        execution while the arm executes 409 arm_busy.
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
          headers:
            Location: {$ref: '#/components/headers/JobLocation'}
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Job'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
        '409': {$ref: '#/components/responses/Conflict'}
        '413': {$ref: '#/components/responses/PayloadTooLarge'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '422': {$ref: '#/components/responses/Unprocessable'}
        '429': {$ref: '#/components/responses/Busy'}
        '503': {$ref: '#/components/responses/Unavailable'}

  /v1/tasks/pick:
    post:
      tags: [tasks]
      summary: Pick an object up (a task job); stages open, pre-grasp, approach, close, lift.
      description: |
        Grasps are generated for the object's primitive shape (an upright cylinder: around its
        axis every 22.5 degrees, the pads 3.3 cm above its centre; an upright box: through its
        side faces narrower than the jaw), ranked by how directly they face the arm, and the first
        whose pre-grasp (6 cm back along the fingers) and grasp have collision-free IK solutions
        is taken. Then: open the gripper, plan and move to the pre-grasp (known objects, 1 cm
        padding), approach along the fingers in a straight line (at least 4 of the 6 cm, 1 mm
        padding), close with `force` until both pads press the object, lift 5 cm straight up.
        The job's progress names the stage; its result lists every stage with its planning time,
        execution time and figures. Cancel brakes the arm along its path; a gripper stage always
        finishes, so the object ends held or not, never in between.
        When no grasp is in reach from where the base stands, the task drives first: stages
        `base placement` (base poses around the object tried nearest first, kept when the robot
        stands there collision-free and a grasp is in reach; its figures give the pose, travel
        and the poses tried), `carry` (the arm to its home posture), `drive` (a Reeds-Shepp base
        plan with the arm as it stands, followed by the smooth controller; figures path_length,
        position_error, yaw_error), then the grasp is checked again from where the base stopped
        and the pick goes on. Such a job's group is whole_body.
        Refused before anything moves: 404 unknown_object, 409 holding (the gripper holds
        something), 409 conflict (a task runs), 422 not_graspable (fixed, too wide, not upright),
        422 goal_unreachable (no grasp in reach from here nor from any base pose tried).
      operationId: postTaskPick
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/PickTaskRequest'}
      responses:
        '200':
          description: The finished task (wait).
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Job'}
        '202':
          description: The task job, started.
          headers:
            Location: {$ref: '#/components/headers/JobLocation'}
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Job'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
        '409': {$ref: '#/components/responses/Conflict'}
        '413': {$ref: '#/components/responses/PayloadTooLarge'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '422': {$ref: '#/components/responses/Unprocessable'}
        '429': {$ref: '#/components/responses/Busy'}
        '503': {$ref: '#/components/responses/Unavailable'}

  /v1/tasks/place:
    post:
      tags: [tasks]
      summary: Put the held object down (a task job); stages transport, lower, release, retreat.
      description: |
        `position` is where the object's centre should end, upright on a support surface (a
        box's top under it within 1 cm). The arm carries the object (it is attached in the
        planning scene while grasped) to 5 cm above the place, lowers it in a straight line,
        opens, and backs off along the fingers. The result's figures give the placement error
        (placement_error_xy, placement_error_z, m) and the object's tilt (rad) as simulated.
        Refused before anything moves: 409 not_attached (the gripper does not hold it), 422
        not_graspable (it is welded by POST /v1/scene/attach, not held by the fingers: detach
        it), 422 invalid_goal (no surface under the position), 422 goal_unreachable (no
        straight lowering from above it in reach that keeps the arm's links 1 cm from the known
        objects and its hand 1 mm, from here or from any base pose tried).
        Out of reach from where the base stands, the place drives first as a pick does (stages
        base placement, carry, drive), carrying the object pulled in over the base, upright.
      operationId: postTaskPlace
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/PlaceTaskRequest'}
      responses:
        '200':
          description: The finished task (wait).
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Job'}
        '202':
          description: The task job, started.
          headers:
            Location: {$ref: '#/components/headers/JobLocation'}
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Job'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '409': {$ref: '#/components/responses/Conflict'}
        '413': {$ref: '#/components/responses/PayloadTooLarge'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '422': {$ref: '#/components/responses/Unprocessable'}
        '429': {$ref: '#/components/responses/Busy'}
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
        '401': {$ref: '#/components/responses/Unauthorized'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '422': {$ref: '#/components/responses/Unprocessable'}
        '429': {$ref: '#/components/responses/Busy'}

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
        '401': {$ref: '#/components/responses/Unauthorized'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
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
        '401': {$ref: '#/components/responses/Unauthorized'}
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
        '401': {$ref: '#/components/responses/Unauthorized'}
        '409': {$ref: '#/components/responses/Conflict'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '422': {$ref: '#/components/responses/Unprocessable'}
        '429': {$ref: '#/components/responses/Busy'}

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
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
        '409': {$ref: '#/components/responses/Conflict'}
        '422': {$ref: '#/components/responses/Unprocessable'}
        '429': {$ref: '#/components/responses/Busy'}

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
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
        '409': {$ref: '#/components/responses/Conflict'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '422': {$ref: '#/components/responses/Unprocessable'}
        '429': {$ref: '#/components/responses/Busy'}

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
        '401': {$ref: '#/components/responses/Unauthorized'}
        '409': {$ref: '#/components/responses/Conflict'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '429': {$ref: '#/components/responses/Busy'}

  /v1/scene/import:
    post:
      tags: [scene]
      summary: Add (or replace) objects from MoveIt's text .scene format.
      description: |
        The body is the .scene text, sent as `Content-Type: text/plain` (any other type is 415),
        up to 8 MiB; a malformed one is a 400 malformed_scene naming the line. At most 256 objects
        (422 out_of_range beyond, refused before any work).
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
        '401': {$ref: '#/components/responses/Unauthorized'}
        '409': {$ref: '#/components/responses/Conflict'}
        '413': {$ref: '#/components/responses/PayloadTooLarge'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '422': {$ref: '#/components/responses/Unprocessable'}
        '429': {$ref: '#/components/responses/Busy'}

components:
  securitySchemes:
    bearer:
      type: http
      scheme: bearer
      description: >
        Needed only when the server was started with `--token` (or `PORTHOS_TOKEN`): then every
        request but GET /v1/health sends `Authorization: Bearer <token>` (401 unauthorized
        otherwise). A server without a token ignores the header.
    query_token:
      type: apiKey
      in: query
      name: token
      description: >
        The WebSocket routes (/v1/stream, /v1/foxglove) also take the token as `?token=`, since a
        browser's WebSocket cannot send headers.

  headers:
    JobLocation:
      description: The job's URL, `/v1/jobs/<id>`.
      schema: {type: string, example: /v1/jobs/job-1}
    RetryAfter:
      description: Seconds to wait before trying again.
      schema: {type: integer, minimum: 0}

  parameters:
    JobFields:
      name: fields
      in: query
      description: >
        Cut the job down: comma-separated dotted paths to keep (`result.path_length,progress`), or,
        with a leading `-`, to leave out (`-result.trajectory,-request`: a plan without its dense
        trajectory). `id`, `kind`, `group`, `status` and `created_at` always come. A path that is
        not a job field at the top is 400 unknown_field; nested paths a job does not have are
        skipped.
      schema: {type: string}
      example: '-result.trajectory,-request'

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
      headers:
        Allow:
          description: The path's methods and OPTIONS, e.g. `GET, OPTIONS`.
          schema: {type: string}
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
      description: >
        A bounded queue is full (`queue_full`, `render_busy`); retry later, after Retry-After
        seconds. (The HTTP layer's 429 `too_many_connections` may answer any route too.)
      headers:
        Retry-After: {$ref: '#/components/headers/RetryAfter'}
      content:
        application/json:
          schema: {$ref: '#/components/schemas/Error'}
    Unavailable:
      description: The service needed cannot run now (rendering failed, shutting down).
      content:
        application/json:
          schema: {$ref: '#/components/schemas/Error'}

    # The HTTP layer's own errors, which any route may answer (info.description).
    MalformedHttp:
      description: >
        `malformed_http` (bad framing, a bad target or query), `missing_host` or `bad_host` (no
        Host, several, or one the server does not answer to).
      content:
        application/json:
          schema: {$ref: '#/components/schemas/Error'}
    Unauthorized:
      description: >
        `unauthorized`: the server was started with a token and the request has no
        `Authorization: Bearer <token>`, or a wrong one.
      headers:
        WWW-Authenticate:
          description: Always `Bearer realm="porthos"`.
          schema: {type: string, enum: ['Bearer realm="porthos"']}
      content:
        application/json:
          schema: {$ref: '#/components/schemas/Error'}
    UpgradeRequired:
      description: >
        `upgrade_required`: a WebSocket route asked with a plain GET; connect with a WebSocket
        client. Has `Upgrade: websocket`.
      headers:
        Upgrade:
          schema: {type: string, enum: [websocket]}
      content:
        application/json:
          schema: {$ref: '#/components/schemas/Error'}
    ForbiddenOrigin:
      description: >
        `forbidden_origin`: the request came from a page of another origin (its Origin is not the
        server's own nor allowed with --allow-origin, or Sec-Fetch-Site says cross-site or
        same-site without an allowed Origin).
      content:
        application/json:
          schema: {$ref: '#/components/schemas/Error'}
    UnsupportedMediaType:
      description: >
        `unsupported_media_type`: a non-empty body whose Content-Type is not the route's
        (application/json; text/plain for POST /v1/scene/import).
      content:
        application/json:
          schema: {$ref: '#/components/schemas/Error'}
    TooManyConnections:
      description: >
        `too_many_connections`: over --max-connections open connections, or over
        --max-connections-per-client from this address.
      headers:
        Retry-After: {$ref: '#/components/headers/RetryAfter'}
      content:
        application/json:
          schema: {$ref: '#/components/schemas/Error'}
    HeadersTooLarge:
      description: '`headers_too_large`: the request headers are over 16 KiB.'
      content:
        application/json:
          schema: {$ref: '#/components/schemas/Error'}
    Overloaded:
      description: >
        `overloaded`: too many response bytes are waiting on slow clients (--response-budget-mb);
        or the server is shutting down.
      headers:
        Retry-After: {$ref: '#/components/headers/RetryAfter'}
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
            code:
              type: string
              description: >
                What went wrong, for programs (the status says which kind). The one list is
                common/include/porthos/common/error.hpp; tests/api/test_spec.py keeps this enum
                equal to it.
              example: out_of_range
              enum:
                - bad_request
                - malformed_http
                - malformed_json
                - malformed_scene
                - malformed_urdf
                - invalid_type
                - invalid_number
                - invalid_request
                - missing_field
                - unknown_field
                - unknown_parameter
                - missing_host
                - bad_host
                - unauthorized
                - forbidden_origin
                - not_found
                - unknown_route
                - unknown_job
                - unknown_plan
                - unknown_object
                - no_trace
                - method_not_allowed
                - conflict
                - arm_busy
                - base_busy
                - gripper_busy
                - not_paused
                - attached
                - not_attached
                - not_between_fingers
                - holding
                - name_taken
                - job_finished
                - plan_not_ready
                - plan_stale
                - start_mismatch
                - overlaps_robot
                - payload_too_large
                - unsupported_media_type
                - unprocessable
                - out_of_range
                - invalid_value
                - invalid_goal
                - invalid_name
                - invalid_scene
                - invalid_bounds
                - invalid_parameter
                - empty
                - wrong_group
                - unknown_joint
                - unknown_group
                - unknown_link
                - unknown_camera
                - unknown_controller
                - unknown_keyframe
                - unknown_planner
                - unknown_scene
                - unsupported_planner
                - not_attachable
                - not_graspable
                - not_removable
                - plan_failed
                - start_in_collision
                - start_within_padding
                - start_out_of_bounds
                - start_out_of_limits
                - start_violates_constraint
                - goal_in_collision
                - goal_out_of_bounds
                - goal_unreachable
                - goal_violates_constraint
                - place_unsupported
                - queue_full
                - render_busy
                - too_many_connections
                - headers_too_large
                - upgrade_required
                - internal
                - unavailable
                - render_unavailable
                - render_failed
                - octomap_failed
                - overloaded
            message: {type: string, description: 'what went wrong, for people'}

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
    Pose2DRequest:
      description: >
        A pose in the plane given in a request: x and y within 1000 m, theta in radians within a
        turn either way (beyond is 422 out_of_range; degrees given by mistake are caught so).
      type: object
      additionalProperties: false
      required: [x, y, theta]
      properties:
        x: {type: number, minimum: -1000, maximum: 1000, description: m}
        y: {type: number, minimum: -1000, maximum: 1000, description: m}
        theta: {type: number, minimum: -6.283185307179586, maximum: 6.283185307179586, description: 'heading, rad in [-2 pi, 2 pi]'}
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
        - {type: number, exclusiveMinimum: true, minimum: 0, maximum: 1000}
        - {type: string, enum: [max]}

    Health:
      type: object
      additionalProperties: false
      required: [status, version, scene, sim_time, uptime, events, instability_resets, validation_queue]
      properties:
        status: {type: string, enum: [ok]}
        version: {type: string}
        scene: {type: string}
        sim_time: {type: number}
        uptime: {type: number, description: seconds since start (wall clock)}
        events: {type: integer, minimum: 0, description: events logged since start (GET /v1/events)}
        instability_resets: {type: integer, minimum: 0, description: numerical divergences survived}
        validation_queue:
          type: object
          additionalProperties: false
          required: [pending, capacity]
          description: >-
            Requests checked off the I/O threads, one at a time (plans, IK, executions of plans,
            world changes): `pending` counts those accepted and not finished, the one being
            checked among them. At `capacity`, such requests are refused at once with 429
            `queue_full` and Retry-After. (The base's path monitors run on the same thread and
            are not counted.)
          properties:
            pending: {type: integer, minimum: 0}
            capacity: {type: integer, minimum: 1}

    Events:
      type: object
      additionalProperties: false
      required: [count, events]
      properties:
        count: {type: integer, minimum: 0, description: events logged since start (the newest id)}
        events:
          type: array
          description: the kept events (the last 100) with an id greater than `since`, oldest first
          items:
            type: object
            additionalProperties: false
            required: [id, sim_time, kind, message]
            properties:
              id: {type: integer, minimum: 1, description: '1, 2, ... since the start'}
              sim_time: {type: number}
              kind:
                type: string
                enum: [diverged, overflow]
                description: >
                  diverged - the physics diverged and the simulation restored itself; overflow - a
                  buffer overflowed
              message: {type: string}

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
          required: [max_opening, tcp]
          properties:
            max_opening: {type: number}
            tcp:
              type: object
              additionalProperties: false
              description: >-
                The grasp frame (tool centre point between the pads): a site fixed on `link`,
                at `position` (m) and `orientation` (x y z w) in that link's frame.
              required: [site, link, position, orientation]
              properties:
                site: {type: string}
                link: {type: string}
                position: {$ref: '#/components/schemas/Vector3'}
                orientation: {$ref: '#/components/schemas/Quaternion'}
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

    BasePose:
      type: object
      additionalProperties: false
      description: A pose in the base frame (base_link, which moves with the robot).
      required: [frame, position, orientation]
      properties:
        frame: {type: string, enum: [base]}
        position: {$ref: '#/components/schemas/Vector3'}
        orientation: {$ref: '#/components/schemas/Quaternion'}
    State:
      type: object
      additionalProperties: false
      required: [sim_time, step, real_time_factor, rtf, paused, base, joints, gripper,
                 end_effector, contacts, control, instability_resets]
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
          description: >-
            Closing, each finger moves on its position setpoint until its pad touches something
            outside the robot, then presses it with the grip force (`force`) until the gripper is
            told to open (or the pad has lost contact for 20 ms: it closes on its setpoint
            again). A grasped object is held by the pads' contacts and friction alone.
          required: [opening, target_opening, force, tcp, closing, grasped, holding, fingers]
          properties:
            opening: {type: number, description: distance between the fingers (m)}
            tcp:
              type: object
              additionalProperties: false
              description: >-
                The tool centre point between the finger pads (site gripper_tcp, the grasp
                frame: 6.7 cm ahead of link7, axes as link7's; GET /v1/robot gives the offset),
                in the world, and in the base frame as `pose_base`.
              required: [frame, position, orientation, pose_base]
              properties:
                frame: {type: string, enum: [world]}
                position: {$ref: '#/components/schemas/Vector3'}
                orientation: {$ref: '#/components/schemas/Quaternion'}
                pose_base: {$ref: '#/components/schemas/BasePose'}
            target_opening: {type: number, description: m}
            force: {type: number, description: grip force per finger of the last command (N)}
            closing: {type: boolean, description: the last command closes the gripper}
            grasped: {type: boolean, description: both fingers press the same object}
            holding:
              type: string
              nullable: true
              description: >-
                The object held: grasped between the fingers, or attached to a link with
                POST /v1/scene/attach. Null when nothing is held.
            fingers:
              type: object
              additionalProperties: false
              required: [right, left]
              properties:
                right: {$ref: '#/components/schemas/FingerState'}
                left: {$ref: '#/components/schemas/FingerState'}
        end_effector:
          type: object
          additionalProperties: false
          description: >-
            link7's pose in the world (`pose`) and in the base frame (`pose_base`: base_link, the
            frame plan goals use by default). Grasps place the gripper's tcp, not link7.
          required: [link, pose, pose_base]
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
            pose_base: {$ref: '#/components/schemas/BasePose'}
        contacts:
          type: array
          description: >-
            The robot touching the world, strongest first (at most 16 pairs): e.g. the base
            pushing against a table. Wheels on the floor and the finger pads (see
            `gripper.fingers`) with what they hold are left out.
          items:
            type: object
            additionalProperties: false
            required: [link, with, force]
            properties:
              link: {type: string, description: the robot's body}
              with: {type: string, description: 'the body touched, or the world geom (floor, wall)'}
              force: {type: number, minimum: 0, description: 'normal force, N, summed over the pair'}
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
        watchdog_timeout: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 60, description: s}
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

    FingerState:
      type: object
      additionalProperties: false
      required: [touching, normal_force, pressing]
      properties:
        touching:
          type: string
          nullable: true
          description: the object (or world geom) the finger's pad touches outside the robot
        normal_force: {type: number, description: the pad's contact normal force (N)}
        pressing: {type: boolean, description: the finger presses with the grip force}
    GripperRequest:
      type: object
      additionalProperties: false
      description: Exactly one of `command` and `opening`.
      properties:
        command: {type: string, enum: [open, close]}
        opening: {type: number, minimum: 0, description: distance between the fingers (m)}
        force:
          type: number
          minimum: 0.5
          maximum: 5.5
          default: 3.0
          description: >-
            Grip force per finger (N) once its pad touches an object; the claws' limit is
            5.5 N. Out of range is 422 out_of_range.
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
        steps: {type: integer, minimum: 1, maximum: 50000, default: 1}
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
        realism: {type: boolean, description: 'range limits, quantisation and noise'}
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
        resolution: {type: number, minimum: 0.02, maximum: 1, description: m}
        prob_hit: {type: number, exclusiveMinimum: true, minimum: 0.5, exclusiveMaximum: true, maximum: 1}
        prob_miss: {type: number, exclusiveMinimum: true, minimum: 0, exclusiveMaximum: true, maximum: 0.5}
        clamping_min: {type: number, exclusiveMinimum: true, minimum: 0, exclusiveMaximum: true, maximum: 1}
        clamping_max: {type: number, exclusiveMinimum: true, minimum: 0, exclusiveMaximum: true, maximum: 1}
        max_range: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 6, description: m}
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
    CartesianPath:
      type: object
      additionalProperties: false
      description: >-
        A straight-line motion of the gripper (link7) through the waypoints, as MoveIt's
        computeCartesianPath: positions interpolated linearly and orientations by slerp, one IK
        solution every `step` m (or 0.02 rad of turn), each from the one before. The path ends
        early where IK fails, a joint would jump more than `max_joint_jump`, or (with
        `avoid_collisions`) a state comes closer than the padding; the result's
        `cartesian.fraction` says how much was achieved, and the plan succeeds when that is at
        least `min_fraction` (a shorter one fails with the reason). The path is then checked at
        every point, timed and executed like any arm plan. Not with planner, params,
        path_constraint or simplify_timeout (400).
      required: [waypoints]
      properties:
        waypoints:
          type: array
          minItems: 1
          maxItems: 100
          items:
            type: object
            additionalProperties: false
            required: [position]
            properties:
              position: {$ref: '#/components/schemas/Vector3'}
              orientation:
                allOf: [{$ref: '#/components/schemas/Quaternion'}]
                description: absent keeps the previous waypoint's (the start's for the first)
        frame:
          type: string
          enum: [base, world, tool]
          default: base
          description: >-
            tool: offsets from the gripper's pose at the start, in its own axes (link7: the
            fingers point along +y, close along x), e.g. [0, 0.06, 0] approaches 6 cm.
        step: {type: number, minimum: 0.0005, maximum: 0.1, default: 0.005, description: m}
        max_joint_jump: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 3.15, default: 0.2, description: rad between steps}
        avoid_collisions: {type: boolean, default: true}
        min_fraction: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 1, default: 1}
    PlanRequest:
      type: object
      additionalProperties: false
      description: A `goal`, or (arm) a `cartesian` path instead.
      properties:
        group:
          type: string
          enum: [arm, base, whole_body]
          default: arm
          description: 'whole_body: base and arm together (SE(2) x R^7); its goal is pose2d with joints (a configuration; joints not given stay) or a gripper pose (IK at the base, else base placement); executed by POST /v1/execute as one job'
        goal:
          type: object
          additionalProperties: false
          description: Exactly one of joints, pose (arm) or pose2d (base); whole_body takes pose2d with joints, or pose.
          properties:
            joints:
              type: object
              additionalProperties: {type: number}
            pose: {$ref: '#/components/schemas/PoseGoal'}
            pose2d: {$ref: '#/components/schemas/Pose2DRequest'}
        cartesian: {$ref: '#/components/schemas/CartesianPath'}
        planner: {type: string, description: 'arm default RRTConnect, base RRT (control) or RRTConnect (dubins, reeds_shepp); GET /v1/planners; any letter case (rrtconnect is RRTConnect, as the result reports it)'}
        params:
          type: object
          description: Planner parameters, passed through to OMPL. For the arm without a path_constraint, RRTConnect's `range` defaults to 0.5 (rad, joint-space distance; OMPL's own default is a fifth of the space's extent, 1.52 rad here), which gives shorter gripper paths at the same cost.
          additionalProperties:
            oneOf: [{type: string}, {type: number}, {type: boolean}]
        timeout: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 300, default: 5, description: 's (the base defaults to 30)'}
        seed: {type: integer, minimum: 0}
        wait: {type: boolean, default: false}
        collision: {$ref: '#/components/schemas/CollisionSpec'}
        path_constraint:
          type: object
          additionalProperties: false
          description: group arm only (422 wrong_group otherwise)
          required: [orientation]
          properties:
            orientation: {$ref: '#/components/schemas/Quaternion'}
            frame: {type: string, enum: [base, world], default: base}
            tolerance:
              oneOf:
                - {type: number}
                - {type: array, items: {type: number}, minItems: 3, maxItems: 3}
        velocity_scale: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 1, default: 1, description: group arm only}
        acceleration_scale: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 1, default: 1, description: group arm only}
        simplify_timeout: {type: number, minimum: 0, maximum: 60, default: 0.5, description: 's, group arm only: bounds the search for a better goal, and on the orientation constraint OMPL''s repeated simplification; one round of simplification always runs'}
        base: {$ref: '#/components/schemas/BasePlanOptions'}
    BasePlanOptions:
      type: object
      additionalProperties: false
      description: >
        Base planning options (group base only: 422 wrong_group otherwise). For the base
        `timeout` defaults to 30 s and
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
        start: {$ref: '#/components/schemas/Pose2DRequest'}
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
        turning_radius: {type: number, default: 0.5, description: 'm (dubins, reeds_shepp, and the goal connection)'}
        connect_radius:
          type: number
          default: 1.0
          minimum: 0
          maximum: 10
          description: >
            control mode - a state this close (m) to the goal ends the search when a Dubins curve
            (Reeds-Shepp with reverse) from it to the goal is collision-free; the path then ends
            exactly at the goal. 0 - only states within the tolerances end it.
        position_tolerance: {type: number, default: 0.05, description: "m, the path's end from the goal"}
        yaw_tolerance: {type: number, default: 0.1, description: rad}
    BasePlanResult:
      type: object
      additionalProperties: false
      required: [planner, mode, planning_time, simplify_time, states_sampled, validity_checks, path,
                 controls, path_states, connected, path_length, path_duration, goal, goal_position_error,
                 goal_yaw_error, bounds, trajectory]
      properties:
        planner: {type: string}
        mode: {type: string, enum: [control, dubins, reeds_shepp, turn_drive_turn], description: 'turn_drive_turn: the base part of a whole_body plan'}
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
        path_duration: {type: number, description: "s, the controls' durations summed"}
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
    StateClearance:
      type: object
      additionalProperties: false
      description: >-
        A plan the planner could not solve (no path within the timeout): its start's or (first)
        goal's unpadded distance to the world it was checked against (m; null with nothing to
        collide with) and the closest pair (robot link, obstacle). A start or goal that keeps little more than the padding is the usual reason
        a planner finds no path.
      required: [distance, closest]
      properties:
        distance: {type: number, nullable: true}
        closest:
          type: array
          nullable: true
          items: {type: string}
          minItems: 2
          maxItems: 2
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
        validity_checks: {type: integer, description: configurations evaluated (checked or proved free); a repeated question answered from the planner's memo is not counted}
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
        valid:
          type: boolean
          description: >-
            The path keeps the requested padding from the world at every point, not only at the
            states the planner checked (motions are re-checked wherever any point of the robot,
            or of what it holds, may have moved 4 mm), and, with a path constraint, every timed
            point is within its tolerance. Plans are returned only when valid.
        min_clearance:
          type: number
          description: >-
            m: the smallest distance from the robot and what it holds to the objects and the
            OctoMap, sampled at 12 points along the path (absent with nothing to collide with).
        max_orientation_deviation: {type: number, description: "rad, with a path constraint"}
        start_clearance: {$ref: '#/components/schemas/StateClearance'}
        goal_clearance: {$ref: '#/components/schemas/StateClearance'}
        cartesian:
          type: object
          additionalProperties: false
          description: Cartesian paths only.
          required: [fraction, max_line_deviation]
          properties:
            fraction: {type: number, description: the share of the path's steps achieved}
            max_line_deviation: {type: number, description: "m: the gripper's largest distance from the lines at the timed samples"}
            stopped: {type: string, description: why a partial path stopped early}
        trajectory: {$ref: '#/components/schemas/TrajectoryPoints'}
    ArmExecutionResult:
      type: object
      additionalProperties: false
      required: [duration, trajectory_duration, goal_error, goal_reached, max_tracking_error,
                 rms_tracking_error, contacts, started_at_sim_time]
      properties:
        duration: {type: number}
        trajectory_duration: {type: number}
        goal_error: {type: number, description: largest joint error at the end (rad)}
        goal_reached:
          type: boolean
          description: >-
            The arm settled at the goal: every joint within 0.01 rad of it and slower than
            0.02 rad/s for 0.1 s, within 2 s of the trajectory's end. A succeeded execution always
            has it; a failed one (it did not settle) does not.
        max_tracking_error: {type: number}
        rms_tracking_error: {type: number}
        contacts:
          type: array
          description: arm body / other body pairs that touched during the execution
          items: {type: string}
        started_at_sim_time: {type: number}
    PickTaskRequest:
      type: object
      additionalProperties: false
      required: [object]
      properties:
        object: {type: string, description: a free body of the scene or an added dynamic object}
        grasp:
          type: object
          additionalProperties: false
          required: [position, orientation]
          description: >-
            The grasp to use instead of generated ones: the tool centre point (between the pads)
            when the fingers close, in the world frame. The fingers point along the orientation's
            y axis (the approach runs along it) and close along its x axis. The point must lie in
            the object (within 5 mm; 422 invalid_goal with the distance otherwise).
          properties:
            position: {$ref: '#/components/schemas/Vector3'}
            orientation: {$ref: '#/components/schemas/Quaternion'}
            frame: {type: string, enum: [world], default: world}
        force: {type: number, minimum: 0.5, maximum: 5.5, default: 3.0, description: grip force per finger (N)}
        timeout: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 600, default: 60, description: s of simulated time}
        wait: {type: boolean, default: false}
    PlaceTaskRequest:
      type: object
      additionalProperties: false
      required: [object, position]
      properties:
        object: {type: string}
        position: {$ref: '#/components/schemas/Vector3'}
        frame: {type: string, enum: [world], default: world}
        timeout: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 600, default: 60, description: s of simulated time}
        wait: {type: boolean, default: false}
    TaskResult:
      type: object
      additionalProperties: false
      required: [stages, figures, holding]
      properties:
        stages:
          type: array
          items:
            type: object
            additionalProperties: false
            required: [name, status, error, planning_time, execution_time, sim_time_start, sim_time_end, figures]
            properties:
              name:
                type: string
                description: >-
                  base placement, carry, drive (when the base must move first); open, pre-grasp,
                  approach, close, lift (pick); transport, lower, release, retreat (place)
              status: {type: string, enum: [succeeded, failed, canceled]}
              error: {type: string}
              planning_time: {type: number, description: s of wall time}
              execution_time: {type: number, description: s of simulated time}
              sim_time_start: {type: number}
              sim_time_end: {type: number}
              figures:
                type: object
                description: >-
                  arm stages: path_length (m), fraction (Cartesian stages), max_tracking_error
                  (rad); base placement: x, y (m), theta (rad), travel (m), turn (rad),
                  poses_tried, search_time (s); drive: path_length, position_error (m),
                  yaw_error (rad), max_cross_track_error (m)
                additionalProperties: {type: number}
        figures:
          type: object
          description: sim_time (s); for place, placement_error_xy and placement_error_z (m), tilt (rad)
          additionalProperties: {type: number}
        holding:
          type: string
          nullable: true
    JobSummary:
      type: object
      additionalProperties: false
      required: [id, kind, group, status, created_at]
      properties:
        id: {type: string}
        kind: {type: string, enum: [plan, execute, task]}
        group: {type: string, enum: [arm, base, whole_body], description: 'whole_body: a task that drives the base and moves the arm'}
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
            stage: {type: string, description: 'tasks: the stage running'}
            stage_index: {type: integer, minimum: 0}
            stages: {type: integer, minimum: 0}
    Job:
      type: object
      additionalProperties: false
      required: [id, kind, group, status, created_at, request]
      properties:
        id: {type: string}
        kind: {type: string, enum: [plan, execute, task]}
        group: {type: string, enum: [arm, base, whole_body], description: 'whole_body: a task that drives the base and moves the arm'}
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
            stage: {type: string, description: 'tasks: the stage running'}
            stage_index: {type: integer, minimum: 0}
            stages: {type: integer, minimum: 0}
        request:
          type: object
          description: >
            The request that created the job (unless left out with `?fields=`), or
            `{"omitted": true, "bytes": N}` when it was over
            64 KiB.
          properties:
            omitted: {type: boolean, enum: [true]}
            bytes: {type: integer, minimum: 0}
        result:
          anyOf:
            - {$ref: '#/components/schemas/ArmPlanResult'}
            - {$ref: '#/components/schemas/ArmExecutionResult'}
            - {$ref: '#/components/schemas/BasePlanResult'}
            - {$ref: '#/components/schemas/BasePlanFailure'}
            - {$ref: '#/components/schemas/BaseExecutionResult'}
            - {$ref: '#/components/schemas/TaskResult'}
            - {$ref: '#/components/schemas/WholeBodyPlanResult'}
            - {$ref: '#/components/schemas/WholeBodyPlanFailure'}
            - {$ref: '#/components/schemas/WholeBodyExecutionResult'}
    WholeBodyConfiguration:
      type: object
      additionalProperties: false
      required: [pose2d, joints]
      properties:
        pose2d: {$ref: '#/components/schemas/Pose2D'}
        joints:
          type: object
          description: the arm's joints, rad
          additionalProperties: {type: number}
    WholeBodyPlanResult:
      type: object
      additionalProperties: false
      description: >
        A whole_body plan: base and arm planned together in SE(2) x R^7. The base steers by
        turning in place, driving straight (forwards or backwards) and turning in place, which
        the skid-steer base follows exactly; the arm moves along. `trajectory` (the arm) and
        `base.trajectory` share one clock and one set of sample times.
      required: [planner, planning_time, simplify_time, validity_checks, goal, path, base_travel,
                 base_turn, arm_path_length, ee_path_length, valid, duration, trajectory, base]
      properties:
        planner: {type: string}
        planning_time: {type: number, description: s}
        simplify_time: {type: number, description: s}
        validity_checks: {type: integer}
        goal: {$ref: '#/components/schemas/WholeBodyConfiguration'}
        path:
          type: array
          description: the waypoints
          items: {$ref: '#/components/schemas/WholeBodyConfiguration'}
        base_travel: {type: number, description: m driven}
        base_turn: {type: number, description: rad turned}
        arm_path_length: {type: number, description: rad in joint space}
        ee_path_length: {type: number, description: m travelled by the gripper in the world}
        valid: {type: boolean, description: 'checked every 4 mm of any point''s travel, with the paddings'}
        duration: {type: number, description: s}
        trajectory: {$ref: '#/components/schemas/TrajectoryPoints'}
        base: {$ref: '#/components/schemas/BasePlanResult'}
    WholeBodyPlanFailure:
      type: object
      additionalProperties: false
      required: [planner, planning_time, validity_checks]
      properties:
        planner: {type: string}
        planning_time: {type: number}
        validity_checks: {type: integer}
    WholeBodyExecutionResult:
      type: object
      additionalProperties: false
      description: the arm's and the base's halves of a whole_body execution, started in the same step
      required: [arm, base]
      properties:
        arm: {$ref: '#/components/schemas/ArmExecutionResult'}
        base: {$ref: '#/components/schemas/BaseExecutionResult'}
        error: {type: string}
    Trace:
      type: object
      additionalProperties: false
      required: [id, joints, total, offset, dropped, time, desired, actual]
      properties:
        id: {type: string}
        joints:
          type: array
          items: {type: string}
        total: {type: integer, minimum: 0, description: samples recorded (at most 30000)}
        dropped:
          type: boolean
          description: >
            true when the trace was let go to bound the server's memory (the finished
            executions' traces share 64 MiB; the oldest go first): total is then 0
        offset: {type: integer, minimum: 0, description: index of the page's first sample}
        time:
          type: array
          description: the page's samples (sim time, s); desired and actual are its rows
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
        group: {type: string, enum: [arm, base], description: 'when given, the plan must be of this group (422 wrong_group)'}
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
            position_tolerance:
              type: number
              minimum: 0
              maximum: 0.5
              description: >
                m. The execution succeeds only if the base stops this close to the goal, else it
                fails saying how far it stopped. Default 0.01 for smooth (its final correction aims
                inside it), 0.05 for waypoint (the thesis's executor stops within 3 cm of the
                path's last state, and the thesis measured 4.7 cm).
            yaw_tolerance:
              type: number
              minimum: 0
              maximum: 0.5
              description: rad, likewise. Default 0.005 for smooth, 0.01 for waypoint.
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
        timeout:
          type: number
          exclusiveMinimum: true
          minimum: 0
          maximum: 10
          default: 2.0
          description: >-
            s, a guard only: the answer is decided by an attempt budget (the same seed gives the
            same answer whatever the load); past the guard the request answers with what it has.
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
        size: {type: array, items: {type: number}, minItems: 3, maxItems: 3, description: 'box: full extents x, y, z (m), not half-sizes'}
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
        size: {type: array, items: {type: number}, minItems: 3, maxItems: 3, description: 'box: full extents x, y, z (m), not half-sizes'}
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
