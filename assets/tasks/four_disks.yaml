# Four disks in order: red, green, blue, then yellow (the scene's fourth disk).
scene: ../scenes/four_disks.yaml
horizon: 100
formula: F (red & F (green & F (blue & F yellow)))
shaped: {regions: [red, green, blue, yellow], ordered: true}
