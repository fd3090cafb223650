# The short regression queue CI runs (ctest: regression_quick): the scenes of
# configs/regression.yaml to looser targets, about a minute and a half on two
# cores, checked against the same references with --check.
output_dir: ../renders/regression-quick
defaults: {time_limit: 300, method: semisync}
jobs:
  - {name: cornell-box, scene: ../scenes/cornell-box/scene.yaml, accuracy: 0.06,
     reference: ../tests/references/cornell-box.exr}
  - {name: cornell-caustics, scene: ../scenes/cornell-caustics/scene.yaml, accuracy: 0.06,
     reference: ../tests/references/cornell-caustics.exr}
  - {name: fog-box, scene: ../scenes/fog-box/scene.yaml, accuracy: 0.08,
     reference: ../tests/references/fog-box.exr}
  - {name: smoke, scene: ../scenes/smoke/scene.yaml, accuracy: 0.08,
     reference: ../tests/references/smoke.exr}
