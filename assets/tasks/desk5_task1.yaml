# The paper's task 1 (red, then green, then blue) on the 5-joint desktop arm.
scene: ../scenes/desk5.yaml
horizon: 100
formula: F (red & F (green & F blue))
shaped: {regions: [red, green, blue], ordered: true}
