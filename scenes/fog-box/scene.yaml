# The Cornell box filled with fog: the box of scenes/cornell-box/ with a
# homogeneous, forward-scattering medium inside a null-material cube just inside
# the walls (not coincident with them, so no wall and boundary share a plane).
# The camera sits outside, in vacuum; the light is inside the fog.
# Reference image: tests/references/fog-box.exr (see bench/references/).
camera:
  type: perspective
  fov: 39.3077
  fov_axis: smaller
  look_at: {origin: [0, 0, 3.9], target: [0, 0, 0], up: [0, 1, 0]}

film:
  width: 256
  height: 256

materials:
  white: {type: diffuse, reflectance: [0.885809, 0.698859, 0.666422]}
  green: {type: diffuse, reflectance: [0.105421, 0.37798, 0.076425]}
  red:   {type: diffuse, reflectance: [0.570068, 0.0430135, 0.0443706]}
  bounds: {type: null}

media:
  fog: {type: homogeneous, sigma_t: [0.8, 0.8, 0.8], albedo: 0.85, phase: {type: hg, g: 0.3}}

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

  # The two boxes: unit cubes [-1,1]^3.
  - {name: small-box, type: cube, material: white, transform: [{translate: [0.335, -0.7, 0.38]}, {rotate: {axis: [0, 1, 0], angle: -17}}, {scale: 0.3}]}
  - {name: large-box, type: cube, material: white, transform: [{translate: [-0.33, -0.4, -0.28]}, {rotate: {axis: [0, 1, 0], angle: 18.25}}, {scale: [0.3, 0.61, 0.3]}]}

  # The fog's boundary: the inside of the box, 0.2 % smaller than the walls.
  - {name: fog-bounds, type: cube, material: bounds, interior: fog, transform: [{scale: 0.998}]}

render:
  max_depth: 64
  seed: 1
