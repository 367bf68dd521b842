name: ch6-local-navigation
about: >-
  Thesis chapter 6 and Prescott & Mayhew (1992, NIPS 4) — adaptive local
  navigation: a simulated robot with a primitive range sensor learns obstacle
  avoidance by reinforcement. Three depth readings are coded by a CMAC; a TD(λ)
  critic and a Williams Gaussian action unit (learned σ) on that code steer the
  robot; a collision is punished. The learner sits on the escape reflex
  (subsumption: the reflex wins while it backs off a bump). It trains on one
  random layout per run, then is tested with learning off on ten layouts it has
  never seen, against the escape reflex alone (straight ahead until a bump) and
  a random-steering controller (over the same reflex) — the sweep's three cells.
  Everything about the robot, the sensor and the rates is ours (docs/literature.md ch. 6
  [ours]); the claim is the shape: collisions per metre fall as it learns, and
  the learned behaviour transfers to unseen layouts at no lower speed.
seed: 1992
runs: 10
world:
  type: arena
  size: [5.0, 5.0]              # ours: a 5 m × 5 m walled arena
  robot: {shape: circle, radius: 0.15, mass: 1.0}   # ours: a 30 cm disc
  layout:                       # ours: 7 boxes and discs, 0.4–1.0 m across, 0.45 m apart
    random: {count: 7, size: [0.2, 0.5], clearance: 0.45}
    seed: 0                     # training: layout stream 0 ...
    per: run                    # ... one layout per run, kept for every training trial
  start: {clearance: 0.1}       # a random free pose each trial
  drive: {kind: unicycle, max_speed: 0.5, max_turn: 2.0}
  dt: 0.1                       # ours: 10 ticks a second
  substeps: 2
  on_collision: stop            # put back, 5 cm back off, stop: the trial goes on
  rewards:
    collision: -1.0             # the punishment of Prescott & Mayhew
    turn: -0.02                 # ours: a small cost per rad/s of turning (smooth paths)
agent:
  modules:
    eyes:                       # ours: three rays at −45°, 0°, +45°, 1.5 m long, no noise
      type: range_finder
      angles: [-45, 0, 45]
      range: 1.5
    bump: {type: bumper}
    code:                       # CMAC over the three depths (thesis eq. 4.1.2): 8 tilings of 4³ tiles
      type: cmac
      inputs: {x: eyes.depth}
      tilings: 8
      tiles: 4
      low: 0.0
      high: 1.0
    critic:
      type: td_critic
      inputs: {features: code.out, reward: world.reward, done: world.done}
      gamma: 0.95               # ours: a horizon of about 2 s (0.8 m at cruise)
      lam: 0.7
      lr: 0.2
    actor:                      # Williams' Gaussian unit: the turn rate (thesis 3.2)
      type: gaussian_actor
      inputs: {features: code.out, error: critic.td_error}
      actions: 1
      lr_mean: 0.5
      lr_sigma: 0.05
      trace: 0.7
      sigma: {init: 0.8, min: 0.05, max: 2.0}
    steer:                      # the turn action in rad/s at a cruise of 0.4 m/s
      type: unicycle
      inputs: {u: actor.action, sigma: actor.sigma}
      cruise: 0.4
      max_speed: 0.5
      max_turn: 2.0
    reflex:                     # escape: 3 ticks backing at 0.2 m/s, turning 1.5 rad/s away
      type: escape
      inputs: {bump: bump.bump, side: bump.side}
      cruise: 0.4
    wand: {type: wander, cruise: 0.4, max_turn: 2.0, hold: 5}
    learned:                    # the learner sits on the reflex
      type: priority
      inputs: {cmd_1: reflex.command, active_1: reflex.active, cmd_2: steer.out}
    random:                     # random steering over the same reflex
      type: priority
      inputs: {cmd_1: reflex.command, active_1: reflex.active, cmd_2: wand.command}
  commands: {drive: learned.command}
schedule:
  max_steps: 300                # a trial is 30 s
  phases:
    - {name: train, trials: 200}
    - name: test                # unseen layouts (stream 1, a fresh one every trial), learning off
      trials: 10
      learn: false
      world: {layout: {random: {count: 7, size: [0.2, 0.5], clearance: 0.45}, seed: 1, per: trial}}
