# Every light type and shape of the scene format at once, for checking SPBPM
# against the path tracer (tests/test_light_types.cpp): an open box lit by a
# spot, a point, a directional light, the sky, a two-sided disk and a sphere
# emitter, with a smooth-shaded OBJ octahedron, a mirror and a glass sphere.
camera: {fov: 45, look_at: {origin: [0, 0.2, 4], target: [0, -0.2, 0], up: [0, 1, 0]}}
film: {width: 32, height: 32}
materials:
  white: {type: diffuse, reflectance: 0.7}
  red: {type: diffuse, reflectance: [0.7, 0.2, 0.2]}
  mirror: {type: conductor, reflectance: 0.9}
  glass: {type: dielectric, ior: 1.5}
shapes:
  - {name: floor, type: rectangle, material: white, transform: [{translate: [0, -1, 0]}, {rotate: {axis: [1, 0, 0], angle: -90}}, {scale: 1.5}]}
  - {name: back, type: rectangle, material: white, transform: [{translate: [0, 0, -1.5]}, {scale: 1.5}]}
  - {name: left, type: rectangle, material: red, transform: [{translate: [-1.5, 0, 0]}, {rotate: {axis: [0, 1, 0], angle: 90}}, {scale: 1.5}]}
  - {name: octahedron, type: obj, file: octahedron.obj, material: white, transform: [{translate: [0.6, -0.6, -0.3]}, {scale: 0.4}]}
  - {name: mirror-ball, type: sphere, center: [-0.7, -0.7, -0.6], radius: 0.3, material: mirror}
  - {name: glass-ball, type: sphere, center: [-0.1, -0.75, 0.4], radius: 0.25, material: glass}
  - {name: disk-light, type: disk, material: white, emission: 3, two_sided: true, transform: [{translate: [0.9, 0.6, -0.8]}, {rotate: {axis: [1, 0, 0], angle: 60}}, {scale: 0.2}]}
  - {name: ball-light, type: sphere, center: [-0.9, 0.8, 0.2], radius: 0.1, material: white, emission: [4, 3, 2]}
lights:
  - {type: spot, position: [0, 1.4, 0.5], target: [0, -1, -0.3], intensity: 3, cutoff_angle: 30, beam_width: 20}
  - {type: point, position: [0.8, 0.9, 0.6], intensity: [1, 1.5, 2]}
  - {type: directional, direction: [0.3, -1, -0.4], irradiance: 0.5}
  - {type: constant, radiance: 0.05}
