# The demo session: six objects of assets/meshes on a table, seen straight down from 0.7 m by
# gqcnn's Primesense camera (640 x 480, fx = fy = 525), 200 antipodal seeds scored by the robust
# analytic Ferrari-Canny metric (25 perturbations), three CEM iterations of 50 candidates and the
# grasp function; and the same seeds through the CEM scored by the nominal metric alone (no pose
# or friction uncertainty), drawn side by side (compare.png). Lengths in metres, angles in degrees; every key not given has its default
# (`graspscope session --defaults` lists them all). stable_pose indexes each mesh's resting
# poses by probability; the mug's pose 2 stands it upright. A sphere has no pose that holds
# (none with p >= 0.01): as_modelled rests it as modelled, its lowest point on the table.
seed: 0
scene:
  camera: {height: 0.7}
  table: true
  objects:
    - {name: box, mesh: ../meshes/box.obj, stable_pose: 0, rotation_deg: 20, offset: [-0.14, 0.07]}
    - {name: cylinder, mesh: ../meshes/cylinder.stl, stable_pose: 0, rotation_deg: 0, offset: [0.0, 0.09]}
    - {name: mug, mesh: ../meshes/mug.obj, stable_pose: 2, rotation_deg: -30, offset: [0.14, 0.06]}
    - {name: l_shape, mesh: ../meshes/l_shape.off, stable_pose: 0, rotation_deg: 45, offset: [-0.12, -0.09]}
    - {name: sphere, mesh: ../meshes/sphere.ply, as_modelled: true, rotation_deg: 0, offset: [0.02, -0.06]}
    - {name: plate, mesh: ../meshes/plate.stl, stable_pose: 0, rotation_deg: -10, offset: [0.15, -0.1]}
scorer:
  name: robust (25 perturbations)
  kind: analytic
compare:
  enabled: true
  name: nominal (no uncertainty)
  kind: analytic
  analytic: {samples: 1, grasp_sigma_t: 0, grasp_sigma_r: 0, object_sigma_t: 0, object_sigma_r: 0,
             friction_sigma: 0}
# The grasp function on a grid 6 px apart, smoothed by a 12 mm kernel (9 px at 0.7 m, 1.5 grid
# steps): raw and smoothed differ visibly (the smoothed peak leaves the raw one's outlier).
grasp_function:
  step: 6
  sigma: 0.012
cem:
  seeds: 200
  samples: 50
  iterations: 3
