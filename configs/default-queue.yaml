# The default queue: the project's five scenes, each to a moderate accuracy, in
# a few minutes on two cores. `bash scripts/run-default.sh` runs it; the renders
# and report.html land in renders/default/.
output_dir: ../renders/default
defaults: {accuracy: 0.035, time_limit: 150, method: semisync}
jobs:
  - {name: cornell-box, scene: ../scenes/cornell-box/scene.yaml}
  - {name: cornell-caustics, scene: ../scenes/cornell-caustics/scene.yaml}
  - {name: fog-box, scene: ../scenes/fog-box/scene.yaml, accuracy: 0.05}
  - {name: smoke, scene: ../scenes/smoke/scene.yaml, accuracy: 0.04}
  - {name: fireball, scene: ../scenes/fireball/scene.yaml, accuracy: 0.05}
