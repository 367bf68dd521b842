about: >-
  The pole balancer in four rules, on the pole alone: if the pole leans or falls
  to one side, push the cart to that side (under it). The inputs are the scaled
  cart-pole state of ch5_pole_gbf.yaml; the cart's position and velocity are named
  by no rule (their term is 'any'). The consequent is the ASE's weight: its sign
  is the push.
inputs:                            # in the order of the actor coder's x = state.out
  position:                        # x / 2.4 m
    range: [-1, 1]
    terms: {left: {mean: -0.5, width: 0.5}, right: {mean: 0.5, width: 0.5}}
  velocity:                        # ẋ / 1.5 m/s
    range: [-1, 1]
    terms: {left: {mean: -0.5, width: 0.5}, right: {mean: 0.5, width: 0.5}}
  angle:                           # θ / 0.2094 rad (positive: the pole leans right)
    range: [-1, 1]
    terms: {left: {mean: -0.5, width: 0.5}, right: {mean: 0.5, width: 0.5}}
  spin:                            # θ̇ / 2.01 rad/s (positive: the pole falls right)
    range: [-1, 1]
    terms: {falling_left: {mean: -0.5, width: 0.5}, falling_right: {mean: 0.5, width: 0.5}}
outputs:
  # ±100: the scale of the weights the unseeded ASE learns (ch5_pole_gbf, run 0: |w| from
  # under 1 to 823), far above its noise σ = 0.1. With ±1 the rules alone balanced only
  # 666–3,677 steps (σ flips the push near the boundary) and α = 1000 overwrote them at the
  # first failure: no run balanced 100,000 steps in 200 trials (measured, seed 1993).
  push: {range: [-100, 100], terms: {right: 100.0, left: -100.0}}
rules:
  - if angle is right then push is right
  - if angle is left then push is left
  - if spin is falling_right then push is right
  - if spin is falling_left then push is left
