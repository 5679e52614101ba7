# A small sweep (docs/SWEEPS.md): thesis table 4.2's arm query (the gripper from one side of
# the can to the other, keeping its orientation at both ends) in two scenes, three planners,
# four seeds: 2 x 3 x 4 = 24 runs, each plan executed in the simulation. A few minutes here.
#
#   scripts/sweep run sweeps/example.yaml --local 2 --out /tmp/example
#   scripts/sweep submit sweeps/example.yaml --out $SCRATCH/example     (on a Slurm cluster)
name: example
description: table 4.2's query around the can, with and without the table and can
scenes: [table_can, empty]
problems:
  - name: around_can
    group: arm
    # Reached before planning: inverse kinematics of this gripper pose (base frame), the arm
    # moved there and settled with the simulation stepped while paused (same start every run).
    start:
      pose: {position: [0.45406, -0.18, 0.4447], orientation: [-0.5, -0.5, 0.5, -0.5]}
    goal:
      pose: {position: [0.45406, 0.18, 0.4447], orientation: [-0.5, -0.5, 0.5, -0.5]}
    request:
      collision: {sources: objects}   # the server runs with --no-octomap
    execute: true                     # each plan found is executed; its goal error recorded
planners: [RRTConnect, RRT, KPIECE1]
seeds: {first: 1, count: 4}
timeout: 5            # s, the planner's limit per run
slurm:
  runs_per_task: 6    # 4 array tasks
  cpus_per_task: 1    # the simulation is paused while planning: one core is enough
