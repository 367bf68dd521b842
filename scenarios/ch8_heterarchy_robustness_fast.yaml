name: ch8-heterarchy-robustness-fast
about: >-
  The heterarchy's claim (thesis ch. 8), measured over degraded cues: the
  agent of ch8_wayfinding_navigation_fast.yaml (three way-finding schemata on
  different cues, each at its best) under two arbiters — the most confident
  schema (max) and cross-schema consensus — against each schema alone, the
  frames checking the view's consistency (a moved landmark is dropped), in four
  test conditions after the same learning: homing tests as learned; way-finding
  tests after passive transport (odometry unaware); homing tests with 4 of the
  16 landmarks moved 2 m; homing tests with 20 % landmark-distance noise.
seed: 1994
runs: 5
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
      suspect: 3                         # self-consistency: a landmark the view's own β-units contradict is dropped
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
    clock: {type: timer, ticks: 300}
    taxis_frames: {type: goal_taxis, inputs: {goal: frames.goal, located: frames.located, depth: nav.depth}}
    taxis_routes: {type: goal_taxis, inputs: {goal: routes.goal, located: routes.located, depth: nav.depth}}
    taxis_homing: {type: goal_taxis, inputs: {goal: home.goal, located: home.located, depth: nav.depth}}
    consensus:
      type: wayfinding_arbiter
      rule: consensus
      inputs: {goal_1: frames.goal, located_1: frames.located, confidence_1: frames.confidence,
               goal_2: routes.goal, located_2: routes.located, confidence_2: routes.confidence,
               goal_3: home.goal, located_3: home.located, confidence_3: home.confidence}
    taxis_arbiter: {type: goal_taxis, inputs: {goal: choose.goal, located: choose.located, depth: nav.depth}}
    taxis_consensus: {type: goal_taxis, inputs: {goal: consensus.goal, located: consensus.located, depth: nav.depth}}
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
    by_consensus:
      type: priority
      inputs: {cmd_1: reflex.command, active_1: reflex.active, cmd_2: nav.command, active_2: clock.before,
               cmd_3: taxis_consensus.command, active_3: taxis_consensus.active, cmd_4: nav.command}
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
      skip: [eyes, compass, odo, frames, routes, home, choose, taxis_frames, taxis_routes, taxis_homing,
             taxis_arbiter, by_frames, by_routes, by_homing, by_arbiter, clock, score, wand, consensus,
             taxis_consensus, by_consensus]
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
    - name: home                        # homing tests: an excursion from the goal (the clock's 300 ticks), then home
      trials: 4
      max_steps: 1000
      learn: false
      streams: trial                    # every strategy starts each trial alike (same excursion)
      world: {layout: {random: {count: 6, size: [0.2, 0.5], clearance: 0.45},
                       landmarks: {count: 16, clearance: 0.3, spacing: 1.5}, seed: 1, per: run},
              goals: [{at: [2.0, 2.0], radius: 0.3, ends: true}],
              start: {region: [[1.99, 1.99], [2.01, 2.01]], clearance: 0.0}}
    - name: wayfind                     # way-finding tests: carried to an arbitrary start, then to the goal
      trials: 4
      max_steps: 1000
      learn: false
      streams: trial
      modules: {odo: {carried: true}, clock: {ticks: 0}}   # passive transport: odometry feels nothing
      world: {layout: {random: {count: 6, size: [0.2, 0.5], clearance: 0.45},
                       landmarks: {count: 16, clearance: 0.3, spacing: 1.5}, seed: 1, per: run},
              goals: [{at: [2.0, 2.0], radius: 0.3, ends: true}],
              start: {clearance: 0.1}}
    - name: moved                       # homing tests with 4 of the 16 landmarks 2 m from where they were learned
      trials: 4
      max_steps: 1000
      learn: false
      streams: trial
      world: {layout: {random: {count: 6, size: [0.2, 0.5], clearance: 0.45},
                       landmarks: {count: 16, clearance: 0.3, spacing: 1.5}, seed: 1, per: run},
              landmark_changes: [{random: 4, move: 2.0}],
              goals: [{at: [2.0, 2.0], radius: 0.3, ends: true}],
              start: {region: [[1.99, 1.99], [2.01, 2.01]], clearance: 0.0}}
    - name: noisy                       # homing tests with 20 % noise on landmark distances (4 × the learning's)
      trials: 4
      max_steps: 1000
      learn: false
      streams: trial
      modules: {eyes: {noise_distance: 0.2}}
      world: {layout: {random: {count: 6, size: [0.2, 0.5], clearance: 0.45},
                       landmarks: {count: 16, clearance: 0.3, spacing: 1.5}, seed: 1, per: run},
              goals: [{at: [2.0, 2.0], radius: 0.3, ends: true}],
              start: {region: [[1.99, 1.99], [2.01, 2.01]], clearance: 0.0}}
sweep:
  agent.commands.drive: [by_arbiter.command, by_consensus.command, by_frames.command, by_routes.command,
                         by_homing.command]
