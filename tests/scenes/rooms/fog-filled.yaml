# A closed room of emitting diffuse walls (Le = 1 on both sides, reflectance 0.5):
# every pixel is Le / (1 - rho) = 2 exactly (tests/test_exact_rooms.cpp).
# Filled with albedo-1 fog whose boundary is the walls themselves; uniform
# isotropic radiance is unchanged by scattering without absorption.
camera: {fov: 70, look_at: {origin: [0.5, 0.2, 0.8], target: [-0.6, -1, -0.6], up: [0, 1, 0]}}
film: {width: 32, height: 32}
materials: {wall: {type: diffuse, reflectance: 0.5}}
render: {max_depth: 1000}
media: {fog: {type: homogeneous, sigma_t: 3, albedo: 1, phase: {type: hg, g: 0.5}}}
shapes:
  - {name: room, type: cube, material: wall, emission: 1, two_sided: true, interior: fog}
