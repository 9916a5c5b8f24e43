seed: 3
scene:
  objects:
    - {name: box, mesh: meshes/box.obj}
  camera: {height: 0.5, image_width: 48, image_height: 40, fx: 60, fy: 60, cx: 23.5, cy: 19.5}
sampler: {min_distance_from_border: 4, downsample: 1}
scorer:
  analytic: {samples: 2}
cem: {seeds: 8, samples: 6, iterations: 1}
grasp_function: {step: 8, angles: 2}
