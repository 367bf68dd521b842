name: ch8-wayfinding-navigation
about: >-
  The whole animat (thesis ch. 1 and 8; docs/whole-animat.md): learned local
  navigation (ch. 6) under three way-finders — landmark frames (ch. 8), a
  topological map (ch. 7) and path integration (ch. 1) — joined by a
  way-finding arbiter. Local navigation trains on one layout; the way-finders
  explore another, unseen one and stand once on the goal place; then, learning
  off, each test starts on the goal, drives a 30 s excursion and must find the
  way home. A sweep over the strategy (the arbiter, each way-finder alone, an
  oracle given the true goal bearing, the chapter-6 controller alone, a random
  wander), with 5 % noise on landmark distances and on odometry
  distance and a heading drift of 0.03 rad/m.
seed: 1994
runs: 10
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
      trials: 40
      commands: {drive: local.command}
      skip: [eyes, odo, frames, routes, home, choose, oracle, taxis_frames, taxis_routes, taxis_homing,
             taxis_arbiter, taxis_oracle, by_frames, by_routes, by_homing, by_arbiter, by_oracle, by_wander,
             clock, score, wand]
    - name: explore
      trials: 4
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
      trials: 10
      max_steps: 1000
      learn: false
      streams: trial                    # every strategy starts each trial alike (same excursion)
      world: {layout: {random: {count: 6, size: [0.2, 0.5], clearance: 0.45},
                       landmarks: {count: 16, clearance: 0.3, spacing: 1.5}, seed: 1, per: run},
              goals: [{at: [2.0, 2.0], radius: 0.3, ends: true}],
              start: {region: [[1.99, 1.99], [2.01, 2.01]], clearance: 0.0}}
sweep:
  agent.commands.drive: [by_arbiter.command, by_frames.command, by_routes.command, by_homing.command,
                         by_oracle.command, local.command, by_wander.command]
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
  # measured on seed 1994 (10 runs × 10 tests, every test a real one): success / path ratio / collisions per m
  # arbiter 1.00 / 1.148 / 0.206; frames 1.00 / 1.215 / 0.202; routes 0.34 / 2.50 / 0.331; homing 0.01 / —
  # / 0.463; oracle 1.00 / 1.143 / 0.194; ch. 6 controller alone 0.15 / 2.11 / 0.401; wander 0.09 / 2.83 / 0.595.
  # Arbiter − frames path ratio, paired by test: −0.067, 95 % interval [−0.126, −0.008] (n = 100).
  # Seed 7: arbiter 0.969 / 1.162 / 0.262; frames 1.00 / 1.284 / 0.223; routes 0.29; homing 0.04; oracle
  # 1.00 / 1.211; ch. 6 alone 0.10 (0.378 /m); wander 0.05. Seed 11: arbiter 0.98 / 1.173 / 0.182; frames
  # 1.00 / 1.252; routes 0.23; homing 0.05; oracle 1.00 / 1.186; ch. 6 alone 0.14 (0.467 /m); wander 0.02.
  # Every claim below holds on all three seed sets.
  - {metric: success, rule: "mean >= 0.9", where: {agent.commands.drive: by_arbiter.command},
     thesis: "the arbiter over three partial models reaches ≥ 90 % of unseen goals (the issue's goal)"}
  - {metric: path_ratio, rule: "mean <= 1.5", where: {agent.commands.drive: by_arbiter.command},
     thesis: "on a path at most 1.5 × the shortest collision-free one (the issue's goal)"}
  - {metric: collisions_per_m, rule: "ratio <= 1", where: {agent.commands.drive: by_arbiter.command},
     versus: {agent.commands.drive: local.command},
     thesis: "no more collisions per metre than the ch. 6 learned controller alone"}
  - {metric: path_ratio, rule: "ratio <= 1", where: {agent.commands.drive: by_arbiter.command},
     versus: {agent.commands.drive: by_frames.command},
     thesis: "a shorter way home than landmark frames alone, its best single model (heterarchy, ch. 8)"}
  - {metric: success, rule: "ratio >= 2", where: {agent.commands.drive: by_arbiter.command},
     versus: {agent.commands.drive: by_routes.command},
     thesis: "more than twice the topological map's successes (ch. 7: routes without a metric layout)"}
  - {metric: success, rule: "mean <= 0.25", where: {agent.commands.drive: by_homing.command},
     thesis: "path integration alone fails with 0.03 rad/m of drift (ch. 1: it needs a compass)"}
  - {metric: success, rule: "mean >= 0.9", where: {agent.commands.drive: by_oracle.command},
     thesis: "the ceiling: the true goal bearing over the same local navigation"}
  - {metric: success, rule: "mean <= 0.25", where: {agent.commands.drive: by_wander.command},
     thesis: "the floor: a random wander rarely finds the goal"}
record:
  - {port: world.pose, every: tick, runs: [0], phase: test}
  - {port: choose.winner, every: tick, runs: [0], phase: test}
  - {port: choose.goal, every: tick, runs: [0], phase: test}
  - {port: by_arbiter.winner, every: tick, runs: [0], phase: test}
figures:
  - {kind: trajectories, points: world.pose, colour: choose.winner, labels: [none, frames, routes, homing],
     colour_when: {by_arbiter.winner: 3},
     landmarks: true, phase: test, at: [0, 1, 2, 3], where: {agent.commands.drive: by_arbiter.command},
     file: arbiter-trajectories.png,
     title: "Run 0, tests 1–4: the way home coloured by the model the arbiter follows"}
  - {kind: sweep, metric: success, x: agent.commands.drive, file: success.png,
     title: "Share of homing tests that reach the goal, by strategy"}
  - {kind: sweep, metric: path_ratio, x: agent.commands.drive,
     file: path-ratio.png, title: "Path ratio (successful tests), by strategy"}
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
