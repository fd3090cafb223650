# The Cornell box of scenes/cornell-box (same walls, light and camera), with a
# smooth glass sphere and a mirror sphere instead of the two boxes. Both spheres
# rest on the floor; the glass sphere focuses the light into a bright caustic
# on the floor beneath it (specular-diffuse-specular light paths).
# Follows docs/scene-format.md.
# Reference image: tests/references/cornell-caustics.exr (see bench/references/).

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
  mirror: {type: conductor, reflectance: 0.95}

shapes:
  # Walls: unit rectangles ([-1,1]^2 in z = 0, front +z) turned to face inwards.
  - {name: floor,      type: rectangle, material: white, transform: [{translate: [0, -1, 0]}, {rotate: {axis: [1, 0, 0], angle: -90}}]}
  - {name: ceiling,    type: rectangle, material: white, transform: [{translate: [0, 1, 0]}, {rotate: {axis: [1, 0, 0], angle: 90}}]}
  - {name: back,       type: rectangle, material: white, transform: [{translate: [0, 0, -1]}]}
  - {name: green-wall, type: rectangle, material: green, transform: [{translate: [1, 0, 0]}, {rotate: {axis: [0, 1, 0], angle: -90}}]}
  - {name: red-wall,   type: rectangle, material: red,   transform: [{translate: [-1, 0, 0]}, {rotate: {axis: [0, 1, 0], angle: 90}}]}

  # The light, as in the Cornell box.
  - name: light
    type: rectangle
    material: white
    transform: [{translate: [0, 0.99, 0.01]}, {rotate: {axis: [1, 0, 0], angle: 90}}, {scale: [0.23, 0.19, 0.19]}]
    emission: [18.387, 13.9873, 6.75357]

  # Glass sphere front left, mirror sphere back right; both touch the floor.
  - {name: glass-sphere,  type: sphere, center: [-0.42, -0.65, 0.25],  radius: 0.35, material: glass}
  - {name: mirror-sphere, type: sphere, center: [0.45, -0.65, -0.35], radius: 0.35, material: mirror}

render:
  max_depth: 64
  seed: 1
