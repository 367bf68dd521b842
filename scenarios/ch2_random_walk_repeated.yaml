name: ch2-random-walk-repeated
about: >-
  Sutton (1988) fig. 3 — TD(λ) on the bounded random walk, repeated presentation:
  each of 100 training sets of 10 walks is presented again and again, the weight
  changes summed over the set, until the weights stop changing.
seed: 1988
runs: 100                  # one run per training set; the 100 sets share the batch axis
world:
  type: random_walk
  states: 5                # B..F; A and G are the ends (outcome 0 and 1)
  training_set: 10         # each run draws its 10 walks once and shows them again and again
agent:
  modules:
    code:   {type: onehot, inputs: {index: world.state}, size: 5}
    critic:
      type: td_critic
      inputs: {features: code.out, reward: world.reward, done: world.done}
      gamma: 1.0
      lam: 0.0             # swept below
      lr: 0.01             # small α: the procedure converges for every λ (Sutton 1988 §4)
      initial_value: 0.5
      update: set          # Δw summed over the training set, applied after it
      set_size: 10
schedule:
  trials: 20000            # at most 2,000 presentations; convergence ends a run much earlier
  max_steps: 100000
  stop:
    - {port: critic.update_size, below: 1.0e-6}   # ours: "no significant change" (Sutton gives no number)
metrics:
  - {name: rms_error, rms: [critic.weights, world.ideal]}   # RMS over the 5 states, after training
  - trials
sweep:
  agent.modules.critic.lam: [0.0, 0.1, 0.3, 0.5, 0.7, 0.9, 1.0]
expect:
  - {metric: rms_error, rule: mean increasing, along: agent.modules.critic.lam,
     thesis: "TD(0) best, error rises with λ to Widrow-Hoff at λ = 1 (Sutton 1988 fig. 3)"}
  # bands from docs/literature.md: published 0.19 → 0.25, independent replications 0.12 → 0.16–0.17
  - {metric: rms_error, rule: "mean in [0.10, 0.20]", where: {agent.modules.critic.lam: 0.0},
     thesis: "λ = 0: 0.19 published, about 0.12 in replications"}
  - {metric: rms_error, rule: "mean in [0.15, 0.26]", where: {agent.modules.critic.lam: 1.0},
     thesis: "λ = 1: 0.25 published, 0.16–0.17 in replications"}
figures:
  - {kind: sweep, metric: rms_error, x: agent.modules.critic.lam, file: error-vs-lambda.png, xlabel: "λ",
     ylabel: "RMS error",
     title: "Repeated presentation: RMS error vs λ (Sutton 1988 fig. 3)"}
quick:
  runs: 20
