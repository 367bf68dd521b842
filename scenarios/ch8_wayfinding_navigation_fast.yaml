name: ch8-wayfinding-navigation-fast
about: >-
  The whole animat (thesis ch. 1 and 8), small enough for the test suite: the
  same world, agent and protocol as ch8_wayfinding_navigation.yaml on 2 runs,
  with a shorter training of local navigation and 4 homing tests per run.
seed: 1994
runs: 2
world:
  type: arena
  size: [10.0, 10.0]
  robot: {shape: circle, radius: 0.15, mass: 1.0}
  layout:
    random: {count: 6, size: [0.2, 0.5], clearance: 0.45}
    landmarks: {count: 16, clearance: 0.3, spacing: 1.5}
    seed: 0
    per: run
  goals: [{at: [2.0, 2.0], radius: 0.3, ends: false}]
  start: {clearance: 0.1}
  drive: {kind: unicycle, max_speed: 0.5, max_turn: 2.0}
  dt: 0.1
  substeps: 2
  on_collision: stop
  rewards: {collision: -1.0, turn: -0.02, goal: 0.0}
agent:
  modules:
    nav: {use: local_navigation}
    bump: {type: bumper}
    reflex: {type: escape, inputs: {bump: bump.bump, side: bump.side}, cruise: 0.4}
    eyes: {type: landmark_sensor, range: 6.0, slots: 16, noise_distance: 0.05}
    odo: {type: odometry, drift: 0.03, noise_distance: 0.05}
    frames:
      type: landmark_frames
      inputs: {ids: eyes.ids, xy: eyes.xy, place: world.place}
      error_scale: 0.15                  # ours: one reading's sd, 5 % of a typical 3 m: confidence in metres
    routes:
      type: topological_map
      inputs: {ids: eyes.ids, pose: odo.pose, place: world.place}
    home:
      type: homing
      inputs: {pose: odo.pose, travelled: world.trial_distance, place: world.place}
      remember: 0
      error_per_m: 0.2                   # ours: about what 5 % noise and 0.03 rad/m drift give over 10–15 m
    choose:
      type: wayfinding_arbiter
      inputs: {goal_1: frames.goal, located_1: frames.located, confidence_1: frames.confidence,
               goal_2: routes.goal, located_2: routes.located, confidence_2: routes.confidence,
               goal_3: home.goal, located_3: home.located, confidence_3: home.confidence}
    oracle: {type: goal_sensor}
    clock: {type: timer, ticks: 300}
    taxis_frames: {type: goal_taxis, inputs: {goal: frames.goal, located: frames.located, depth: nav.depth}}
    taxis_routes: {type: goal_taxis, inputs: {goal: routes.goal, located: routes.located, depth: nav.depth}}
    taxis_homing: {type: goal_taxis, inputs: {goal: home.goal, located: home.located, depth: nav.depth}}
    taxis_arbiter: {type: goal_taxis, inputs: {goal: choose.goal, located: choose.located, depth: nav.depth}}
    taxis_oracle: {type: goal_taxis, inputs: {goal: oracle.vector, depth: nav.depth}}
    wand: {type: wander, cruise: 0.4, max_turn: 2.0, hold: 5}
    local:
      type: priority
      inputs: {cmd_1: reflex.command, active_1: reflex.active, cmd_2: nav.command}
    by_frames:
      type: priority
      inputs: {cmd_1: reflex.command, active_1: reflex.active, cmd_2: nav.command, active_2: clock.before,
               cmd_3: taxis_frames.command, active_3: taxis_frames.active, cmd_4: nav.command}
    by_routes:
      type: priority
      inputs: {cmd_1: reflex.command, active_1: reflex.active, cmd_2: nav.command, active_2: clock.before,
               cmd_3: taxis_routes.command, active_3: taxis_routes.active, cmd_4: nav.command}
    by_homing:
      type: priority
      inputs: {cmd_1: reflex.command, active_1: reflex.active, cmd_2: nav.command, active_2: clock.before,
               cmd_3: taxis_homing.command, active_3: taxis_homing.active, cmd_4: nav.command}
    by_arbiter:
      type: priority
      inputs: {cmd_1: reflex.command, active_1: reflex.active, cmd_2: nav.command, active_2: clock.before,
               cmd_3: taxis_arbiter.command, active_3: taxis_arbiter.active, cmd_4: nav.command}
    by_oracle:
      type: priority
      inputs: {cmd_1: reflex.command, active_1: reflex.active, cmd_2: nav.command, active_2: clock.before,
               cmd_3: taxis_oracle.command, active_3: taxis_oracle.active, cmd_4: nav.command}
    by_wander:
      type: priority
      inputs: {cmd_1: reflex.command, active_1: reflex.active, cmd_2: nav.command, active_2: clock.before,
               cmd_3: wand.command}
    score:
      type: path_oracle
      inputs: {travelled: world.trial_distance, start: clock.after, reached: world.goal,
               collisions: world.trial_collisions}
  commands: {drive: by_arbiter.command}
