# A closed room of emitting diffuse walls (Le = 1 on both sides, reflectance 0.5):
# every pixel is Le / (1 - rho) = 2 exactly (tests/test_exact_rooms.cpp).
# A block of fog in the middle that absorbs half of what it meets and emits
# sigma_a Le with Le = 2: in equilibrium with radiance 2 everywhere, so the
# answer stays 2 (its own light and the walls' balance what it absorbs).
camera: {fov: 70, look_at: {origin: [0.5, 0.2, 0.8], target: [-0.6, -1, -0.6], up: [0, 1, 0]}}
film: {width: 32, height: 32}
materials: {wall: {type: diffuse, reflectance: 0.5}, nothing: {type: null}}
render: {max_depth: 1000}
media: {glow: {type: homogeneous, sigma_a: 2, sigma_s: 2, emission: 2, phase: {type: hg, g: 0.5}}}
shapes:
  - {name: room, type: cube, material: wall, emission: 1, two_sided: true}
  - {name: glow, type: cube, material: nothing, interior: glow, transform: [{translate: [-0.2, -0.2, -0.2]}, {scale: 0.5}]}
