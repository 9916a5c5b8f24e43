# A graspscope session: every key at its default. Lengths in metres, angles in degrees,
# image positions in pixels; paths are relative to this file's folder. Run it with
# `graspscope run SESSION.yaml --out DIR`.
seed: 0                           # seed of every random draw (`run --seed` overrides it)
scene:                            # objects on a table seen by a camera (required)
  objects:                        # the objects on the table (at least one)
    - name: ''                    # a name for figures and reports (default: the mesh file's stem)
      mesh: 'meshes/box.obj'      # the mesh file: .obj .stl .ply .off .dae .glb ... (required)
      scale: 1                    # multiply the mesh's coordinates by this (0.001 for millimetres); a number > 0
      fit_size: 0                 # scale so the largest bounding-box extent is this; 0: keep `scale`; a number of metres >= 0
      stable_pose: 0              # resting pose, by probability (0 = likeliest; `render` lists them); an integer in [0, 1000000]
      rotation_deg: 0             # rotation about the table normal; a number of degrees in [-360, 360]
      offset: [0, 0]              # [x, y] on the table from its centre; a number of metres in [-10, 10]
  table: true                     # a table plane under the objects
  camera:                         # a pinhole camera looking straight down at the table
    height: 0.7                   # camera above the table; a number of metres in (0, 100]
    image_width: 640              # image width; an integer of pixels in [8, 8192]
    image_height: 480             # image height; an integer of pixels in [8, 8192]
    fx: 525                       # focal length along x; a number of pixels in (0, 1000000]
    fy: 525                       # focal length along y; a number of pixels in (0, 1000000]
    cx: 319.5                     # principal point x; a number of pixels in [-1000000, 1000000]
    cy: 239.5                     # principal point y; a number of pixels in [-1000000, 1000000]
    backend: auto                 # the renderer: auto (EGL, else OSMesa, else raycast), egl, osmesa, raycast (no GL) (auto | osmesa | egl | raycast)
  noise:                          # Dex-Net 2.0's depth-camera noise on the rendered depth
    enabled: false                # apply the noise
    gamma_shape: 1000             # shape of the multiplicative Gamma factor; a number > 0
    gamma_scale: 0.001            # scale of the Gamma factor (mean = shape x scale); a number > 0
    gp_sigma: 0.005               # deviation of the correlated noise; a number of metres in [0, 1]
    gp_rescale: 4                 # the correlated noise's grid is this many times coarser; a number in [1, 1000]
    gp_probability: 0.5           # share of images given the correlated noise; a number in [0, 1]
gripper:                          # the parallel-jaw gripper
  max_opening: 0.05               # opening between the jaws, and the widest grasp; a number of metres in (0, 1]
  jaw_width: 0.005                # each jaw's thickness along the jaw axis; a number of metres in (0, 1]
  jaw_length: 0.02                # each jaw's extent across the jaw axis; a number of metres in (0, 1]
  jaw_depth: 0.03                 # how far the jaws reach below the palm; a number of metres in (0, 1]
sampler:                          # gqcnn's antipodal depth-image sampler (Dex-Net 2.0 settings)
  grasps: ''                      # seeds from this grasps.json (as `sample` writes it) instead of sampling
  on_mask: true                   # sample only edges on the objects' mask
  kind: antipodal                 # antipodal: gqcnn's sampler, the keys below; uniform: grasps spread over the image, on and off the objects (sampler.uniform) (antipodal | uniform)
  friction: 0.8                   # friction coefficient of the antipodal cone test; a number in (0, 10]
  depth_gradient_threshold: 0.0025 # depth step that makes an edge, per downsampled pixel; a number of metres in (0, 10]
  gaussian_sigma: 1               # smoothing before the gradient; a number of pixels in [0, 100]
  downsample: 2                   # edges found on an image this many times smaller; an integer in [1, 16]
  max_rejection_samples: 4000     # antipodal pairs drawn before giving up; an integer in [1, 10000000]
  min_distance_from_border: 45    # least distance of a grasp centre from the image border; an integer of pixels in [0, 4096]
  min_depth_offset: 0.005         # grasp depth below the surface at the centre, lower bound; a number of metres in [-1, 1]
  max_depth_offset: 0.04          # ... upper bound; a number of metres in [-1, 1]
  min_grasp_distance: 2.5         # least distance between grasps: pixels + angle_distance_weight x radians; a number in [0, 10000]
  angle_distance_weight: 5        # weight of the angle in that distance; a number in [0, 10000]
  depth_window: 1                 # half-size of the window for the centre depth; an integer of pixels in [0, 64]
  normals: gradient               # contact normals: gqcnn's depth gradient, its dominant direction over a Gaussian, or the principal curvature direction (thesis 6.1) (gradient | smoothed | curvature)
  normal_sigma: 3                 # the Gaussian of the smoothed and curvature normals; a number of pixels in (0, 100]
  inpaint: true                   # fill pixels without a return before edges and normals are found (as gqcnn); contacts and grasp depths still come from returns only
  uniform:                        # the uniform sampler: a grid of centres, or cem.seeds random ones
    grid: true                    # a grid of centres, `angles` jaw angles each (false: random ones)
    step: 8                       # pixels between grid centres; an integer of pixels in [1, 1024]
    angles: 8                     # jaw angles k x 180 / angles per grid centre; an integer in [1, 180]
    min_distance_from_border: 45  # least distance of a grasp centre from the image border; an integer of pixels in [0, 4096]
    depth_offset: 0.02            # grasp depth below the surface at the centre; a number of metres in [-1, 1]
    depth_window: 1               # half-size of the window for the centre depth; an integer of pixels in [0, 64]
