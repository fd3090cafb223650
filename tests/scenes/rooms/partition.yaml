# A closed room of emitting diffuse walls (Le = 1 on both sides, reflectance 0.5):
# every pixel is Le / (1 - rho) = 2 exactly (tests/test_exact_rooms.cpp).
# A thin two-sided partition standing on the floor, lit from both sides.
camera: {fov: 70, look_at: {origin: [0.5, 0.2, 0.8], target: [-0.6, -1, -0.6], up: [0, 1, 0]}}
film: {width: 32, height: 32}
materials: {wall: {type: diffuse, reflectance: 0.5}}
render: {max_depth: 1000}
shapes:
  - {name: room, type: cube, material: wall, emission: 1, two_sided: true}
  - {name: partition, type: rectangle, material: wall, emission: 1, two_sided: true, transform: [{translate: [0, -0.5, -0.3]}, {scale: [0.6, 0.5, 1]}]}
