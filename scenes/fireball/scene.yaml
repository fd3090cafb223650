# A fireball in a room: the box of scenes/cornell-box (its walls and camera)
# without its lamp, lit only by an explosion-like ball of hot soot. The ball is
# fireball.vdb, made by `spbpm-make-sparse scenes/fireball/fireball.vdb --kind
# fireball` (media/tools/make_sparse.cpp): a density grid of soot and a
# temperature grid in kelvin (a core up to about 2700 K), 64^3 voxels filling
# [-0.5, 0.5]^3. The medium emits sigma_a Le, Le the blackbody radiance of the
# temperature (docs/scene-format.md, media): the glowing core lights the walls
# through the soot around it, and its light scatters in the soot.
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
  bounds: {type: null}

media:
  fire:
    type: vdb
    file: fireball.vdb
    grid: density
    sigma_t: 2
    albedo: 0.6
    phase: {type: hg, g: 0.2}
    temperature_grid: temperature
    emission_scale: 0.15
    transform: [{translate: [0, 0.05, 0]}, {scale: 1.2}]

shapes:
  # Walls: unit rectangles ([-1,1]^2 in z = 0, front +z) turned to face inwards.
  - {name: floor,      type: rectangle, material: white, transform: [{translate: [0, -1, 0]}, {rotate: {axis: [1, 0, 0], angle: -90}}]}
  - {name: ceiling,    type: rectangle, material: white, transform: [{translate: [0, 1, 0]}, {rotate: {axis: [1, 0, 0], angle: 90}}]}
  - {name: back,       type: rectangle, material: white, transform: [{translate: [0, 0, -1]}]}
  - {name: green-wall, type: rectangle, material: green, transform: [{translate: [1, 0, 0]}, {rotate: {axis: [0, 1, 0], angle: -90}}]}
  - {name: red-wall,   type: rectangle, material: red,   transform: [{translate: [-1, 0, 0]}, {rotate: {axis: [0, 1, 0], angle: 90}}]}

  # The fire's boundary: the grid's box [-0.6, 0.6]^3 (moved up by 0.05), a little larger.
  - {name: fire-bounds, type: cube, material: bounds, interior: fire, transform: [{translate: [0, 0.05, 0]}, {scale: 0.62}]}

render:
  max_depth: 64
  seed: 1
