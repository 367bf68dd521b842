name: sb-mountain-car
about: >-
  Sutton & Barto (2018), example 10.1, figs. 10.2 and 12.10 — the mountain car on Gymnasium's
  MountainCar-v0: Sarsa(λ) linear in a CMAC of 8 tilings of 8 × 8 tiles over position × velocity,
  three actions (push left, none, right), −1 a step, ε = 0: the initial values 0 are optimistic
  against returns of −1 a step, and that alone explores. Gymnasium ends an episode after 200 steps
  (truncated, not terminal: the learner bootstraps there); S&B's runs had no limit.
seed: 101
runs: 10
world: {type: gymnasium, id: MountainCar-v0}
agent:
  modules:
    tiles:
      type: cmac
      inputs: {x: world.obs}
      tilings: 8                            # S&B fig. 10.2: 8 tilings of 8 × 8
      tiles: 8
      low: [-1.2, -0.07]                    # Gymnasium's (and S&B's) position and velocity ranges
      high: [0.6, 0.07]
    learner:
      type: sarsa
      inputs: {features: tiles.out, reward: world.reward, done: world.done}
      actions: 3
      gamma: 1.0                            # S&B: undiscounted
      lam: 0.9                              # S&B fig. 12.10: λ = 0.9 among the best
      lr: 2.4                               # = 8 × S&B's α 0.3 (their step α/8 per tile on binary features; ours are 1/8)
      trace: replacing                      # S&B fig. 12.10: replacing traces
      epsilon: 0.0                          # S&B: greedy; optimism explores
      initial_value: 0.0
  commands: {action: learner.action}
schedule: {trials: 500}
metrics:
  - {name: first50_steps, column: trial_steps, first: 50}
  - {name: last20_return, column: trial_return, last: 20}
expect:
  # Design seed: 101 (the file's). Checked on seeds 7, 11, 2024 (not used for design): mean return of the
  # last 20 episodes −105.4, −105.8, −103.8 over 10 runs each; the rule holds on all three.
  - {metric: last20_return, rule: "mean > -150", thesis: "S&B fig. 10.2: about 120–150 steps an episode after 500 episodes"}
figures:
  - {kind: learning_curve, metric: trial_steps, file: steps-per-episode.png}
quick:
  runs: 3
  schedule.trials: 100
