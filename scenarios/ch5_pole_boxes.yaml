name: ch5-pole-boxes
about: >-
  Barto, Sutton & Anderson (1983) — the pole balancer learned by BOXES: the
  162-box partition of the state space, an associative search element (ASE) as
  actor and an adaptive critic element (ACE) as critic; the comparison baseline
  of thesis chapter 5. A run ends when a trial balances for 100,000 steps.
seed: 1983
runs: 10
world:
  type: cartpole                # 1983 constants; frictionless (as Gymnasium)
  rewards: {failure: -1.0, step: 0.0}
  start: {mode: rest}           # 1983: the state is reset to 0 after each failure
agent:
  modules:
    box:
      type: boxes               # x ±0.8 m; ẋ ±0.5 m/s; θ 0, ±1°, ±6°; θ̇ ±50°/s: 3·3·6·3 = 162 boxes
      inputs: {x: world.state}
      edges: [[-0.8, 0.8], [-0.5, 0.5], [-0.10472, -0.017453, 0.0, 0.017453, 0.10472], [-0.87266, 0.87266]]
    ace:
      type: td_critic
      inputs: {features: box.out, reward: world.reward, done: world.done}
      gamma: 0.95
      lam: 0.8
      lr: 0.5                   # β
      trace_kind: exponential   # x̄(t+1) = λ x̄(t) + (1 − λ) x(t)
    ase:
      type: ase
      inputs: {features: box.out, error: ace.td_error}
      lr: 1000.0                # α
      trace: 0.9                # δ
  commands: {force: ase.push}
schedule:
  trials: 200
  max_steps: 100000
  stop: [{metric: trial_steps, above: 99999}]       # balanced for 100,000 steps
metrics:
  - {name: trials_to_balance, column: trial_steps, summary: trials_to, criterion: 100000}
  - {name: steps_to_balance, column: trial_steps, summary: steps_to, criterion: 100000}
  - {name: balanced, column: trial_steps, summary: max}
expect:   # what we measured on seed 1983 (10 runs, 200 trials at most): 8 of 10 balanced, after 64–146 trials
  - {metric: trials_to_balance, rule: "median <= 150",
     thesis: "pole.c's sample run balances for 100,000 steps by trial 79 (docs/literature.md)"}
figures:
  - {kind: learning_curve, metric: trial_steps, file: balance-time.png,
     title: "BOXES + ASE/ACE: balance time per trial (mean ± sd over runs)"}
quick:                            # for the tests: 20 trials are far too few for 100,000 steps, so the quick
  runs: 2                         # claim is a first trial of 100 steps (random pushing lasts about 20)
  schedule.trials: 20
  schedule.max_steps: 5000
  metrics.0.criterion: 100
  metrics.1.criterion: 100
  expect.0.rule: "median <= 20"   # measured: trials 14 and 11
