# Chapter 4, the X task: the full-covariance, variance-only and priors variants tuned with the same
# space (lr_scale only where the variant has priors), the same budget and the same seeds, each
# confirmed on 10 fresh runs (seed 1993, the scenarios' own seed). Run:
#   animat tune scenarios/tune/ch4_x_task.yaml
# What was run, and what it found: scenarios/README.md (chapter 4) and docs/tuning.md.
name: ch4-x-task-tuning
tune:
  variants: [../ch4_x_task.yaml, ../ch4_x_task_variance_only.yaml, ../ch4_x_task_priors.yaml]
  space:                                            # a schedule's start value; it still anneals to 0
    agent.modules.code.lr_centre: {log: [0.0003, 0.1]}
    agent.modules.code.lr_shape: {log: [0.003, 3.0]}
    agent.modules.code.lr_scale: {log: [0.001, 1.0]}  # priors only
    agent.modules.code.spring: {log: [0.005, 3.0]}
    agent.modules.code.spring_range: {log: [0.02, 0.5]}
    agent.modules.code.init.width: {log: [0.03, 0.6]}
    agent.modules.critic.lr: {log: [0.01, 2.0]}
    agent.modules.out.lr: {log: [0.05, 20.0]}
  objective: {metric: score, summary: mean, direction: maximize, where: {agent.modules.code.units: 8}}
  settings: 100        # per variant
  runs: 4              # tuning seeds per setting (seed 1994, runs 0-3)
  batch: 20            # settings evaluated together, 80 rows of one batch: about 10x cheaper per setting
  pruner: none
  startup: 20          # the first batch is random (with the file's own setting as its first), then TPE
  confirm: {runs: 10, seed: 1993}
