# The regression queue: the Cornell boxes and the scattering scenes, each to a
# target, compared with the Mitsuba 3 references in tests/references:
#     build/renderer/spbpm batch configs/regression.yaml --check
# fails (exit status 5) when a render strays from its reference by more than
# both images' errors allow (docs/scene-format.md, "Batch queues"). About 8
# minutes on two cores; configs/regression-quick.yaml is the short version CI runs.
output_dir: ../renders/regression
defaults: {time_limit: 600, method: semisync}
jobs:
  - {name: cornell-box, scene: ../scenes/cornell-box/scene.yaml, accuracy: 0.03,
     reference: ../tests/references/cornell-box.exr}
  - {name: cornell-caustics, scene: ../scenes/cornell-caustics/scene.yaml, accuracy: 0.03,
     reference: ../tests/references/cornell-caustics.exr}
  - {name: fog-box, scene: ../scenes/fog-box/scene.yaml, accuracy: 0.04,
     reference: ../tests/references/fog-box.exr}
  - {name: smoke, scene: ../scenes/smoke/scene.yaml, accuracy: 0.03,
     reference: ../tests/references/smoke.exr}
