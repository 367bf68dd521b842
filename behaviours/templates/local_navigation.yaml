about: >-
  Adaptive local navigation (thesis chapter 6; Prescott & Mayhew 1992): depth
  readings from a range finder, coded by a CMAC, feed a TD(λ) critic and a
  Williams Gaussian action unit that sets the turn rate; a collision
  (world.reward) is the punishment. Exports a unicycle command [v, ω] and the
  actor's confidence, for a priority or blend arbiter (a reflex above it, a
  way-finder beside it). The defaults are those of scenarios/ch6_local_navigation.yaml.
params:
  angles: {default: [-45, 0, 45], about: "ray angles to the heading (degrees)"}
  range: {default: 1.5, about: "longest range reading (m)"}
  noise: {default: 0.0, about: "sd of the range noise (m)"}
  tilings: {default: 8, about: "CMAC tilings"}
  tiles: {default: 4, about: "CMAC tiles per depth reading"}
  gamma: {default: 0.95, about: "critic discount γ"}
  lam: {default: 0.7, about: "critic trace decay λ"}
  lr_critic: {default: 0.2, about: "critic learning rate"}
  lr_mean: {default: 0.5, about: "actor mean learning rate"}
  lr_sigma: {default: 0.05, about: "actor σ learning rate"}
  trace: {default: 0.7, about: "actor trace decay"}
  sigma: {default: {init: 0.8, min: 0.05, max: 2.0}, about: "the actor's σ: init, min, max"}
  cruise: {default: 0.4, about: "forward speed (m/s)"}
  max_speed: {default: 0.5, about: "highest forward speed (m/s)"}
  max_turn: {default: 2.0, about: "largest turn rate (rad/s)"}
modules:
  eyes: {type: range_finder, angles: $angles, range: $range, noise: $noise}
  code: {type: cmac, inputs: {x: eyes.depth}, tilings: $tilings, tiles: $tiles, low: 0.0, high: 1.0}
  critic:
    type: td_critic
    inputs: {features: code.out, reward: world.reward, done: world.done}
    gamma: $gamma
    lam: $lam
    lr: $lr_critic
  actor:
    type: gaussian_actor
    inputs: {features: code.out, error: critic.td_error}
    actions: 1
    lr_mean: $lr_mean
    lr_sigma: $lr_sigma
    trace: $trace
    sigma: $sigma
  steer:
    type: unicycle
    inputs: {u: actor.action, sigma: actor.sigma}
    cruise: $cruise
    max_speed: $max_speed
    max_turn: $max_turn
exports:
  command: steer.out
  confidence: steer.confidence
  depth: eyes.depth
  value: critic.value
  turn: actor.mu
