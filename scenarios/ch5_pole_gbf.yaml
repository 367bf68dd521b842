name: ch5-pole-gbf
about: >-
  Thesis chapter 5 — the pole balancer learned by a GBF actor/critic with separate
  recodings for actor and critic: 16 Gaussian units each (one per orthant of the
  scaled state), an ASE actor and a TD critic on the units' normalised activations.
  The claim: networks with few units learn the task in a reasonable number of
  trials, in the range of BOXES (ch5_pole_boxes.yaml) with far fewer parameters than
  162 boxes. A run ends when a trial balances for 100,000 steps.
seed: 1993
runs: 10
world:
  type: cartpole                # 1983 constants, frictionless, as ch5_pole_boxes.yaml
  rewards: {failure: -1.0, step: 0.0}
  start: {mode: rest}
agent:
  modules:
    state:                      # Anderson's (1989) scaling: x/2.4 m, ẋ/1.5 m/s, θ/0.2094 rad, θ̇/2.01 rad/s
      type: scale
      inputs: {x: world.state}
      by: [2.4, 1.5, 0.2094, 2.01]
    vcode:                      # the critic's recoding
      type: gbf
      units: 16
      learning: none            # fixed fields (see the note in scenarios/README.md on adapting them)
      inputs: {x: state.out}
      centres: &corners [        # ours: one unit per orthant, at ±0.5 of the scaled state
        [-0.5, -0.5, -0.5, -0.5],
        [-0.5, -0.5, -0.5,  0.5],
        [-0.5, -0.5,  0.5, -0.5],
        [-0.5, -0.5,  0.5,  0.5],
        [-0.5,  0.5, -0.5, -0.5],
        [-0.5,  0.5, -0.5,  0.5],
        [-0.5,  0.5,  0.5, -0.5],
        [-0.5,  0.5,  0.5,  0.5],
        [ 0.5, -0.5, -0.5, -0.5],
        [ 0.5, -0.5, -0.5,  0.5],
        [ 0.5, -0.5,  0.5, -0.5],
        [ 0.5, -0.5,  0.5,  0.5],
        [ 0.5,  0.5, -0.5, -0.5],
        [ 0.5,  0.5, -0.5,  0.5],
        [ 0.5,  0.5,  0.5, -0.5],
        [ 0.5,  0.5,  0.5,  0.5]]
      init: {width: 0.25}      # ours: H = I/0.25²; measured 0.5 → 7/10 runs, 0.35 → 9/10, 0.25 → 10/10 (10k steps)
    acode:                      # the actor's recoding: the same layout, its own units
      type: gbf
      units: 16
      learning: none
      inputs: {x: state.out}
      centres: *corners
      init: {width: 0.25}
    ace:                        # the ACE of 1983 on the critic's units (named as in ch5_pole_boxes)
      type: td_critic
      inputs: {features: vcode.phi, reward: world.reward, done: world.done}
      gamma: 0.95
      lam: 0.8
      lr: 0.2                   # ours (0.5, the 1983 β, gave 7/10 at width 0.5; 0.2 gave 7/10 too, faster)
      trace_kind: exponential
    ase:                        # the ASE of 1983 on the actor's units
      type: ase
      inputs: {features: acode.phi, error: ace.td_error}
      lr: 1000.0                # α as 1983
      trace: 0.9                # δ as 1983
      noise: 0.1                # ours: α/σ = 10⁴ was best of 10³, 10⁴, 10⁵ (only the ratio matters)
  commands: {force: ase.push}
schedule:
  trials: 200
  max_steps: 100000
  stop: [{metric: trial_steps, above: 99999}]       # balanced for 100,000 steps
metrics:
  - {name: trials_to_balance, column: trial_steps, summary: trials_to, criterion: 100000}
  - {name: steps_to_balance, column: trial_steps, summary: steps_to, criterion: 100000}
  - {name: balanced, column: trial_steps, summary: max}
record:                          # run 0, for the figures
  - {port: acode.centres, runs: [0]}
  - {port: acode.info, runs: [0]}
  - {port: ase.weights, runs: [0]}
expect:   # measured on seed 1993 (10 runs): every run balanced 100,000 steps, after 10–53 trials (median 13)
  - {metric: balanced, rule: "min >= 100000",
     thesis: "small GBF networks learn to balance the pole (thesis ch. 5): in every seed"}
  - {metric: trials_to_balance, rule: "median <= 40",
     thesis: "in a reasonable number of trials, in the range of BOXES (ch5_pole_boxes: 8 of 10 runs, after 64–146)"}
figures:
  - {kind: learning_curve, metric: trial_steps, log: true, file: balance-time.png,
     title: "GBF actor/critic (16 + 16 units): balance time per trial (mean ± sd over runs)"}
  - {kind: receptive_fields, centres: acode.centres, info: acode.info, weights: ase.weights, dims: [2, 3],
     shade: signed, labels: ["θ / 0.2094 rad", "θ̇ / 2.01 rad/s"], file: actor-fields-theta.png,
     title: "actor units on (θ, θ̇): 1-sd fields, shaded and labelled by the ASE weight (red pushes right)"}
  - {kind: receptive_fields, centres: acode.centres, info: acode.info, weights: ase.weights, dims: [0, 1],
     shade: signed, labels: ["x / 2.4 m", "ẋ / 1.5 m/s"], file: actor-fields-x.png,
     title: "actor units on (x, ẋ): 1-sd fields, shaded and labelled by the ASE weight (red pushes right)"}
  - {kind: response_map, input: world.state, dims: [2, 3], ranges: [[-0.2094, 0.2094], [-2.0, 2.0]],
     output: ase.activation, labels: ["θ (rad)", "θ̇ (rad/s)"], file: learned-force.png,
     title: "the ASE's w·φ over (θ, θ̇) — push right where > 0 — cart at rest at the centre (run 0)"}
quick:                           # for the tests: 3 runs, a 2,000-step criterion
  runs: 3
  expect.0.rule: "min >= 2000"     # every run balances for the shorter criterion (measured: after 6–10 trials)
  schedule.trials: 30
  schedule.max_steps: 2000
  schedule.stop.0.above: 1999
  metrics.0.criterion: 2000
  metrics.1.criterion: 2000
