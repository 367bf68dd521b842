name: ch2-random-walk-single
about: >-
  Sutton (1988) figs. 4 and 5 — TD(λ) on the bounded random walk, single
  presentation: each of 100 training sets of 10 walks is seen once, the weights
  (initially 0.5) updated after each walk; error after the set, for a grid of λ and α.
seed: 1988
runs: 100                  # one run per training set
world:
  type: random_walk
  states: 5
  training_set: 10
agent:
  modules:
    code:   {type: onehot, inputs: {index: world.state}, size: 5}
    critic:
      type: td_critic
      inputs: {features: code.out, reward: world.reward, done: world.done}
      gamma: 1.0
      lam: 0.0             # swept
      lr: 0.1              # swept
      initial_value: 0.5   # Sutton's w0
      update: trial        # Δw summed over a walk, applied after it
schedule:
  trials: 10               # the training set, once
  max_steps: 100000
metrics:
  - {name: rms_error, rms: [critic.weights, world.ideal]}   # after the 10th walk
sweep:
  agent.modules.critic.lam: [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]
  agent.modules.critic.lr: [0.0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.55, 0.6]
expect:
  - {metric: rms_error, rule: "argmin in (0, 1)", along: agent.modules.critic.lam,
     best_over: [agent.modules.critic.lr],
     thesis: "an intermediate λ is best (about 0.3; replications 0.1–0.3) — Sutton 1988 fig. 5"}
  - {metric: rms_error, rule: "argmax == 1", along: agent.modules.critic.lam,
     best_over: [agent.modules.critic.lr], thesis: "λ = 1 (Widrow-Hoff) is worst — Sutton 1988 fig. 5"}
  - {metric: rms_error, rule: "mean in [0.07, 0.11]",
     best_over: [agent.modules.critic.lam, agent.modules.critic.lr],
     thesis: "best error about 0.08–0.09 (replications; docs/literature.md)"}
  - {metric: rms_error, rule: "mean in [0.15, 0.20]", where: {agent.modules.critic.lam: 1.0},
     best_over: [agent.modules.critic.lr], thesis: "about 0.17–0.18 at λ = 1 with its best α (replications)"}
figures:
  - {kind: sweep, metric: rms_error, x: agent.modules.critic.lr, series: agent.modules.critic.lam,
     file: error-vs-alpha.png, ylim: [0.0, 0.8], xlabel: "α (learning rate)", series_label: "λ", ylabel: "RMS error",
     title: "Single presentation: RMS error vs α per λ (Sutton 1988 fig. 4)"}
  - {kind: sweep, metric: rms_error, x: agent.modules.critic.lam, best_over: [agent.modules.critic.lr],
     file: best-error-vs-lambda.png, xlabel: "λ", ylabel: "RMS error at the best α", title: "Single presentation: error at the best α vs λ (Sutton 1988 fig. 5)"}
quick:
  runs: 30