scorer:                           # what gives each grasp its quality distribution
  name: ''                        # its name in figures and reports (default: the kind)
  kind: analytic                  # analytic robust Ferrari-Canny on the meshes, an ONNX network on the depth crops, or a predictions file matched by grasp id (analytic | onnx | predictions)
  analytic:                       # the robust Ferrari-Canny metric binned into classes
    friction: 0.5                 # Coulomb friction coefficient; a number in [0, 10]
    cone_facets: 8                # edges of each friction cone; an integer in [3, 30]
    soft_fingers: true            # torsion about each contact normal
    finger_radius: 0.005          # soft contact patch radius; a number of metres in (0, 1]
    torque_scale: 0               # torques against forces; 0: 1 / median of the object's bounding box about its centre of mass; a number >= 0
    samples: 25                   # Monte-Carlo perturbations per grasp; an integer in [1, 100000]
    grasp_sigma_t: 0.001          # gripper translation deviation; a number of metres in [0, 1]
    grasp_sigma_r: 0.001          # gripper rotation deviation; a number of radians in [0, 3.2]
    object_sigma_t: 0.005         # object translation deviation; a number of metres in [0, 1]
    object_sigma_r: 0.01          # object rotation deviation; a number of radians in [0, 3.2]
    friction_sigma: 0.316         # friction deviation; a number in [0, 10]
    bins: [0.0005, 0.001, 0.0015, 0.002] # ascending epsilon edges of classes 1..K-1: K - 2 values (the top class is Dex-Net's positive); a number > 0
  onnx:                           # a network on 32 x 32 aligned depth crops
    model: ''                     # the .onnx file (required for kind onnx)
    image_input: 'depth_image'    # the depth-crop input's name
    pose_input: 'grasp_depth'     # the grasp-depth input's name ('' for none)
    layout: nchw                  # crop layout (nchw | nhwc)
    image_mean: 0                 # crops enter as (x - mean) / std; a number of metres in [-1000, 1000]
    image_std: 1                  # the crops' normalising deviation; a number of metres in (0, 1000]
    pose_mean: 0                  # depths enter as (x - mean) / std; a number of metres in [-1000, 1000]
    pose_std: 1                   # the depths' normalising deviation; a number of metres in (0, 1000]
    batch: 64                     # grasps per forward pass; an integer in [1, 65536]
    outputs: logits               # logits (soft-max applied) or probabilities (logits | probabilities)
  predictions:                    # a model's outputs for the seeds, matched by grasp id
    file: ''                      # N x K .npy (row = grasp id) or .csv with an id column (required for kind predictions)
    outputs: probabilities        # logits (soft-max applied) or probabilities (logits | probabilities)
