# Red, then green, without ever touching the hazard box between them.
scene: ../scenes/hazard.yaml
horizon: 100
formula: "!hazard U (red & (!hazard U green))"
shaped: {regions: [red, green], ordered: true}
