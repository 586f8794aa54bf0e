# The point robot: the orb and the crate in the air, and red on the table
# followed by green and blue; in any interleaving.
scene: ../scenes/five_point.yaml
horizon: 200
formula: F orb & F crate & F (red & F green & F blue)
