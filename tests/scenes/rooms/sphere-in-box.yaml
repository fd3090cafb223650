# A closed room of emitting diffuse walls (Le = 1 on both sides, reflectance 0.5):
# every pixel is Le / (1 - rho) = 2 exactly (tests/test_exact_rooms.cpp).
# A sphere resting on the floor.
camera: {fov: 70, look_at: {origin: [0.5, 0.2, 0.8], target: [-0.6, -1, -0.6], up: [0, 1, 0]}}
film: {width: 32, height: 32}
materials: {wall: {type: diffuse, reflectance: 0.5}}
render: {max_depth: 1000}
shapes:
  - {name: room, type: cube, material: wall, emission: 1, two_sided: true}
  - {name: ball, type: sphere, center: [-0.3, -0.6, -0.3], radius: 0.4, material: wall, emission: 1, two_sided: true}
