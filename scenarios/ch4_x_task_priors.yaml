name: ch4-x-task-priors
about: >-
  Thesis section 4.3, figs. 4.13 — the X task with adaptive scale parameters
  ("priors", eqs. 4.3.13–4.3.14), 8 GBF units, 10 runs: 95.4% correct (sd 0.56),
  better than without priors (93.6%). The scales are a softmax of learned logits
  (ours: it keeps them positive and summing to one); the rates are this variant's
  best on the same tuning grid as ch4_x_task.yaml.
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
      receptive_field: full
      init: {centre: 0.5, spread: 0.01, width: 0.05207990952461681}   # thesis: "randomly positioned within 0.01 of the centre"
      # ours (appendix B is missing): every rate, the initial width and the spring tuned with the same
      # budget for every variant (scenarios/tune/ch4_x_task.yaml: 100 settings × 4 seeds of seed 1994),
      # the values as the study drew them
      lr_centre: {linear: [0.0005899521741366783, 0.0], over: 40000}
      lr_shape: {linear: [0.016026081580595097, 0.0], over: 40000}
      spring: 0.2732555366509967
      scales: true
      lr_scale: {linear: [0.3996064205510236, 0.0], over: 40000}
      spring_range: 0.1444415411576913
    critic:                                 # reinforcement comparison: V(x) over the same features
      type: td_critic
      inputs: {features: code.phi, reward: world.reward, done: world.done}
      lr: {linear: [0.0452601201082683, 0.0], over: 40000}
      initial_value: 0.5
    out:
      type: bernoulli_actor
      inputs: {features: code.phi, error: critic.td_error}
      lr: {linear: [0.11582374168352275, 0.0], over: 40000}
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
expect:   # measured: mean 0.940 on seed 1993 (median 0.982; 3 of 10 runs stall at 0.81-0.88), 0.916 on seed 7 (50
          # runs: median 0.930, 25 stall below 0.9), 0.899 on seed 11 (7 of 10 stall): the runs that do not stall
          # score 0.983-0.986, the best of any variant, but half stall: priors do not help on average (README)
  - {metric: score, rule: "mean in [0.85, 0.97]", thesis: "8-GBF nets with priors: 95.4% (sd 0.56), better than without"}
figures:
  - {kind: receptive_fields, centres: code.centres, info: code.info, weights: out.weights, phase: train,
     at: [499, 1999, 4999, 39999], file: fields.png, title: "X task: receptive fields and output probabilities (fig. 4.11)"}
  - {kind: output_map, points: world.x, output: out.action, phase: test, file: output-map.png,
     title: "X task: the most likely output on the test grid (fig. 4.12)"}
quick:                                    # a smoke run, 15,000 inputs: well above chance (0.514), not the
  runs: 2                                 # full score (measured 0.822 and 0.987; 0.940 after 40,000 in full)
  expect.0.rule: "mean >= 0.75"
  schedule.phases.0.trials: 15000         # and anneal over those
  agent.modules.code.lr_centre.over: 15000
  agent.modules.code.lr_shape.over: 15000
  agent.modules.critic.lr.over: 15000
  agent.modules.out.lr.over: 15000
  agent.modules.code.lr_scale.over: 15000
  schedule.phases.1.trials: 2500
  world.grid_points: 50
