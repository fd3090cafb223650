# A closed room of emitting diffuse walls (Le = 1 on both sides, reflectance 0.5):
# every pixel is Le / (1 - rho) = 2 exactly (tests/test_exact_rooms.cpp).
# An L-shaped room (l-room.obj): its re-entrant corner is a convex edge seen from inside.
camera: {fov: 70, look_at: {origin: [-0.6, 0.3, 0.6], target: [0.6, -0.6, -0.6], up: [0, 1, 0]}}
film: {width: 32, height: 32}
materials: {wall: {type: diffuse, reflectance: 0.5}}
render: {max_depth: 1000}
shapes:
  - {name: room, type: obj, file: l-room.obj, material: wall, emission: 1, two_sided: true}
