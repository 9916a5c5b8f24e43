# The scene graspscope built (read back with `score --scene`); lengths in metres, angles in degrees.
scene:
  objects:
    - name: ''
      mesh: '/work/main/assets/meshes/box.obj'
      scale: 1
      fit_size: 0
      stable_pose: 0
      rotation_deg: 0
      offset: [0, 0]
  table: true
  camera:
    height: 0.7
    image_width: 640
    image_height: 480
    fx: 525
    fy: 525
    cx: 319.5
    cy: 239.5
    backend: auto
  noise:
    enabled: false
    gamma_shape: 1000
    gamma_scale: 0.001
    gp_sigma: 0.005
    gp_rescale: 4
    gp_probability: 0.5
