# Base planning and execution in thesis experiment 2 (a 0.4 m cylinder at (1, 0)): the goal
# (1.8, 0.55, 90 deg) with OMPL's control planners, each plan driven by both base controllers;
# and the same goal in OMPL's Dubins space with a geometric planner and a parameter grid.
# 3 x 2 x 4 + 3 x 4 = 36 runs, about a minute here (docs/SWEEPS.md).
name: base_cylinder
scenes: [cylinder]
problems:
  - name: exp2_control
    group: base
    goal: {pose2d: {x: 1.8, y: 0.55, theta: 1.5708}}
    timeout: 10
    execute:
      controllers: [smooth, waypoint]   # POST /v1/execute's controller: each is its own cell
  - name: exp2_dubins
    group: base
    goal: {pose2d: {x: 1.8, y: 0.55, theta: 1.5708}}
    request:
      base: {mode: dubins, turning_radius: 0.5}
    planners:
      - RRTConnect
      - {name: RRT, params: {range: [0.5, 2.0]}}   # two cells: RRT[range=0.5], RRT[range=2.0]
    execute: true
planners: [RRT, EST, KPIECE1]   # for the problems that name none
seeds: {first: 1, count: 4}
slurm:
  runs_per_task: 12
  cpus_per_task: 1