compare:                          # a second scorer through the CEM from the same seeds, drawn beside the first (thesis Figures 5.7, 5.8); the keys of scorer
  enabled: false                  # run it
  name: ''                        # its name in figures and reports (default: the kind)
  kind: analytic                  # analytic robust Ferrari-Canny on the meshes, an ONNX network on the depth crops, or a predictions file matched by grasp id (analytic | onnx | predictions)
  analytic:                       # the robust Ferrari-Canny metric binned into classes
    friction: 0.5                 # Coulomb friction coefficient; a number in [0, 10]
    cone_facets: 8                # edges of each friction cone; an integer in [3, 30]
    soft_fingers: true            # torsion about each contact normal
    finger_radius: 0.005          # soft contact patch radius; a number of metres in (0, 1]
    torque_scale: 0               # torques against forces; 0: 1 / median of the object's bounding box about its centre of mass; a number >= 0
    samples: 25                   # Monte-Carlo perturbations per grasp; an integer in [1, 100000]
    grasp_sigma_t: 0.001          # gripper translation deviation; a number of metres in [0, 1]
    grasp_sigma_r: 0.001          # gripper rotation deviation; a number of radians in [0, 3.2]
    object_sigma_t: 0.005         # object translation deviation; a number of metres in [0, 1]
    object_sigma_r: 0.01          # object rotation deviation; a number of radians in [0, 3.2]
    friction_sigma: 0.316         # friction deviation; a number in [0, 10]
    bins: [0.0005, 0.001, 0.0015, 0.002] # ascending epsilon edges of classes 1..K-1: K - 2 values (the top class is Dex-Net's positive); a number > 0
  onnx:                           # a network on 32 x 32 aligned depth crops
    model: ''                     # the .onnx file (required for kind onnx)
    image_input: 'depth_image'    # the depth-crop input's name
    pose_input: 'grasp_depth'     # the grasp-depth input's name ('' for none)
    layout: nchw                  # crop layout (nchw | nhwc)
    image_mean: 0                 # crops enter as (x - mean) / std; a number of metres in [-1000, 1000]
    image_std: 1                  # the crops' normalising deviation; a number of metres in (0, 1000]
    pose_mean: 0                  # depths enter as (x - mean) / std; a number of metres in [-1000, 1000]
    pose_std: 1                   # the depths' normalising deviation; a number of metres in (0, 1000]
    batch: 64                     # grasps per forward pass; an integer in [1, 65536]
    outputs: logits               # logits (soft-max applied) or probabilities (logits | probabilities)
  predictions:                    # a model's outputs for the seeds, matched by grasp id
    file: ''                      # N x K .npy (row = grasp id) or .csv with an id column (required for kind predictions)
    outputs: probabilities        # logits (soft-max applied) or probabilities (logits | probabilities)
cem:                              # the cross-entropy method (thesis Algorithm 1)
  seeds: 200                      # M antipodal seeds; an integer in [1, 100000]
  samples: 50                     # candidates drawn from the mixture per iteration; an integer in [1, 100000]
  iterations: 3                   # I: mixture fits (0: score the seeds only); an integer in [0, 100]
  elite_fraction: 0.25            # the best ceil(fraction x candidates) refit the mixture; a number in (0, 1]
  component_fraction: 0.4         # ceil(fraction x elites) mixture components; a number in (0, 1]
  reg_covar: 0.01                 # added to each covariance's diagonal (standardised features); a number in [0, 1000]
  em_iterations: 100              # EM iterations at most; an integer in [1, 100000]
  em_tolerance: 0.001             # EM stops when the mean log-likelihood gains less; a number in (0, 1000]
  max_resamples: 100              # draws per candidate until its centre is in the image and on the mask; an integer in [1, 1000000]
  outlier_guard:                  # drop elites without a local consensus before fitting (thesis Figure 5.6b)
    enabled: false                # apply the guard
    radius: 20                    # neighbourhood of an elite's centre; a number of pixels in (0, 10000]
    min_support: 2                # other elites needed in that neighbourhood; an integer in [1, 1000]
grasp_function:                   # expected quality over image positions (thesis Figure 3.5)
  enabled: true                   # compute it: E of the nominal grasp (analytic) or the network's E (onnx) at every centre
  step: 8                         # pixels between grid centres; an integer of pixels in [1, 1024]
  angles: 8                       # jaw angles k x 180 / angles per centre, the best kept; 0: angle_deg; an integer in [0, 180]
  angle_deg: 0                    # the one jaw angle when angles is 0; a number of degrees in [-180, 180]
  depth_offset: 0.02              # grasp depth below the surface at the centre; a number of metres in [-1, 1]
  sigma: 0.005                    # gripper-pose uncertainty of the smoothing kernel, in the image plane; a number of metres in [0, 1]
  include_off_object: true        # smooth over grasps off the objects too (false: as the thesis did)
outputs:                          # figures and files
  formats: [png]                  # figure files: PNG always (the report embeds it), SVG and PDF copies when listed: any of png, svg, pdf
  dpi: 150                        # dots per inch of PNG figures; an integer in [30, 1200]
  quality_cmap: viridis           # colour map of expected quality (viridis | magma | turbo | RdYlBu | RdYlGn | viridis_r | magma_r | turbo_r | RdYlBu_r | RdYlGn_r)
  frame_files: true               # also depth.png, color.png, mask.png and the camera files (depth.npy and mask.npy always)
