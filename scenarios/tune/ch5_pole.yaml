# Chapter 5, the pole balancer: BOXES, the GBF actor/critic and the two-layer networks tuned with the
# same budget and seeds over every rate each has (a path applies where the variant sets it: the
# 1983 ACE/ASE of BOXES and the GBF net share ace.lr and ase.lr), each confirmed on 10 fresh runs.
# Every learner is tuned on the same short task, so that a bad setting cannot cost hours: 30 trials
# of at most 2,000 steps each, no stop, scored by the mean balance time per trial (the area under
# the learning curve). What was run, and what it found: scenarios/README.md (chapter 5).
#   animat tune scenarios/tune/ch5_pole.yaml
name: ch5-pole-tuning
tune:
  variants: [../ch5_pole_boxes.yaml, ../ch5_pole_gbf.yaml, ../ch5_pole_mlp.yaml]
  set:
    - schedule.trials=30
    - schedule.max_steps=2000
    - schedule.stop=[]
    - "metrics=[{name: mean_balance, column: trial_steps, summary: mean}]"
    - expect=[]
    - quick={}
  space:
    agent.modules.ace.lr: {log: [0.02, 5.0]}             # BOXES, GBF: the ACE's β
    agent.modules.ase.lr: {log: [10.0, 100000.0]}        # BOXES, GBF: the ASE's α
    agent.modules.vcode.init.width: {log: [0.1, 0.8]}    # GBF: the critic's fields
    agent.modules.acode.init.width: {log: [0.1, 0.8]}    # GBF: the actor's fields
    agent.modules.critic.lr: {log: [0.02, 2.0]}          # two-layer: the evaluation unit
    agent.modules.actor.lr: {log: [0.01, 3.0]}           # two-layer: the action unit
    agent.modules.vnet.lr: {log: [0.003, 1.0]}           # two-layer: the evaluation network's hidden layer
    agent.modules.anet.lr: {log: [0.003, 1.0]}           # two-layer: the action network's hidden layer
  objective: {metric: mean_balance, summary: mean, direction: maximize}
  settings: 100        # per variant
  runs: 4              # tuning seeds per setting (seed 1994, runs 0-3)
  seed: 1994
  batch: 20
  pruner: none
  startup: 20
  confirm: {runs: 10}  # seed 1983 (the first variant's) for all three: paired, and no setting saw it
