name: ch8-frame-choice
about: >-
  Which frame to trust (thesis ch. 8; Prescott & Mayhew 1993): the layouts,
  tour and queries of ch8_landmark_frames.yaml at 5 % distance noise, the goal
  located by three rules for combining the estimates one chain length offers —
  the smallest β-vector (Prescott's rule), a random one, and an average weighted
  by each estimate's propagated error — as a sweep on the same seeds, so each
  run's three numbers are paired (same layout, same tour, same viewpoints).
seed: 1993
runs: 10
world:
  type: arena
  size: [20.0, 20.0]                     # ours
  robot: {radius: 0.15}
  layout:
    random: {count: 8, size: [0.3, 0.8], clearance: 0.5}     # ours: 8 boxes and discs, 0.6–1.6 m across
    landmarks: {count: 40, clearance: 0.3, spacing: 1.5}     # ours: 40 point landmarks, ≥ 1.5 m apart
    seed: 0
    per: run                             # one layout per run, kept for every phase
  goals: [{at: [3.0, 3.0], radius: 0.01, ends: false}]        # the goal place (not a landmark): 1 cm, see README
  start: {clearance: 0.1}                # a random free viewpoint every trial
  rewards: {collision: 0.0, goal: 0.0}
agent:
  modules:
    eyes:                                # ours: 8 m range, all round, occluded by obstacles
      type: landmark_sensor
      range: 8.0
      slots: 32
      noise_distance: 0.05               # ours: 5 % of the distance
      noise_bearing: 0.0
    frames:
      type: landmark_frames
      inputs: {ids: eyes.ids, xy: eyes.xy, place: world.place}
      places: 1
      per_target: 12                     # ours: at most 12 frames per landmark (memory 12 × landmarks)
      choose: smallest_beta
      locate_while_learning: false       # nothing reads the estimate during the tour: skip the search
    score: {type: location_error, inputs: {estimate: frames.goal, located: frames.located, truth: world.goal_ego}}
    idle: {type: wander, cruise: 0.0, max_turn: 0.0}            # one-tick trials: the robot is placed, not driven
  commands: {drive: idle.command}
schedule:
  max_steps: 1                           # a trial is one viewpoint
  phases:
    - {name: explore, trials: 300}       # a tour of 300 random viewpoints, learning on
    - name: goal                         # stand on the goal place's centre: 5 ticks, 5 β-units
      trials: 5
      world: {start: {pose: [3.0, 3.0, 0.0], clearance: 0.0}}
    - {name: query, trials: 200, learn: false}                  # 200 random viewpoints, learning off
sweep:
  agent.modules.frames.choose: [smallest_beta, random, weighted]
metrics:
  - {name: location_error, port: score.error, summary: nanmean, phase: query}
  - {name: median_error, port: score.error, summary: nanmedian, phase: query}
  - {name: max_error, port: score.error, summary: nanmax, phase: query}
  - {name: located_fraction, port: score.located, summary: mean, phase: query}
  - {name: chain_length, port: frames.chain, summary: mean, phase: query}
  - {name: longest_chain, port: frames.chain, summary: max, phase: query}
  - {name: units, port: frames.units, summary: last, phase: query}
  - {name: landmark_units, port: frames.landmark_units, summary: last, phase: query}
expect:
  # measured on seed 1993 (10 runs × 200 viewpoints, located 0.86 under every rule): mean error 0.89 m
  # (smallest β), 1.20 m (random), 0.82 m (weighted); smallest β − random: −0.31 m, 95 % interval
  # [−0.44, −0.19], lower in 10 of 10 runs; weighted − smallest β: −0.07 m, [−0.14, −0.004], 8 of 10.
  # Design seed: 1993 (and 7). Checked on unseen seeds 101, 202, 303: mean error smallest β / random 0.95 / 1.17,
  # 0.99 / 1.21, 0.73 / 0.95 m (ratio 0.81, 0.82, 0.76; lower in 10, 9, 10 of 10 runs); every expect holds.
  - {metric: location_error, rule: "ratio < 1", where: {agent.modules.frames.choose: smallest_beta},
     versus: {agent.modules.frames.choose: random},
     thesis: "the estimate with the smaller β-vector is the better one (Prescott & Mayhew 1993)"}
