name: ch5-pole-fuzzy-seeded
about: >-
  Thesis section 4.3 on the chapter-5 pole balancer: the GBF actor/critic of
  ch5_pole_gbf.yaml with its actor seeded from four fuzzy rules on the pole alone
  (scenarios/rules/pole_push.yaml: "if the pole leans or falls right, push right",
  and the same to the left) — the actor's GBF units are the rules' fields (one per
  rule) and the ASE's weights their consequents; the critic is ch5_pole_gbf's,
  unseeded. The sweep has two cells, the seeded agent and ch5_pole_gbf's agent
  unchanged (16 + 16 orthant units, zero ASE weights), on the same seeds. Each run
  first tests the controller with learning off (3 trials of up to 10,000 steps, the
  ASE's noise on: for the zero-weight ASE that is a coin flip at every step, a random
  controller), then trains until a trial balances for 100,000 steps.
seed: 1993
runs: 10
world:
  type: cartpole                # 1983 constants, frictionless, from rest: as ch5_pole_gbf.yaml
  rewards: {failure: -1.0, step: 0.0}
  start: {mode: rest}
agent:
  modules: &seeded
    state: &state                      # Anderson's (1989) scaling: x/2.4 m, ẋ/1.5 m/s, θ/0.2094 rad, θ̇/2.01 rad/s
      type: scale
      inputs: {x: world.state}
      by: [2.4, 1.5, 0.2094, 2.01]
    vcode: &vcode                      # the critic's recoding: ch5_pole_gbf's 16 fixed orthant units
      type: gbf
      units: 16
      learning: none
      inputs: {x: state.out}
      centres: &corners [
        [-0.5, -0.5, -0.5, -0.5], [-0.5, -0.5, -0.5,  0.5], [-0.5, -0.5,  0.5, -0.5], [-0.5, -0.5,  0.5,  0.5],
        [-0.5,  0.5, -0.5, -0.5], [-0.5,  0.5, -0.5,  0.5], [-0.5,  0.5,  0.5, -0.5], [-0.5,  0.5,  0.5,  0.5],
        [ 0.5, -0.5, -0.5, -0.5], [ 0.5, -0.5, -0.5,  0.5], [ 0.5, -0.5,  0.5, -0.5], [ 0.5, -0.5,  0.5,  0.5],
        [ 0.5,  0.5, -0.5, -0.5], [ 0.5,  0.5, -0.5,  0.5], [ 0.5,  0.5,  0.5, -0.5], [ 0.5,  0.5,  0.5,  0.5]]
      init: {width: 0.25}
    acode:                      # the actor's recoding: one fixed unit per rule
      type: gbf
      units: 4
      learning: none
      inputs: {x: state.out}
      init: {rules: rules/pole_push.yaml}
    critic: &critic                     # the ACE of 1983, as ch5_pole_gbf
      type: td_critic
      inputs: {features: vcode.phi, reward: world.reward, done: world.done}
      gamma: 0.95
      lam: 0.8
      lr: 0.2
      trace_kind: exponential
    actor:                      # the ASE of 1983, its weights the rules' consequents (±100)
      type: ase
      inputs: {features: acode.phi, error: critic.td_error}
      lr: 1000.0
      trace: 0.9
      noise: 0.1
      init: {rules: rules/pole_push.yaml}
  commands: {force: actor.push}
schedule:
  max_steps: 100000
  phases:
    - {name: test, trials: 3, max_steps: 10000, learn: false}   # noise on: the unseeded ASE is a coin flip
    - {name: train, trials: 200, stop: [{metric: trial_steps, above: 99999}]}   # balanced for 100,000 steps
metrics:
  - {name: alone, column: trial_steps, phase: test}
  - {name: trials_to_balance, column: trial_steps, summary: trials_to, criterion: 100000, phase: train}
  - {name: balanced, column: trial_steps, summary: max, phase: train}
