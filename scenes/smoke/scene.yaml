# The Cornell box of scenes/cornell-box (same walls, light and camera) with a
# cloud of smoke under the light and a glass sphere on the floor below it: the
# light that passes through the smoke, and the light it scatters, focus through
# the sphere into a caustic on the floor. The smoke is the OpenVDB grid of
# smoke.vdb, made by `spbpm-make-smoke scenes/smoke/smoke.vdb` (CMake target
# spbpm-make-smoke, media/tools/make_smoke.cpp): density in [0, 1] over voxel
# centres filling [-0.7, 0.7] x [-0.15, 0.65] x [-0.7, 0.7], zero on that box's
# faces. Its null-material boundary cube holds the whole cloud and lies strictly
# inside the walls, below the light and above the sphere.
# Follows docs/scene-format.md.

camera:
  type: perspective
  fov: 39.3077
  fov_axis: smaller
  look_at: {origin: [0, 0, 3.9], target: [0, 0, 0], up: [0, 1, 0]}

film:
  width: 256
  height: 256

materials:
  white:  {type: diffuse, reflectance: [0.885809, 0.698859, 0.666422]}
  green:  {type: diffuse, reflectance: [0.105421, 0.37798, 0.076425]}
  red:    {type: diffuse, reflectance: [0.570068, 0.0430135, 0.0443706]}
  glass:  {type: dielectric, ior: 1.5}
  bounds: {type: null}

media:
  smoke: {type: vdb, file: smoke.vdb, grid: density, scale: 8.0, albedo: 0.9, phase: {type: hg, g: 0.4}}

shapes:
  # Walls: unit rectangles ([-1,1]^2 in z = 0, front +z) turned to face inwards.
  - {name: floor,      type: rectangle, material: white, transform: [{translate: [0, -1, 0]}, {rotate: {axis: [1, 0, 0], angle: -90}}]}
  - {name: ceiling,    type: rectangle, material: white, transform: [{translate: [0, 1, 0]}, {rotate: {axis: [1, 0, 0], angle: 90}}]}
  - {name: back,       type: rectangle, material: white, transform: [{translate: [0, 0, -1]}]}
  - {name: green-wall, type: rectangle, material: green, transform: [{translate: [1, 0, 0]}, {rotate: {axis: [0, 1, 0], angle: -90}}]}
  - {name: red-wall,   type: rectangle, material: red,   transform: [{translate: [-1, 0, 0]}, {rotate: {axis: [0, 1, 0], angle: 90}}]}

  # The light: a 0.46 x 0.38 rectangle at y = 0.99 facing down; it also
  # reflects like the white walls.
  - name: light
    type: rectangle
    material: white
    transform: [{translate: [0, 0.99, 0.01]}, {rotate: {axis: [1, 0, 0], angle: 90}}, {scale: [0.23, 0.19, 0.19]}]
    emission: [18.387, 13.9873, 6.75357]

  # The smoke's boundary: the unit cube [-1,1]^3 made [-0.8, 0.8] x [-0.2, 0.7] x [-0.8, 0.8].
  - {name: smoke-bounds, type: cube, material: bounds, interior: smoke, transform: [{translate: [0, 0.25, 0]}, {scale: [0.8, 0.45, 0.8]}]}

  # The glass sphere below the cloud (top at y = -0.3), touching the floor.
  - {type: sphere, center: [0.25, -0.65, 0.15], radius: 0.35, material: glass}

render:
  max_depth: 64
  seed: 1
