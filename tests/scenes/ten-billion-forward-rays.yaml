# A hard case run by hand, not by CI (3,795 s of CPU: about half an hour on two cores):
#   build/renderer/spbpm render tests/scenes/ten-billion-forward-rays.yaml -o OUT.exr
# 3907 iterations of 16 x 16 x 10,000 forward rays: 1.0e10 forward rays, and
# each visible point's flux summed from millions of deposits per iteration.
# The closed diffuse sphere emits Le = 1 on its inside with reflectance 0.5, so
# its radiance is Le / (1 - rho) = 2 in every pixel; OUT.json's forward_rays
# must count past 2^32 and rejected_samples must be 0.
camera: {fov: 60, look_at: {origin: [0, 0, 0], target: [0, 0, -1], up: [0, 1, 0]}}
film: {width: 16, height: 16}
materials: {wall: {type: diffuse, reflectance: 0.5}}
shapes:
  - {type: sphere, center: [0, 0, 0], radius: 1, material: wall, emission: 1, two_sided: true}
render: {max_depth: 1000, forward_rays_per_pixel: 10000, iterations: 3907, time_limit: 100000}
