name: ch7-homing
about: >-
  Homing by path integration, the invertebrate strategy of thesis chapter 1:
  from the nest (a goal place) the robot wanders out through a random layout of
  obstacles, with the escape reflex of chapter 6, for 20 m of commanded motion;
  then it steers back along its dead-reckoned home vector (a goal taxis) and
  stops where it believes the nest is. Each excursion is scored by the true
  distance from where it stopped to the nest. A sweep over the dead
  reckoning's systematic turn drift and its noise per radian turned.
seed: 1993
runs: 10
world:
  type: arena
  size: [20.0, 20.0]                                   # ours, as ch8_landmark_frames
  robot: {radius: 0.15}
  layout:
    random: {count: 6, size: [0.3, 0.8], clearance: 0.8}   # ours: 6 boxes and discs, kept 0.8 m off the nest
    seed: 0
    per: run
  goals: [{at: [10.0, 10.0], radius: 0.3, ends: false}]    # the nest
  start: {region: [[10.0, 10.0], [10.0, 10.0]], clearance: 0.0}   # every excursion leaves the nest; heading drawn
  drive: {kind: unicycle, max_speed: 0.5, max_turn: 2.0}
  rewards: {collision: 0.0, goal: 0.0}
agent:
  modules:
    pi:                                                # dead reckoning from the commanded motion
      type: path_integrator
      inputs: {command: prev(move.command)}
      noise_distance: 0.0
      noise_turn: 0.0
      drift: 0.0
    home:                                              # the vector back to where the trial started
      type: homing
      inputs: {pose: pi.pose, travelled: pi.travelled}
      after: 20.0                                      # ours: homing starts after 20 m out
      arrive: 0.1                                      # ours: "home" within 0.1 m of the estimate
    bump: {type: bumper}
    reflex: {type: escape, inputs: {bump: bump.bump, side: bump.side}, cruise: 0.4}
    taxis: {type: goal_taxis, inputs: {goal: home.goal, located: home.located}, cruise: 0.4}
    wand: {type: wander, cruise: 0.4, max_turn: 0.6, hold: 10}
    idle: {type: wander, cruise: 0.0, max_turn: 0.0}   # standing still once home
    move:
      type: priority
      inputs: {cmd_1: idle.command, active_1: home.arrived, cmd_2: reflex.command, active_2: reflex.active,
               cmd_3: taxis.command, active_3: taxis.active, cmd_4: wand.command}
    score: {type: location_error, inputs: {truth: world.goal_ego}, radius: 0.5}   # where it stopped, to the nest
  commands: {drive: move.command}
schedule:
  max_steps: 1000                                      # 100 s: 50 s out, the rest to come back
  trials: 10                                           # 10 excursions per run
sweep:
  agent.modules.pi.drift: [0.0, 0.01, 0.03]            # rad per metre commanded
  agent.modules.pi.noise_turn: [0.0, 0.2]              # sd per radian turned, a fraction
metrics:
  - {name: homing_error, port: score.error, summary: mean}
  - {name: median_homing_error, port: score.error, summary: median}
  - {name: success, port: score.within, summary: mean}
  - {name: arrived, port: home.arrived, summary: mean}
  - {name: path_length, port: pi.travelled, summary: mean}
record:
  - {port: world.pose, every: tick, runs: [0], trials: [0, 1]}     # run 0's first two excursions, for the figure
  - {port: world.collision, every: tick, runs: [0], trials: [0, 1]}
expect:
  # measured on seed 1993 (10 runs × 10 excursions of about 30 m; seed 7 in brackets): without drift or
  # noise the robot stops a median 0.45 m (0.49) from the nest, within 0.5 m in 0.55 (0.57) of the
  # excursions — the error is the collisions' (7.5 per excursion: the integrator counts motion the blocked
  # robot did not make; excursions without one end within 0.1 m); the mean error is 0.79, 1.84, 5.02 m
  # (0.97, 2.00, 4.91) at a drift of 0, 0.01, 0.03 rad/m, and turn noise of 0.2 per radian doubles it at
  # no drift (1.68 m; 1.70).
  # Design seed: 1993 (and 7). Checked on unseen seeds 101, 202, 303 (median error m / within 0.5 m / mean error m
  # at drift 0, 0.01, 0.03 / noise ratio / success at 0.03): 101: 0.39 / 0.58 / 0.66, 1.81, 5.11 / 2.66 / 0.00;
  # 202: 0.48 / 0.58 / 0.78, 1.90, 5.14 / 2.15 / 0.00; 303: 0.38 / 0.61 / 0.57, 1.81, 4.91 / 2.76 / 0.01;
  # every expect holds.
  - {metric: median_homing_error, rule: "mean <= 0.75",
     where: {agent.modules.pi.drift: 0.0, agent.modules.pi.noise_turn: 0.0},
     thesis: "path integration brings an invertebrate home (thesis ch. 1); ours: to within half a metre"}
  - {metric: success, rule: "mean >= 0.4", where: {agent.modules.pi.drift: 0.0, agent.modules.pi.noise_turn: 0.0},
     thesis: "ours: most excursions end within 0.5 m of the nest"}
  - {metric: homing_error, rule: "mean increasing", along: agent.modules.pi.drift,
     where: {agent.modules.pi.noise_turn: 0.0},
     thesis: "dead-reckoning error accumulates: a systematic drift sends the robot home to the wrong place"}
  - {metric: homing_error, rule: "ratio > 1.5", where: {agent.modules.pi.drift: 0.0, agent.modules.pi.noise_turn: 0.2},
     versus: {agent.modules.pi.drift: 0.0, agent.modules.pi.noise_turn: 0.0},
     thesis: "noise in the sensed turns costs accuracy too"}
  - {metric: success, rule: "mean <= 0.05", where: {agent.modules.pi.drift: 0.03, agent.modules.pi.noise_turn: 0.0},
     thesis: "with 0.03 rad/m of drift (about 0.9 rad over an excursion) homing fails"}
figures:
  - {kind: sweep, metric: homing_error, x: agent.modules.pi.drift, series: agent.modules.pi.noise_turn,
     file: error-by-drift.png, title: "Homing error (m, mean over runs) against turn drift (rad/m), by turn noise"}
  - {kind: trajectories, points: world.pose, output: world.collision, at: [0, 1], file: excursions.png,
     title: "Run 0: two excursions from the nest (centre) and back; x: collisions"}
