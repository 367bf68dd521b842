name: ch4-x-task-seeded
about: >-
  Thesis section 4.3, "Relationship to fuzzy inference systems": the X task of
  ch4_x_task.yaml (8 GBF units, full covariance, spring, Bernoulli output unit,
  40,000 random inputs with rates annealed to zero) started from a coarse fuzzy
  rule base (scenarios/rules/x_task_bars.yaml, 8 rules: one unit per rule) —
  receptive fields from the rules' terms, output weights from their consequents —
  against the same net from random centres. The net is tested on a 50×50 grid
  after 1,000, 2,500, 5,000, 10,000, 20,000 and 30,000 inputs and on the 100×100 grid
  after 40,000: the learning curves. The sweep is 2×2: rules for the coder
  (fields) × rules for the output unit (consequents); both null is ch4_x_task's
  8-GBF net.
seed: 1993
runs: 10
world:
  type: sampler
  sampling: random
  target: [{x_shape: {width: 0.2}}]
  grid_points: 50
agent:
  modules:
    code:
      type: gbf
      inputs: {x: world.x, credit: prev(out.credit), error: prev(critic.td_error)}
      units: 8
      learning: reinforcement
      receptive_field: full
      init: {rules: rules/x_task_bars.yaml, centre: 0.5, spread: 0.01, width: 0.2}  # the latter three: without rules
      # the rates are the hand-tuned ones ch4_x_task.yaml had before issue 13 re-tuned it (README: fuzzy
      # seeding): the comparison below is seeded against random centres at the same rates
      lr_centre: {linear: [0.003, 0.0], over: 40000}
      lr_shape: {linear: [0.1, 0.0], over: 40000}
      spring: 0.05
      spring_range: 0.1
    critic:
      type: td_critic
      inputs: {features: code.phi, reward: world.reward, done: world.done}
      lr: {linear: [0.1, 0.0], over: 40000}
      initial_value: 0.5
    out:
      type: bernoulli_actor
      inputs: {features: code.phi, error: critic.td_error}
      lr: {linear: [0.5, 0.0], over: 40000}
      init: {rules: rules/x_task_bars.yaml}      # w_i = rule i's consequent (a logit)
  commands: {action: out.action}
schedule:
  max_steps: 1
  phases:   # train_N ends after N inputs in all; each test_N is taken with learning off
    - {name: test_0, trials: 2500, learn: false, deterministic: true, world: {sampling: grid}}
    - {name: train_1000, trials: 1000}
    - {name: test_1000, trials: 2500, learn: false, deterministic: true, world: {sampling: grid}}
    - {name: train_2500, trials: 1500}
    - {name: test_2500, trials: 2500, learn: false, deterministic: true, world: {sampling: grid}}
    - {name: train_5000, trials: 2500}
    - {name: test_5000, trials: 2500, learn: false, deterministic: true, world: {sampling: grid}}
    - {name: train_10000, trials: 5000}
    - {name: test_10000, trials: 2500, learn: false, deterministic: true, world: {sampling: grid}}
    - {name: train_20000, trials: 10000}
    - {name: test_20000, trials: 2500, learn: false, deterministic: true, world: {sampling: grid}}
    - {name: train_30000, trials: 10000}
    - {name: test_30000, trials: 2500, learn: false, deterministic: true, world: {sampling: grid}}
    - {name: train_40000, trials: 10000}
    - {name: test_40000, trials: 10000, learn: false, deterministic: true, world: {sampling: grid, grid_points: 100}}
metrics:
  - {name: score_0, event: correct, phase: test_0}
  - {name: score_1000, event: correct, phase: test_1000}
  - {name: score_2500, event: correct, phase: test_2500}
  - {name: score_5000, event: correct, phase: test_5000}
  - {name: score_10000, event: correct, phase: test_10000}
  - {name: score_20000, event: correct, phase: test_20000}
  - {name: score_30000, event: correct, phase: test_30000}
  - {name: score, event: correct, phase: test_40000}
record:
  - {port: code.centres, runs: [0], phase: train_40000, trials: [9999]}
  - {port: code.info, runs: [0], phase: train_40000, trials: [9999]}
  - {port: out.weights, runs: [0], phase: train_40000, trials: [9999]}
