# expect: 13_even_median_window.yaml:8: key 'group.filters.median_window': the median window must be odd
group:
  name: g
  geometry: {preset: tetrahedral}
  sensors:
    model: ../../../configs/sensors/main_eg1300.yaml
  filters:
    median_window: 4
