name: ch5-pole-gym
about: >-
  The GBF actor/critic of ch5_pole_gbf.yaml, unchanged, on Gymnasium's CartPole-v1
  (the same dynamics, frictionless; episodes start from a small random state and are
  truncated at 500 steps). The 1983 failure signal replaces Gymnasium's +1 per step.
  A run ends when 20 successive episodes last the full 500 steps. Needs the extra
  animat[gym].
seed: 1993
runs: 10
world:
  type: gymnasium
  id: CartPole-v1
  rewards: {terminated: -1.0, step: 0.0}   # the critic learns from failures, as in 1983
agent:
  modules:
    state:                      # Anderson's (1989) scaling: x/2.4 m, ẋ/1.5 m/s, θ/0.2094 rad, θ̇/2.01 rad/s
      type: scale
      inputs: {x: world.obs}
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
    critic:                     # the ACE of 1983 on the critic's units
      type: td_critic
      inputs: {features: vcode.phi, reward: world.reward, done: world.done}
      gamma: 0.95
      lam: 0.8
      lr: 0.2                   # ours (0.5, the 1983 β, gave 7/10 at width 0.5; 0.2 gave 7/10 too, faster)
      trace_kind: exponential
    actor:                      # the ASE of 1983 on the actor's units
      type: ase
      inputs: {features: acode.phi, error: critic.td_error}
      lr: 1000.0                # α as 1983
      trace: 0.9                # δ as 1983
      noise: 0.1                # ours: α/σ = 10⁴ was best of 10³, 10⁴, 10⁵ (only the ratio matters)
  commands: {action: actor.push}     # Discrete(2): 1 pushes right
schedule:
  trials: 300
  max_steps: 500
  stop: [{metric: trial_steps, above: 499, for_trials: 20}]
metrics:
  - {name: trials_to_500, column: trial_steps, summary: trials_to, criterion: 500}
  - {name: steps_to_500, column: trial_steps, summary: steps_to, criterion: 500}
  - {name: balanced, column: trial_steps, summary: max}
expect:   # measured on seed 1993 (10 runs): a 500-step episode in every run after 4–11 episodes (median 7),
          # 589–1,867 environment steps (median 754); 20 full episodes in a row by episode 33–121
  - {metric: balanced, rule: "min >= 500",
     thesis: "the chapter-5 GBF actor/critic, unchanged, balances Gymnasium's CartPole-v1 in every seed"}
  - {metric: trials_to_500, rule: "median <= 15"}
  - {metric: steps_to_500, rule: "max <= 5000"}
figures:
  - {kind: learning_curve, metric: trial_steps, file: episode-length.png,
     title: "GBF actor/critic on CartPole-v1: episode length (mean ± sd over runs)"}
quick:                            # for the tests
  runs: 2
  schedule.trials: 15
