name: ch4-x-task-variance-only
about: >-
  Thesis section 4.3 — the X task with axis-aligned (adaptive-variance) units
  instead of full-covariance GBF units, 8 units, 10 runs; the thesis reports
  below 90% correct. Everything else as ch4_x_task.yaml; the rates are this
  variant's best on the same tuning grid.
seed: 1993
runs: 10
world:
  type: sampler
  sampling: random
  target: [{x_shape: {width: 0.2}}]        # ours: two diagonal bars 0.2 wide (48.6% of the square)
  grid_points: 100
agent:
  modules:
    code:
      type: gbf
      inputs: {x: world.x, credit: prev(out.credit), error: prev(critic.td_error)}
      units: 8                              # swept 5–10
      learning: reinforcement
      receptive_field: diagonal             # the variance-only variant
      init: {centre: 0.5, spread: 0.01, width: 0.09147569250061549}   # thesis: "randomly positioned within 0.01 of the centre"
      # ours (appendix B is missing): every rate, the initial width and the spring tuned with the same
      # budget for every variant (scenarios/tune/ch4_x_task.yaml: 100 settings × 4 seeds of seed 1994),
      # the values as the study drew them
      lr_centre: {linear: [0.0012836708414014418, 0.0], over: 40000}
      lr_shape: {linear: [0.016117051093792044, 0.0], over: 40000}
      spring: 0.3102070976857845
      spring_range: 0.1047762583501219
    critic:                                 # reinforcement comparison: V(x) over the same features
      type: td_critic
      inputs: {features: code.phi, reward: world.reward, done: world.done}
      lr: {linear: [0.23868316397409375, 0.0], over: 40000}
      initial_value: 0.5
    out:
      type: bernoulli_actor
      inputs: {features: code.phi, error: critic.td_error}
      lr: {linear: [0.1661054577498411, 0.0], over: 40000}
  commands: {action: out.action}
schedule:
  max_steps: 1
  phases:
    - {name: train, trials: 40000}
    - {name: test, trials: 10000, learn: false, deterministic: true, world: {sampling: grid}}
metrics:
  - {name: score, event: correct, phase: test}     # share of the 100×100 grid answered correctly
record:                                     # run 0 only: the figures draw one run
  - {port: code.centres, runs: [0], phase: train, trials: [499, 1999, 4999, 39999]}
  - {port: code.info, runs: [0], phase: train, trials: [499, 1999, 4999, 39999]}
  - {port: out.weights, runs: [0], phase: train, trials: [499, 1999, 4999, 39999]}
  - {port: world.x, runs: [0], phase: test}
  - {port: out.action, runs: [0], phase: test}
expect:   # measured: median 0.972 on seed 1993 (mean 0.973, sd 0.004), 0.973 on seed 7 (50 runs: mean 0.948, 10 stall
          # below 0.9), 0.975 on seed 11 (mean 0.963): the thesis's "< 90%" does not reproduce once tuned (README)
  - {metric: score, rule: "median >= 0.95", thesis: "adaptive-variance-only 8-unit nets: below 90%"}
figures:
  - {kind: receptive_fields, centres: code.centres, info: code.info, weights: out.weights, phase: train,
     at: [499, 1999, 4999, 39999], file: fields.png, title: "X task: receptive fields and output probabilities (fig. 4.11)"}
  - {kind: output_map, points: world.x, output: out.action, phase: test, file: output-map.png,
     title: "X task: the most likely output on the test grid (fig. 4.12)"}
quick:                                    # a smoke run, 15,000 inputs: well above chance (0.514), not the
  runs: 2                                 # full score (measured 0.962; 0.973 after 40,000 in full)
  expect.0.rule: "mean >= 0.65"
  schedule.phases.0.trials: 15000         # and anneal over those
  agent.modules.code.lr_centre.over: 15000
  agent.modules.code.lr_shape.over: 15000
  agent.modules.critic.lr.over: 15000
  agent.modules.out.lr.over: 15000
  schedule.phases.1.trials: 2500
  world.grid_points: 50
