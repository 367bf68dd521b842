name: ch4-x-task
about: >-
  Thesis section 4.3, figs. 4.10–4.12 — the X task: a GBF coder (full covariance,
  spring, trained by the reinforcement signal, eqs. 4.3.10–4.3.12) feeding a
  Bernoulli logistic output unit learns to output 1 inside an X and 0 outside
  from 40,000 random inputs with rates annealed to zero, then is tested on a
  100×100 grid with its most likely output; 5–10 units, 10 runs each.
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
      init: {centre: 0.5, spread: 0.01, width: 0.10694965725354197}   # thesis: "randomly positioned within 0.01 of the centre"
      # ours (appendix B is missing): every rate, the initial width and the spring tuned with the same
      # budget for every variant (scenarios/tune/ch4_x_task.yaml: 100 settings × 4 seeds of seed 1994),
      # the values as the study drew them
      lr_centre: {linear: [0.0008027020297416787, 0.0], over: 40000}
      lr_shape: {linear: [1.1997412322104242, 0.0], over: 40000}
      spring: 0.014865139642890273
      spring_range: 0.12760860746664227
    critic:                                 # reinforcement comparison: V(x) over the same features
      type: td_critic
      inputs: {features: code.phi, reward: world.reward, done: world.done}
      lr: {linear: [0.04148090200953581, 0.0], over: 40000}
      initial_value: 0.5
    out:
      type: bernoulli_actor
      inputs: {features: code.phi, error: critic.td_error}
      lr: {linear: [0.5698109645863949, 0.0], over: 40000}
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
sweep:
  agent.modules.code.units: [5, 6, 7, 8, 9, 10]
expect:   # measured at 8 units: median 0.970 on seed 1993 (mean 0.957: 1 of 10 runs stalls at 0.83), 0.969 on
          # seed 7 (50 runs: mean 0.959, 3 stall below 0.9), 0.970 on seed 11 (mean 0.924): see README
  - {metric: score, rule: "median >= 0.95", where: {agent.modules.code.units: 8},
     thesis: "8-GBF nets: 93.6% correct (sd 1.1, 10 runs)"}
  - {metric: score, rule: "median >= 0.95", where: {agent.modules.code.units: 5},
     thesis: "5–10 units tried, 8 best, no gain above 8 (ours: no count stands out; medians 0.964–0.975 at every
     count on seeds 1993, 7 and 11)"}
figures:
  - {kind: sweep, metric: score, x: agent.modules.code.units, file: score-vs-units.png,
     title: "X task: test score vs number of GBF units (thesis: 8 best, 93.6%)"}
  - {kind: receptive_fields, centres: code.centres, info: code.info, weights: out.weights, phase: train,
     at: [499, 1999, 4999, 39999], file: fields.png, title: "X task: receptive fields and output probabilities (fig. 4.11)"}
  - {kind: output_map, points: world.x, output: out.action, phase: test, file: output-map.png,
     title: "X task: the most likely output on the test grid (fig. 4.12)"}
quick:                                    # a smoke run, 15,000 inputs: well above chance (0.514), not the
  runs: 2                                 # full score (measured 0.965 at 5 units, 0.963 at 8; 0.957 at 8 in full)
  sweep.agent.modules.code.units: [5, 8]
  expect.0.rule: "mean >= 0.65"
  expect.1.rule: "mean >= 0.65"
  schedule.phases.0.trials: 15000         # and anneal over those
  agent.modules.code.lr_centre.over: 15000
  agent.modules.code.lr_shape.over: 15000
  agent.modules.critic.lr.over: 15000
  agent.modules.out.lr.over: 15000
  schedule.phases.1.trials: 2500
  world.grid_points: 50