sweep:
  agent.modules.code.init.rules: [rules/x_task_bars.yaml, null]
  agent.modules.out.init.rules: [rules/x_task_bars.yaml, null]
expect:   # measured on seed 1993 (scenarios/README.md, "Fuzzy seeding"); C: coder seeded, O: output unit seeded
  - {metric: score_0, rule: "mean >= 0.8",
     where: {agent.modules.code.init.rules: rules/x_task_bars.yaml, agent.modules.out.init.rules: rules/x_task_bars.yaml},
     thesis: "the rules alone, before learning, are a reasonable first-order approximation (4.3); ours 0.840"}
  - {metric: score_30000, rule: "min >= 0.909",
     where: {agent.modules.code.init.rules: rules/x_task_bars.yaml, agent.modules.out.init.rules: rules/x_task_bars.yaml},
     thesis: "seeded: every run has the 8-GBF score (ours 90.9%, ch4_x_task) by 30,000 inputs; ours 0.920–0.953"}
  - {metric: score_30000, rule: "mean < 0.909",
     where: {agent.modules.code.init.rules: null, agent.modules.out.init.rules: null},
     thesis: "from random centres it has not, on average, by 30,000 inputs"}
  - {metric: score, rule: "mean in [0.87, 0.95]",
     where: {agent.modules.code.init.rules: null, agent.modules.out.init.rules: null},
     thesis: "from random centres: ch4_x_task's 8-GBF net, 90.9% after 40,000 inputs (thesis 93.6%)"}
  - {metric: score, rule: "mean >= 0.95",
     where: {agent.modules.code.init.rules: rules/x_task_bars.yaml, agent.modules.out.init.rules: rules/x_task_bars.yaml},
     thesis: "seeded: 96.1% (sd 0.3) after 40,000 inputs"}
  - {metric: score, rule: "ratio > 1.03",
     where: {agent.modules.code.init.rules: rules/x_task_bars.yaml, agent.modules.out.init.rules: rules/x_task_bars.yaml},
     versus: {agent.modules.code.init.rules: null, agent.modules.out.init.rules: null},
     thesis: "learning from the rules ends better than learning from scratch (0.961 / 0.909)"}
figures:
  - {kind: metric_series, metrics: [score_0, score_1000, score_2500, score_5000, score_10000, score_20000,
                                    score_30000, score],
     xs: [0, 1000, 2500, 5000, 10000, 20000, 30000, 40000], xlabel: training inputs, ylabel: test score,
     file: learning-curves.png, title: "X task: test score against training inputs, from rules and from random centres"}
  - {kind: receptive_fields, centres: code.centres, info: code.info, weights: out.weights, phase: train_40000,
     file: fields.png, title: "X task from rules: receptive fields and output probabilities after 40,000 inputs"}
quick:    # the seeded net only, 2 runs, every phase an eighth as long (5,000 inputs), a 25×25 test grid
  runs: 2
  sweep.agent.modules.code.init.rules: [rules/x_task_bars.yaml]
  sweep.agent.modules.out.init.rules: [rules/x_task_bars.yaml]
  world.grid_points: 25
  schedule.phases.0.trials: 625
  schedule.phases.1.trials: 125
  schedule.phases.2.trials: 625
  schedule.phases.3.trials: 188
  schedule.phases.4.trials: 625
  schedule.phases.5.trials: 312
  schedule.phases.6.trials: 625
  schedule.phases.7.trials: 625
  schedule.phases.8.trials: 625
  schedule.phases.9.trials: 1250
  schedule.phases.10.trials: 625
  schedule.phases.11.trials: 1250
  schedule.phases.12.trials: 625
  schedule.phases.13.trials: 1250
  schedule.phases.14.trials: 625
  schedule.phases.14.world.grid_points: 25
  agent.modules.code.lr_centre.over: 5000
  agent.modules.code.lr_shape.over: 5000
  agent.modules.critic.lr.over: 5000
  agent.modules.out.lr.over: 5000
  expect:                               # what the short seeded run can claim (2 runs: 0.864 → 0.908)
    - {metric: score_0, rule: "mean >= 0.8"}
    - {metric: score, rule: "ratio > 1", versus_metric: score_0}
