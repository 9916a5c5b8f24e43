# The session as run: every key resolved, paths absolute.
seed: 3
scene:
  objects:
    - name: 'box'
      mesh: '/tmp/tmpstfxmv2i/tiny/meshes/box.obj'
      scale: 1
      fit_size: 0
      stable_pose: 0
      rotation_deg: 0
      offset: [0, 0]
  table: true
  camera:
    height: 0.5
    image_width: 48
    image_height: 40
    fx: 60
    fy: 60
    cx: 23.5
    cy: 19.5
    backend: auto
  noise:
    enabled: false
    gamma_shape: 1000
    gamma_scale: 0.001
    gp_sigma: 0.005
    gp_rescale: 4
    gp_probability: 0.5
gripper:
  max_opening: 0.05
  jaw_width: 0.005
  jaw_length: 0.02
  jaw_depth: 0.03
sampler:
  grasps: ''
  on_mask: true
  kind: antipodal
  friction: 0.8
  depth_gradient_threshold: 0.0025
  gaussian_sigma: 1
  downsample: 1
  max_rejection_samples: 4000
  min_distance_from_border: 4
  min_depth_offset: 0.005
  max_depth_offset: 0.04
  min_grasp_distance: 2.5
  angle_distance_weight: 5
  depth_window: 1
  normals: gradient
  normal_sigma: 3
  inpaint: true
  uniform:
    grid: true
    step: 8
    angles: 8
    min_distance_from_border: 45
    depth_offset: 0.02
    depth_window: 1
scorer:
  name: ''
  kind: analytic
  analytic:
    friction: 0.5
    cone_facets: 8
    soft_fingers: true
    finger_radius: 0.005
    torque_scale: 0
    samples: 2
    grasp_sigma_t: 0.001
    grasp_sigma_r: 0.001
    object_sigma_t: 0.005
    object_sigma_r: 0.01
    friction_sigma: 0.316
    bins: [0.0005, 0.001, 0.0015, 0.002]
  onnx:
    model: ''
    image_input: 'depth_image'
    pose_input: 'grasp_depth'
    layout: nchw
    image_mean: 0
    image_std: 1
    pose_mean: 0
    pose_std: 1
    batch: 64
    outputs: logits
  predictions:
    file: ''
    outputs: probabilities
compare:
  enabled: false
  name: ''
  kind: analytic
  analytic:
    friction: 0.5
    cone_facets: 8
    soft_fingers: true
    finger_radius: 0.005
    torque_scale: 0
    samples: 25
    grasp_sigma_t: 0.001
    grasp_sigma_r: 0.001
    object_sigma_t: 0.005
    object_sigma_r: 0.01
    friction_sigma: 0.316
    bins: [0.0005, 0.001, 0.0015, 0.002]
  onnx:
    model: ''
    image_input: 'depth_image'
    pose_input: 'grasp_depth'
    layout: nchw
    image_mean: 0
    image_std: 1
    pose_mean: 0
    pose_std: 1
    batch: 64
    outputs: logits
  predictions:
    file: ''
    outputs: probabilities
cem:
  seeds: 8
  samples: 6
  iterations: 1
  elite_fraction: 0.25
  component_fraction: 0.4
  reg_covar: 0.01
  em_iterations: 100
  em_tolerance: 0.001
  max_resamples: 100
  outlier_guard:
    enabled: false
    radius: 20
    min_support: 2
grasp_function:
  enabled: true
  step: 8
  angles: 2
  angle_deg: 0
  depth_offset: 0.02
  sigma: 0.005
  include_off_object: true
outputs:
  formats: [png]
  dpi: 150
  quality_cmap: viridis
  frame_files: true
