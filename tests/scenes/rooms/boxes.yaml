# A closed room of emitting diffuse walls (Le = 1 on both sides, reflectance 0.5):
# every pixel is Le / (1 - rho) = 2 exactly (tests/test_exact_rooms.cpp).
# A box standing on the floor against a wall, and one floating.
camera: {fov: 70, look_at: {origin: [0.5, 0.2, 0.8], target: [-0.6, -1, -0.6], up: [0, 1, 0]}}
film: {width: 32, height: 32}
materials: {wall: {type: diffuse, reflectance: 0.5}}
render: {max_depth: 1000}
shapes:
  - {name: room, type: cube, material: wall, emission: 1, two_sided: true}
  - {name: standing, type: cube, material: wall, emission: 1, two_sided: true, transform: [{translate: [-0.6, -0.75, -0.6]}, {scale: 0.25}]}
  - {name: floating, type: cube, material: wall, emission: 1, two_sided: true, transform: [{translate: [0, -0.3, -0.2]}, {rotate: {axis: [0, 1, 0], angle: 30}}, {scale: 0.15}]}
