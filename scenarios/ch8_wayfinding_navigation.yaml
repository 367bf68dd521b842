name: ch8-wayfinding-navigation
about: >-
  The whole animat (thesis ch. 1 and 8; docs/whole-animat.md): local
  navigation learned by the ch. 6 actor/critic on one layout, then three
  way-finding schemata, each on its own cue and at its best — landmark frames
  (ch. 8), routes between places recognised by their landmarks, steered by the
  next place's view with a snapshot approach (ch. 7; Cartwright & Collett
  1983), and path integration with a compass and a systematic search (ch. 7;
  Wehner & Srinivasan 1981) — explore another, unseen layout and stand once
  on the goal. Then, learning off, 10 homing tests (an excursion from the
  goal, then home) and 10 way-finding tests (carried to an arbitrary start,
  odometry unaware) per run. A sweep over the strategy: the arbiter, each
  schema alone, an oracle given the true goal bearing, the ch. 6 controller
  alone, a random wander. 5 % noise on landmark distances and on odometry
  distance, a heading drift of 0.03 rad/m, compass noise 0.05 rad.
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
    compass: {type: compass, noise: 0.05}        # path integration's natural sense (thesis ch. 7; Wehner 1981)
    odo: {type: odometry, inputs: {heading: compass.heading}, drift: 0.03, noise_distance: 0.05}
    frames:
      type: landmark_frames
      inputs: {ids: eyes.ids, xy: eyes.xy, place: world.place}
      error_scale: 0.15                  # ours: one reading's sd, 5 % of a typical 3 m: confidence in metres
    routes:
      type: topological_map
      inputs: {ids: eyes.ids, xy: eyes.xy, pose: odo.pose, place: world.place}
      steer: view                        # to the next place's view, not along drifting odometry
      approach: snapshot                 # the last metre by the goal's view (Cartwright & Collett 1983)
    home:
      type: homing
      inputs: {pose: odo.pose, travelled: odo.travelled, place: world.place}
      remember: 0
      error_per_m: 0.05                  # ours: about what 5 % distance noise gives with a compass
      search: 0.4                        # a systematic search once the vector is spent (Wehner & Srinivasan 1981)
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
      skip: [eyes, compass, odo, frames, routes, home, choose, taxis_frames, taxis_routes, taxis_homing,
             taxis_arbiter, by_frames, by_routes, by_homing, by_arbiter, clock, score, wand, oracle,
             taxis_oracle, by_oracle, by_wander]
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
    - name: home                        # homing tests: an excursion from the goal (the clock's 300 ticks), then home
      trials: 10
      max_steps: 1000
      learn: false
      streams: trial                    # every strategy starts each trial alike (same excursion)
      world: {layout: {random: {count: 6, size: [0.2, 0.5], clearance: 0.45},
                       landmarks: {count: 16, clearance: 0.3, spacing: 1.5}, seed: 1, per: run},
              goals: [{at: [2.0, 2.0], radius: 0.3, ends: true}],
              start: {region: [[1.99, 1.99], [2.01, 2.01]], clearance: 0.0}}
    - name: wayfind                     # way-finding tests: carried to an arbitrary start, then to the goal
      trials: 10
      max_steps: 1000
      learn: false
      streams: trial
      modules: {odo: {carried: true}, clock: {ticks: 0}}   # passive transport: odometry feels nothing
      world: {layout: {random: {count: 6, size: [0.2, 0.5], clearance: 0.45},
                       landmarks: {count: 16, clearance: 0.3, spacing: 1.5}, seed: 1, per: run},
              goals: [{at: [2.0, 2.0], radius: 0.3, ends: true}],
              start: {clearance: 0.1}}
sweep:
  agent.commands.drive: [by_arbiter.command, by_frames.command, by_routes.command, by_homing.command,
                         by_oracle.command, local.command, by_wander.command]
metrics:
  - {name: home_success, port: score.success, summary: nanmean, phase: home}
  - {name: home_ratio, port: score.ratio, summary: nanmean, phase: home}
  - {name: home_ratio_all, port: score.ratio_all, summary: nanmean, phase: home}
  - {name: home_cpm, port: score.collisions_per_m, summary: nanmean, phase: home}
  - {name: way_success, port: score.success, summary: nanmean, phase: wayfind}
  - {name: way_ratio, port: score.ratio, summary: nanmean, phase: wayfind}
  - {name: way_ratio_all, port: score.ratio_all, summary: nanmean, phase: wayfind}
  - {name: shortest, port: score.shortest, summary: nanmean, phase: wayfind}
  - {name: nav_cpm, port: world.collisions_per_m, summary: mean, phase: nav, last: 10}
  - {name: frames_units, port: frames.units, summary: last, phase: home}
  - {name: places, port: routes.places, summary: last, phase: home}