metrics:
  - {name: home_success, port: score.success, summary: nanmean, phase: home}
  - {name: home_ratio_all, port: score.ratio_all, summary: nanmean, phase: home}
  - {name: way_success, port: score.success, summary: nanmean, phase: wayfind}
  - {name: way_ratio_all, port: score.ratio_all, summary: nanmean, phase: wayfind}
  - {name: moved_success, port: score.success, summary: nanmean, phase: moved}
  - {name: moved_ratio_all, port: score.ratio_all, summary: nanmean, phase: moved}
  - {name: noisy_success, port: score.success, summary: nanmean, phase: noisy}
  - {name: noisy_ratio_all, port: score.ratio_all, summary: nanmean, phase: noisy}
  - {name: shortest, port: score.shortest, summary: nanmean, phase: home}
expect:
  # Design seed: 1994 (5 runs × 4 tests per condition); checked on seeds 7, 11, 2024 (not used for design).
  # Success by condition (homing tests as learned | way-finding after transport | 4 of 16 landmarks moved
  # 2 m | 20 % landmark noise), arbiter max / consensus / frames / routes / homing:
  #   seed 1994: home 1.00/1.00/1.00/0.95/0.90  way 0.95/0.95/1.00/0.95/0.05  moved 0.95/1.00/1.00/0.70/0.80
  #              noisy 1.00/1.00/1.00/0.85/0.85
  #   seed 7:    home 1.00/1.00/1.00/1.00/0.78  way 0.90/0.95/1.00/1.00/0.00  moved 0.85/0.95/1.00/0.55/0.70
  #              noisy 1.00/1.00/1.00/1.00/0.80
  #   seed 11:   home 1.00/1.00/1.00/1.00/0.75  way 0.95/1.00/1.00/1.00/0.05  moved 1.00/1.00/1.00/1.00/0.80
  #              noisy 1.00/1.00/1.00/1.00/0.80
  #   seed 2024: home 1.00/1.00/1.00/1.00/0.89  way 0.95/0.95/1.00/1.00/0.00  moved 0.75/0.75/0.85/0.30/0.95
  #              noisy 0.95/0.95/0.95/0.90/0.95
  # The frames' self-consistency check (suspect: 3, chosen before any run) against the same tests without
  # it (suspect: 0), pooled over the three unseen seed sets (60 tests), paired by test, when landmarks
  # move: frames 0.70 → 0.95, +0.250 [+0.135, +0.365]; arbiter max 0.68 → 0.87, +0.183 [+0.060, +0.307];
  # consensus 0.80 → 0.90, +0.100 [+0.007, +0.193]; every other condition unchanged, test for test (no
  # false alarm changed an outcome, even at 20 % noise). Arbiter − the best single schema, pooled: moved
  # max −0.083 [−0.157, −0.010], consensus −0.050 [−0.108, +0.008] (best: frames 0.95); way-finding max
  # −0.067 [−0.133, −0.000], consensus −0.033 [−0.081, +0.014]; home and noisy 0. No condition where the
  # heterarchy beats its best part. The bound on frames when landmarks move (0.8) was set after the checks,
  # below every seed set's value; the others are what the design seed showed and the three others kept.
  # All seven rules then checked on seeds 707, 808, 909, never run before: every one holds (moved: frames
  # 0.90/0.80/0.95, homing 0.88/0.95/0.90; pooled, consensus 0.966 − homing 0.914 = +0.052 [−0.026, +0.130]).
  - {metric: home_success, rule: "mean >= 0.95", where: {agent.commands.drive: by_arbiter.command},
     thesis: "with every cue as learned the arbiter brings the robot home"}
  - {metric: home_success, rule: "mean >= 0.95", where: {agent.commands.drive: by_consensus.command},
     thesis: "and so does consensus"}
  - {metric: noisy_success, rule: "mean >= 0.9", where: {agent.commands.drive: by_arbiter.command},
     thesis: "with 4 × the landmark noise the arbiter still gets home (frames and homing degrade)"}
  - {metric: moved_success, rule: "mean >= 0.6", where: {agent.commands.drive: by_homing.command},
     thesis: "moving landmarks leaves path integration with a compass unaffected (its cue is not a landmark)"}
  - {metric: moved_success, rule: "mean >= 0.8", where: {agent.commands.drive: by_frames.command},
     thesis: "landmark frames that check the view's consistency still find the goal when landmarks move"}
  - {metric: moved_success, rule: "ratio >= 1", where: {agent.commands.drive: by_consensus.command},
     versus: {agent.commands.drive: by_arbiter.command},
     thesis: "cross-schema consensus loses no more than the most-confident rule when landmarks move"}
  - {metric: way_success, rule: "mean >= 0.9", where: {agent.commands.drive: by_consensus.command},
     thesis: "after passive transport consensus outvotes the stale home vector (ours)"}
figures:
  - {kind: sweep, metric: moved_success, x: agent.commands.drive, file: moved-success.png,
     title: "Homing tests with 4 of 16 landmarks moved 2 m: success by strategy"}
  - {kind: sweep, metric: way_success, x: agent.commands.drive, file: way-success.png,
     title: "Way-finding tests after passive transport: success by strategy"}
quick:                            # a smoke run, too short for any claim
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
  schedule.phases.5.trials: 1
  schedule.phases.5.max_steps: 150
  schedule.phases.6.trials: 1
  schedule.phases.6.max_steps: 150
