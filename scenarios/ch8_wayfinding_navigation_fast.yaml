name: ch8-wayfinding-navigation-fast
about: >-
  The whole animat (thesis ch. 1 and 8), small enough for the test suite:
  local navigation learned by the ch. 6 actor/critic, then three way-finding
  schemata, each on its own cue and at its best — landmark frames (ch. 8),
  routes between places recognised by their landmarks, steered by the next
  place's view with a snapshot approach (ch. 7; Cartwright & Collett 1983),
  and path integration with a compass and a systematic search (ch. 7;
  Wehner & Srinivasan 1981) — and the arbiter over them. Two kinds of test
  on an unseen layout: homing tests (an excursion from the goal, then home)
  and way-finding tests (carried to an arbitrary start, odometry unaware).
  2 runs × 4 + 4 tests; ch8_wayfinding_navigation.yaml is the full version.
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
    clock: {type: timer, ticks: 300}
    taxis_frames: {type: goal_taxis, inputs: {goal: frames.goal, located: frames.located, depth: nav.depth}}
    taxis_routes: {type: goal_taxis, inputs: {goal: routes.goal, located: routes.located, depth: nav.depth}}
    taxis_homing: {type: goal_taxis, inputs: {goal: home.goal, located: home.located, depth: nav.depth}}
    taxis_arbiter: {type: goal_taxis, inputs: {goal: choose.goal, located: choose.located, depth: nav.depth}}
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
             taxis_arbiter, by_frames, by_routes, by_homing, by_arbiter, clock, score, wand]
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
sweep:                            # the four strategies (a cell's numbers do not depend on the other cells)
  agent.commands.drive: [by_arbiter.command, by_frames.command, by_routes.command, by_homing.command]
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
  # Design seed: 1994 (2 runs × 4 + 4 tests). Checked on seeds not used for design, 5 runs × 4 + 4 tests each
  # (a strategy's success / mean path ratio where it arrived; homing tests | way-finding tests):
  #   seed 1994: arbiter 1.0 / 1.050 | 0.875 / 2.36; frames 1.0 / 1.249 | 1.0 / 1.63; routes 1.0 / 1.122 |
  #              1.0 / 4.06; homing 1.0 / 1.097 | 0.0
  #   seed 7:    arbiter 1.0 / 1.109 | 0.90 / 2.70; frames 1.0 / 1.258 | 1.0 / 1.370; routes 1.0 / 1.246 |
  #              1.0 / 1.645; homing 0.78 / 1.181 (failures scored 4: 1.82) | 0.0
  #   seed 11:   arbiter 1.0 / 1.079 | 0.95 / 2.735; frames 1.0 / 1.139 | 1.0 / 1.229; routes 1.0 / 1.135 |
  #              1.0 / 2.915; homing 0.75 / 1.132 | 0.05
  #   seed 2024: arbiter 1.0 / 1.124 | 0.95 / 2.566; frames 1.0 / 1.279 | 1.0 / 1.192; routes 1.0 / 1.224 |
  #              1.0 / 2.22; homing 0.88 / 1.159 (failures scored 4: 1.70) | 0.0
  # Every claim below holds on the design seed and on all three seed sets (7, 11, 2024).
  # Each schema finds the goal where its cue works; path integration fails after passive transport by its
  # nature (its vector is the last trial's), not by set-up. The arbiter brings the robot home in every homing
  # test but on way-finding tests follows homing's stale vector for a while (0.875–0.95, ratio 2.4–2.7): a
  # confidence that cannot know the vector is wrong (the heterarchy's open problem, issue 27; no claim here).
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
record:
  - {port: world.pose, every: tick, runs: [0], phase: home}
  - {port: choose.winner, every: tick, runs: [0], phase: home}
  - {port: choose.goal, every: tick, runs: [0], phase: home}
  - {port: by_arbiter.winner, every: tick, runs: [0], phase: home}
figures:
  - {kind: trajectories, points: world.pose, colour: choose.winner, labels: [none, frames, routes, homing],
     colour_when: {by_arbiter.winner: 3},
     landmarks: true, phase: home, at: [0, 1], where: {agent.commands.drive: by_arbiter.command},
     file: arbiter-trajectories.png, title: "Run 0, homing tests 1–2: the way home coloured by the model followed"}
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