expect:
  # Design seed: 1994 (10 runs × 10 + 10 tests). Checked on seeds 7, 11, 2024 (not used for design), with
  # the same runs and tests. Success / mean path ratio where the robot arrived, homing tests | way-finding
  # tests (after passive transport):
  #   seed 1994: arbiter 1.00 / 1.139 | 0.98 / 2.52; frames 1.00 / 1.215 | 0.99 / 1.297; routes 1.00 / 1.261 |
  #              1.00 / 1.975; homing 0.85 / 1.168 | 0.06; oracle 1.00 / 1.143 | 0.99 / 1.210;
  #              ch. 6 alone 0.15 (0.401 collisions/m, arbiter 0.192); wander 0.09
  #   seed 7:    arbiter 1.00 / 1.217 | 0.97 / 2.30; frames 1.00 / 1.284 | 1.00 / 1.239; routes 1.00 / 1.323 |
  #              1.00 / 1.711; homing 0.80 / 1.301 | 0.09; oracle 1.00 / 1.211; ch. 6 alone 0.10 (0.378 /m,
  #              arbiter 0.235); wander 0.05
  #   seed 11:   arbiter 1.00 / 1.181 | 1.00 / 2.79; frames 1.00 / 1.252 | 1.00 / 1.232; routes 1.00 / 1.400 |
  #              1.00 / 1.943; homing 0.81 / 1.235 | 0.10; oracle 1.00 / 1.186; ch. 6 alone 0.14 (0.467 /m,
  #              arbiter 0.187); wander 0.02
  #   seed 2024: arbiter 1.00 / 1.159 | 0.97 / 2.70; frames 1.00 / 1.202 | 0.99 / 1.231; routes 0.93 / 1.335 |
  #              0.91 / 1.888; homing 0.80 / 1.217 | 0.07; oracle 1.00 / 1.161; ch. 6 alone 0.07 (0.406 /m,
  #              arbiter 0.196); wander 0.07
  # Every claim below holds on all four seed sets. About 10 CPU-minutes per seed set (5 min on 2 cores).
  # Arbiter − frames, paired by test, way-finding tests: path ratio with failures scored +1.16 to +1.56
  # (every 95 % interval above 0): after passive transport the arbiter follows homing's stale vector (issue 27).
  - {metric: home_success, rule: "mean >= 0.6", where: {agent.commands.drive: by_frames.command},
     thesis: "landmark frames bring the robot home (ch. 8)"}
  - {metric: home_success, rule: "mean >= 0.6", where: {agent.commands.drive: by_routes.command},
     thesis: "routes between recognised places bring it home (ch. 7)"}
  - {metric: home_success, rule: "mean >= 0.6", where: {agent.commands.drive: by_homing.command},
     thesis: "path integration with a compass brings it home (ch. 7)"}
  - {metric: way_success, rule: "mean >= 0.6", where: {agent.commands.drive: by_frames.command},
     thesis: "landmark frames reach the goal from an arbitrary start (ch. 8)"}
  - {metric: way_success, rule: "mean >= 0.6", where: {agent.commands.drive: by_routes.command},
     thesis: "routes reach it from an arbitrary start (ch. 7)"}
  - {metric: way_success, rule: "mean <= 0.2", where: {agent.commands.drive: by_homing.command},
     thesis: "path integration cannot after passive transport: its vector is the last trial's (ch. 7)"}
  - {metric: home_success, rule: "mean >= 0.95", where: {agent.commands.drive: by_arbiter.command},
     thesis: "the arbiter over the three partial models brings the robot home (ch. 8)"}
  - {metric: home_ratio, rule: "mean <= 1.3", where: {agent.commands.drive: by_arbiter.command},
     thesis: "on a path at most 1.3 × the shortest collision-free one"}
  - {metric: home_cpm, rule: "ratio <= 1", where: {agent.commands.drive: by_arbiter.command},
     versus: {agent.commands.drive: local.command},
     thesis: "no more collisions per metre than the ch. 6 learned controller alone"}
  - {metric: home_success, rule: "mean >= 0.9", where: {agent.commands.drive: by_oracle.command},
     thesis: "the ceiling: the true goal bearing over the same local navigation"}
  - {metric: home_success, rule: "mean <= 0.25", where: {agent.commands.drive: by_wander.command},
     thesis: "the floor: a random wander rarely finds the goal"}
record:
  - {port: world.pose, every: tick, runs: [0], phase: home}
  - {port: choose.winner, every: tick, runs: [0], phase: home}
  - {port: choose.goal, every: tick, runs: [0], phase: home}
  - {port: by_arbiter.winner, every: tick, runs: [0], phase: home}
figures:
  - {kind: trajectories, points: world.pose, colour: choose.winner, labels: [none, frames, routes, homing],
     colour_when: {by_arbiter.winner: 3},
     landmarks: true, phase: home, at: [0, 1, 2, 3], where: {agent.commands.drive: by_arbiter.command},
     file: arbiter-trajectories.png,
     title: "Run 0, homing tests 1–4: the way home coloured by the model the arbiter follows"}
  - {kind: sweep, metric: home_success, x: agent.commands.drive, file: home-success.png,
     title: "Share of homing tests that reach the goal, by strategy"}
  - {kind: sweep, metric: way_success, x: agent.commands.drive, file: way-success.png,
     title: "Share of way-finding tests (arbitrary starts) that reach the goal, by strategy"}
  - {kind: sweep, metric: home_ratio_all, x: agent.commands.drive, file: path-ratio.png,
     title: "Path ratio of every homing test (failures scored 4), by strategy"}
quick:                            # a smoke run, too short for any claim (the _fast file is the suite's short version)
  runs: 2
  expect: []
  figures: []
  schedule.phases.0.trials: 3
  schedule.phases.0.max_steps: 100
  schedule.phases.1.trials: 1
  schedule.phases.1.max_steps: 200
  agent.modules.clock.ticks: 50
  schedule.phases.3.trials: 1
  schedule.phases.3.max_steps: 150
  schedule.phases.4.trials: 1
  schedule.phases.4.max_steps: 150
