# expect: 01_malformed_yaml.yaml:5: malformed YAML
group:
  name: broken
  geometry: {preset: tetrahedral
  sensors:
    model: x.yaml
