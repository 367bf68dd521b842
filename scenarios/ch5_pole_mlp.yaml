name: ch5-pole-mlp
about: >-
  Anderson (1989), the comparison of thesis chapter 5 — the pole balancer learned by
  two-layer networks: an evaluation network (5 logistic hidden units and a linear TD
  output) and an action network (5 hidden units and a logistic output that pushes right
  with probability p), each hidden layer trained by backpropagating its output unit's
  rule. A run ends when a trial balances for 100,000 steps.
seed: 1989
runs: 10
world:
  type: cartpole                # 1983 constants, frictionless, as ch5_pole_boxes.yaml
  rewards: {failure: -1.0, step: 0.0}
  start: {mode: rest}
agent:
  modules:
    state:                      # Anderson's scaling (docs/literature.md): 2.4 m, 1.5 m/s, 0.2094 rad, 2.01 rad/s
      type: scale
      inputs: {x: world.state}
      by: [2.4, 1.5, 0.2094, 2.01]
    vnet:                       # the evaluation network's hidden layer, trained through V = v·φ
      type: mlp
      units: 5
      inputs: {x: state.out, credit: prev(critic.weights), error: prev(critic.td_error)}
      lr: 0.05                  # ours
      trace: 0.8                # ours: the critic's λ
    anet:                       # the action network's hidden layer, trained through ln π
      type: mlp
      units: 5
      inputs: {x: state.out, credit: prev(actor.credit), error: prev(critic.td_error)}
      lr: 0.2                   # ours
      trace: 0.9                # ours: the actor's trace
    critic:
      type: td_critic
      inputs: {features: vnet.phi, reward: world.reward, done: world.done}
      gamma: 0.9                # Anderson 1989 (ours otherwise)
      lam: 0.8
      lr: 0.2
      trace_kind: exponential
    actor:                      # logistic output unit: P(push right) = σ(w·φ), REINFORCE with a trace
      type: bernoulli_actor
      inputs: {features: anet.phi, error: critic.td_error}
      lr: 0.3                   # ours: 1.0 left 3 of 10 runs stuck pushing one way (p saturated, no gradient)
      trace: 0.9
  commands: {force: actor.action}
schedule:
  trials: 1000
  max_steps: 100000
  stop: [{metric: trial_steps, above: 99999}]       # balanced for 100,000 steps
metrics:
  - {name: trials_to_balance, column: trial_steps, summary: trials_to, criterion: 100000}
  - {name: steps_to_balance, column: trial_steps, summary: steps_to, criterion: 100000}
  - {name: balanced, column: trial_steps, summary: max}
expect:   # measured on seed 1989 (10 runs): 8 of 10 balanced 100,000 steps, after 228–388 trials (median 280.5);
          # 2 runs had not within 1,000 trials (best 4,893 and 1,272 steps)
  - {metric: trials_to_balance, rule: "median <= 400",
     thesis: "Anderson 1989: two-layer networks learn the task, more slowly than BOXES (docs/literature.md; his numbers are not ours)"}
  - {metric: balanced, rule: "median >= 100000"}
figures:
  - {kind: learning_curve, metric: trial_steps, log: true, file: balance-time.png,
     title: "two-layer networks (5 + 5 hidden units): balance time per trial (mean ± sd over runs)"}
  - {kind: response_map, input: world.state, dims: [2, 3], ranges: [[-0.2094, 0.2094], [-2.0, 2.0]],
     output: actor.p, run: 1, labels: ["θ (rad)", "θ̇ (rad/s)"], file: learned-force.png,
     title: "P(push right) over (θ, θ̇), cart at rest at the centre (run 1)"}
quick:                            # for the tests: a 2,000-step criterion
  runs: 4
  expect.1.rule: "max >= 2000"      # 4 runs: runs 1 and 3 reach 2,000 steps (after 227 and 277 trials), 0 and 2 not
  schedule.trials: 400
  schedule.max_steps: 2000
  schedule.stop.0.above: 1999
  metrics.0.criterion: 2000
  metrics.1.criterion: 2000