sweep:
  agent.commands.drive: [learned.command, reflex.command, random.command]
metrics:                        # per-trial values of the world's trial totals, averaged over a run's trials
  - {name: collisions_per_m, port: world.collisions_per_m, summary: mean, phase: train}
  - {name: speed, port: world.mean_speed, summary: mean, phase: train}
  - {name: distance, port: world.trial_distance, summary: mean, phase: train}
  - {name: time_between, port: world.time_between, summary: mean, phase: train}
  - {name: return, column: trial_return, phase: train}
  - {name: collision_term, port: world.return_collision, summary: mean, phase: train}
  - {name: turn_term, port: world.return_turn, summary: mean, phase: train}
  - {name: cpm_first, port: world.collisions_per_m, summary: mean, phase: train, first: 20}
  - {name: cpm_last, port: world.collisions_per_m, summary: mean, phase: train, last: 20}
  - {name: test_cpm, port: world.collisions_per_m, summary: mean, phase: test}
  - {name: test_speed, port: world.mean_speed, summary: mean, phase: test}
  - {name: test_distance, port: world.trial_distance, summary: mean, phase: test}
  - {name: test_time_between, port: world.time_between, summary: mean, phase: test}
  - {name: test_return, column: trial_return, phase: test}
record:
  - {port: world.pose, every: tick, runs: [0], trials: [0, 199]}       # train trials 1, 200; test trial 1
  - {port: world.collision, every: tick, runs: [0], trials: [0, 199]}
expect:
  - {metric: cpm_last, rule: "ratio <= 0.25", versus_metric: cpm_first,
     where: {agent.commands.drive: learned.command},
     thesis: "collisions fall as it learns (Prescott & Mayhew 1992): last tenth of training ≤ ¼ of the first"}
  - {metric: test_cpm, rule: "ratio < 1", where: {agent.commands.drive: learned.command},
     versus: {agent.commands.drive: reflex.command},
     thesis: "on unseen layouts, fewer collisions per metre than the escape reflex alone"}
  - {metric: test_cpm, rule: "ratio < 1", where: {agent.commands.drive: learned.command},
     versus: {agent.commands.drive: random.command},
     thesis: "on unseen layouts, fewer collisions per metre than random steering"}
  - {metric: test_speed, rule: "ratio >= 1", where: {agent.commands.drive: learned.command},
     versus: {agent.commands.drive: reflex.command}, thesis: "at no lower mean speed than the reflex alone"}
  - {metric: test_speed, rule: "ratio >= 1", where: {agent.commands.drive: learned.command},
     versus: {agent.commands.drive: random.command}, thesis: "at no lower mean speed than random steering"}
figures:
  - {kind: learning_curve, metric: collisions_per_m, file: collisions-per-metre.png,
     title: "Collisions per metre over training (mean ± sd over 10 runs)"}
  - {kind: learning_curve, metric: speed, file: speed.png, title: "Mean forward speed over training (m/s)"}
  - {kind: trajectories, points: world.pose, output: world.collision, phase: train, at: [0, 199],
     file: trajectories-train.png, title: "Run 0: the first and the last training trial (× collisions)"}
  - {kind: trajectories, points: world.pose, output: world.collision, phase: test, at: [0],
     file: trajectories-test.png, title: "Run 0: the first test trial, on an unseen layout"}
  - {kind: response_map, input: eyes.depth, dims: [2, 0], ranges: [[0.0, 1.0], [0.0, 1.0]], fixed: [0.0, 1.0, 0.0],
     output: actor.mu, grid: 21, file: steering.png, labels: ["left depth (+45°) / range", "right depth (−45°) / range"],
     title: "Learned mean turn rate (rad/s, + = left) with the way ahead clear (run 0)"}
quick:                          # a smoke run: 20 training trials are too few for "a quarter", so the quick
  runs: 2                       # claim is only that collisions fall (measured 0.74; full run 0.134)
  expect.0.rule: "ratio < 1"
  schedule.phases.0.trials: 20
  schedule.phases.1.trials: 2
  schedule.max_steps: 150
  record.0.trials: [0, 19]
  record.1.trials: [0, 19]
  figures.2.at: [0, 19]
  metrics.7.first: 4            # cpm_first and cpm_last: the first and last fifth of 20 trials
  metrics.8.last: 4
