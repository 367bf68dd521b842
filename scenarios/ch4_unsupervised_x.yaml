name: ch4-unsupervised-x
about: >-
  Thesis section 4.2, fig. 4.7 — four GBF units with adaptive covariance (eq.
  4.2.9) against four adaptive-variance units (eq. 4.2.6), fitted to points
  around an X for 6,000 inputs: the GBF units align with the bars and
  reconstruct the input with about half the mean squared error (0.0075 vs 0.014).
seed: 47
runs: 10
world:
  type: sampler
  sampling: data
  dataset: {x_shape: {noise: 0.02}}        # ours: noise sd of the points around the diagonals
agent:
  modules:
    code:
      type: gbf
      inputs: {x: world.x, done: world.done}
      units: 4
      learning: adaptive_covariance         # swept: adaptive_covariance (GBF), adaptive_variance
      init: {centre: 0.5, spread: 0.05, width: 0.1}
      lr_centre: {linear: [0.0005, 0.0], over: 6000}   # ours, the same for both
      lr_shape: {linear: [0.2, 0.0], over: 6000}
      reconstruction: principal_axis      # ours: each unit as a local 1-D coordinate system
schedule:
  max_steps: 1
  phases:
    - {name: train, trials: 6000}
    - {name: after, trials: 2000, learn: false}
metrics:
  - {name: mse, port: code.recon_error, phase: after, summary: mean}   # |x − x̂|², mean over 2,000 points
record:
  - {port: world.x, every: trial}
  - code.centres
  - code.info
sweep:
  agent.modules.code.learning: [adaptive_covariance, adaptive_variance]
expect:
  # measured: 8.5 (GBF 0.00078, variance only 0.0066; sd 0.0003 each over 10 runs); the thesis reports 1.9
  - {metric: mse, rule: "ratio in [6, 11]", where: {agent.modules.code.learning: adaptive_variance},
     versus: {agent.modules.code.learning: adaptive_covariance},
     thesis: "mse 0.014 (variance only) vs 0.0075 (GBF): about twice (our measure differs: README)"}
figures:
  - {kind: receptive_fields, centres: code.centres, info: code.info, points: world.x, phase: train, at: [5999],
     file: fields.png, title: "Four GBF units (top) and four adaptive-variance units (bottom) on an X (fig. 4.7)"}
quick:                                    # a smoke run: the GBF units still fit the X far better than the
  runs: 3                                 # axis-aligned ones (measured ratio 15.4; 8.5 in full)
  expect.0.rule: "ratio > 4"
