about: >-
  The X task's two diagonal bars, coarsely: the X passes through the four
  quarter points of the square's diagonals, and the middles of the four edges
  lie outside it. Consequents are logits of P(output 1) for the Bernoulli unit.
inputs:                        # in the order of the coder's input x = (x, y)
  x:
    range: [0, 1]
    terms:
      left:   {mean: 0.0,  width: 0.15}
      low:    {mean: 0.25, width: 0.1}    # in-terms: as wide as a bar's half-width
      middle: {mean: 0.5,  width: 0.15}
      high:   {mean: 0.75, width: 0.1}
      right:  {mean: 1.0,  width: 0.15}
  y:
    range: [0, 1]
    terms:
      bottom: {mean: 0.0,  width: 0.15}
      low:    {mean: 0.25, width: 0.1}
      middle: {mean: 0.5,  width: 0.15}
      high:   {mean: 0.75, width: 0.1}
      top:    {mean: 1.0,  width: 0.15}
outputs:
  out: {terms: {inside: 2.0, outside: -2.0}}   # P(1) = 0.88 and 0.12
rules:
  - if x is low and y is low then out is inside       # the bar from (0, 0) to (1, 1)
  - if x is high and y is high then out is inside
  - if x is low and y is high then out is inside      # the bar from (0, 1) to (1, 0)
  - if x is high and y is low then out is inside
  - if x is middle and y is bottom then out is outside  # between the arms
  - if x is middle and y is top then out is outside
  - if x is left and y is middle then out is outside
  - if x is right and y is middle then out is outside