schedule:
  max_steps: 300
  phases:
    - name: nav
      trials: 30
      commands: {drive: local.command}
      skip: [eyes, odo, frames, routes, home, choose, oracle, taxis_frames, taxis_routes, taxis_homing,
             taxis_arbiter, taxis_oracle, by_frames, by_routes, by_homing, by_arbiter, by_oracle, by_wander,
             clock, score, wand]
    - name: explore
      trials: 3
      max_steps: 600
      frozen: [nav_critic, nav_actor]
      commands: {drive: local.command}
      world: {layout: {random: {count: 6, size: [0.2, 0.5], clearance: 0.45},
                       landmarks: {count: 16, clearance: 0.3, spacing: 1.5}, seed: 1, per: run}}
    - name: goal
      trials: 1
      max_steps: 5
      frozen: [nav_critic, nav_actor]
      commands: {drive: wand.command}
      world: {layout: {random: {count: 6, size: [0.2, 0.5], clearance: 0.45},
                       landmarks: {count: 16, clearance: 0.3, spacing: 1.5}, seed: 1, per: run},
              start: {pose: [2.0, 2.0, 0.0], clearance: 0.0}}
    - name: test
      trials: 4
      max_steps: 1000
      learn: false
      streams: trial                    # every strategy starts each trial alike (same excursion)
      world: {layout: {random: {count: 6, size: [0.2, 0.5], clearance: 0.45},
                       landmarks: {count: 16, clearance: 0.3, spacing: 1.5}, seed: 1, per: run},
              goals: [{at: [2.0, 2.0], radius: 0.3, ends: true}],
              start: {region: [[1.99, 1.99], [2.01, 2.01]], clearance: 0.0}}
sweep:                            # the three strategies the claims compare (the full file has all seven; a
  agent.commands.drive: [by_arbiter.command, by_frames.command, local.command]   # cell's numbers do not depend
                                  # on the other cells: each is its own job on its own streams)
metrics:
  - {name: success, port: score.success, summary: nanmean, phase: test}
  - {name: path_ratio, port: score.ratio, summary: nanmean, phase: test}
  - {name: collisions_per_m, port: score.collisions_per_m, summary: nanmean, phase: test}
  - {name: time_to_goal, port: score.time, summary: nanmean, phase: test}
  - {name: shortest, port: score.shortest, summary: nanmean, phase: test}
  - {name: nav_cpm, port: world.collisions_per_m, summary: mean, phase: nav, last: 10}
  - {name: frames_units, port: frames.units, summary: last, phase: test}
  - {name: places, port: routes.places, summary: last, phase: test}
expect:
  # measured (2 runs × 4 tests, 5 % landmark noise, odometry 5 % + 0.03 rad/m): seed 1994 (8 tests):
  # arbiter success 1.0, path ratio 1.056, 0.038 collisions/m; frames 1.0, 1.249; routes 0.375; homing 0;
  # oracle 1.0, 1.048; the ch. 6 controller alone 0 (0.553 /m); wander 0. Seed 7 (6 tests): arbiter 1.0,
  # 1.057, 0.073 /m; frames 1.0, 1.240; routes 0.167; homing 0; oracle 1.0, 1.056; local 0 (0.448 /m).
  # Seed 11 (8 tests): arbiter 1.0, 1.111, 0.098 /m; frames 1.0, 1.165; routes 0.25; homing 0; local 0.425 /m.
  # (routes, homing, the oracle and the wander were measured with all seven cells; their claims are the full
  # file's, a slow test: this file keeps the three cells the claims below compare.)
  - {metric: success, rule: "mean >= 0.75", where: {agent.commands.drive: by_arbiter.command},
     thesis: "the arbiter over three partial models brings the robot home (the issue's goal: 90 %)"}
  - {metric: path_ratio, rule: "mean <= 1.5", where: {agent.commands.drive: by_arbiter.command},
     thesis: "on a path at most 1.5 × the shortest collision-free one"}
  - {metric: path_ratio, rule: "ratio <= 1", where: {agent.commands.drive: by_arbiter.command},
     versus: {agent.commands.drive: by_frames.command},
     thesis: "no longer than landmark frames alone, its best single model (heterarchy, ch. 8)"}
  - {metric: collisions_per_m, rule: "ratio <= 0.5", where: {agent.commands.drive: by_arbiter.command},
     versus: {agent.commands.drive: local.command},
     thesis: "no more collisions per metre than the ch. 6 learned controller alone"}
record:
  - {port: world.pose, every: tick, runs: [0], phase: test}
  - {port: choose.winner, every: tick, runs: [0], phase: test}
  - {port: choose.goal, every: tick, runs: [0], phase: test}
  - {port: by_arbiter.winner, every: tick, runs: [0], phase: test}
figures:
  - {kind: trajectories, points: world.pose, colour: choose.winner, labels: [none, frames, routes, homing],
     colour_when: {by_arbiter.winner: 3},
     landmarks: true, phase: test, at: [0, 1], where: {agent.commands.drive: by_arbiter.command},
     file: arbiter-trajectories.png, title: "Run 0, tests 1–2: the way home coloured by the model followed"}
quick:                            # a smoke run, too short for any claim (the _fast file is the suite's short version)
  runs: 2
  expect: []
  figures: []
  schedule.phases.0.trials: 3
  schedule.phases.0.max_steps: 100
  schedule.phases.1.trials: 1
  schedule.phases.1.max_steps: 200
  schedule.phases.3.trials: 2
  schedule.phases.3.max_steps: 400
  agent.modules.clock.ticks: 100
