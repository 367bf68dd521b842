name: sb-cliff-walking
about: >-
  Sutton & Barto (2018), example 6.6 and fig. 6.4 — the cliff walk: a 4 × 12 grid, −1 a step,
  −100 and back to the start for a step into the cliff along the bottom row. With ε-greedy
  exploration (ε = 0.1) Sarsa learns the safe path along the top and earns more while it explores;
  Q-learning learns the values of the optimal path along the cliff's edge (13 moves) and falls
  off it now and then while exploring, so its online return is worse. One sweep cell per learner:
  both read the same world, and the command decides which of them acts (the other does not step).
  Designed on seed 66 (the file's seed); checked also with --set seed=2018, 1989 and 7
  (scenarios/README.md gives the numbers of all four).
seed: 66
runs: 50
world:
  type: grid_maze
  layout:                                   # S&B fig. 6.4: start bottom left, goal bottom right
    - ". . . . . . . . . . . ."
    - ". . . . . . . . . . . ."
    - ". . . . . . . . . . . ."
    - "A C C C C C C C C C C G"
  rewards: {goal: -1.0, step: -1.0, cliff: -100.0}   # S&B: −1 on every transition, −100 into the cliff
  limit: 5000                               # ours: a safety net (no trial of the designed seeds came near it)
agent:
  modules:
    sarsa:
      type: sarsa
      inputs: {features: world.onehot, reward: world.reward, done: world.done}
      actions: 4
      gamma: 1.0                            # S&B: undiscounted
      lr: 0.5                               # S&B fig. 6.4: α = 0.5
      epsilon: 0.1                          # S&B: ε = 0.1
    q:
      type: q_learning
      inputs: {features: world.onehot, reward: world.reward, done: world.done}
      actions: 4
      gamma: 1.0
      lr: 0.5
      epsilon: 0.1
  commands: {action: sarsa.action}
sweep:
  agent.commands.action: [sarsa.action, q.action]
schedule:
  phases:
    - {name: train, trials: 500}            # S&B: 500 episodes
    # ours: the greedy path each learner has learned, one trial without exploration or learning
    - {name: greedy, trials: 1, learn: false, deterministic: true, world: {limit: 100}}
metrics:
  - {name: online_return, column: trial_return, phase: train, last: 400}   # episodes 101–500 of S&B's curve
  - {name: greedy_steps, column: trial_steps, phase: greedy}             # 13 along the edge, 17 along the top
  - {name: greedy_return, column: trial_return, phase: greedy}
expect:
  - {metric: online_return, rule: "ratio < 0.75", where: {agent.commands.action: sarsa.action},
     versus: {agent.commands.action: q.action},
     thesis: "S&B fig. 6.4: Sarsa's online return (about −25) beats Q-learning's (about −50); both are negative, so a ratio below 1 is Sarsa's smaller loss"}
  - {metric: greedy_steps, rule: "max <= 13", where: {agent.commands.action: q.action},
     thesis: "S&B ex. 6.6: Q-learning learns the optimal path, along the cliff's edge (13 moves)"}
  - {metric: greedy_return, rule: "min >= -13", where: {agent.commands.action: q.action}}
  - {metric: greedy_steps, rule: "min >= 15", where: {agent.commands.action: sarsa.action},
     thesis: "S&B ex. 6.6: Sarsa learns the longer, safer path away from the edge"}
figures:
  - {kind: learning_curve, metric: trial_return, file: return-per-episode.png}
quick:
  runs: 10
