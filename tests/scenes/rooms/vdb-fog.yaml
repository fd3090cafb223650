# A closed room of emitting diffuse walls (Le = 1 on both sides, reflectance 0.5):
# every pixel is Le / (1 - rho) = 2 exactly (tests/test_exact_rooms.cpp).
# The smoke of scenes/smoke (an OpenVDB grid) with albedo 1.
camera: {fov: 70, look_at: {origin: [0.5, 0.2, 0.8], target: [-0.6, -1, -0.6], up: [0, 1, 0]}}
film: {width: 32, height: 32}
materials: {wall: {type: diffuse, reflectance: 0.5}, nothing: {type: null}}
render: {max_depth: 1000}
media: {smoke: {type: vdb, file: ../../../scenes/smoke/smoke.vdb, grid: density, scale: 8.0, albedo: 1, phase: {type: hg, g: 0.4}}}
shapes:
  - {name: room, type: cube, material: wall, emission: 1, two_sided: true}
  - {name: smoke-bounds, type: cube, material: nothing, interior: smoke, transform: [{translate: [0, 0.25, 0]}, {scale: [0.8, 0.45, 0.75]}]}