record:                          # run 0, for the figures
  - {port: acode.centres, runs: [0], phase: train}
  - {port: acode.info, runs: [0], phase: train}
  - {port: actor.weights, runs: [0], phase: train}
sweep:                           # cell 0: seeded (the modules above); cell 1: ch5_pole_gbf's agent
  agent.modules:
    - *seeded
    - &unseeded                  # written out: an alias of a mapping with a merge key (<<) reads its keys twice
      state: *state
      vcode: *vcode
      critic: *critic
      acode: {type: gbf, units: 16, learning: none, inputs: {x: state.out}, centres: *corners, init: {width: 0.25}}
      actor: {type: ase, inputs: {features: acode.phi, error: critic.td_error}, lr: 1000.0, trace: 0.9, noise: 0.1}
expect:   # measured on seed 1993, 10 runs (scenarios/README.md, "Fuzzy seeding"); the bounds leave room below what we saw
  - {metric: alone, rule: "min >= 10000", where: {agent.modules: *seeded},
     thesis: "the rules alone (learning off, noise on) balance: every test trial of every run reached the 10,000-step cap"}
  - {metric: alone, rule: "mean < 50", where: {agent.modules: *unseeded},
     thesis: "the zero-weight ASE is a random controller: 22.3 steps (run means 11.3–31.7)"}
  - {metric: alone, rule: "ratio > 100", where: {agent.modules: *seeded}, versus: {agent.modules: *unseeded},
     thesis: "the seeded controller alone is far better than random: 10,000 / 22.3 = 448"}
  - {metric: balanced, rule: "min >= 100000",
     thesis: "both agents balance the pole for 100,000 steps in every run"}
  - {metric: trials_to_balance, rule: "max <= 1", where: {agent.modules: *seeded},
     thesis: "seeded: no failure before the criterion (the first training trial balances, in every run)"}
  - {metric: trials_to_balance, rule: "ratio < 0.1", where: {agent.modules: *seeded}, versus: {agent.modules: *unseeded},
     thesis: "fewer failures than the unseeded GBF actor/critic: 1 trial vs 14.7 (5–43, median 11); ratio 0.068"}
figures:
  - {kind: learning_curve, metric: trial_steps, log: true, file: balance-time.png,
     title: "balance time per trial: modules[0] seeded, modules[1] ch5_pole_gbf (trials 1–3: learning off)"}
  - {kind: receptive_fields, centres: acode.centres, info: acode.info, weights: actor.weights, dims: [2, 3],
     shade: signed, labels: ["θ / 0.2094 rad", "θ̇ / 2.01 rad/s"], ranges: [[-1.5, 1.5], [-1.5, 1.5]],
     phase: train, file: actor-fields-theta.png,
     title: "actor units on (θ, θ̇) after training: rules (top) and ch5_pole_gbf (bottom), by ASE weight"}
  - {kind: response_map, input: world.state, dims: [2, 3], ranges: [[-0.2094, 0.2094], [-2.0, 2.0]],
     output: actor.push, labels: ["θ (rad)", "θ̇ (rad/s)"], file: learned-force.png,
     title: "push (1 = right) over (θ, θ̇) after training, cart at rest at the centre (run 0)"}
quick:                           # for the tests: 3 runs, every trial capped at 2,000 steps, a 2,000-step criterion
  runs: 3
  schedule.max_steps: 2000
  schedule.phases.0.max_steps: 2000
  schedule.phases.1.trials: 30
  schedule.phases.1.stop.0.above: 1999
  metrics.1.criterion: 2000
  expect:                        # what the short run can claim (measured: 2,000 vs 26.2 steps alone, ratio 76; 1 vs 7, 4, 9 trials)
    - {metric: alone, rule: "ratio > 20", where: {agent.modules: *seeded}, versus: {agent.modules: *unseeded}}
    - {metric: trials_to_balance, rule: "max <= 1", where: {agent.modules: *seeded}}
