# The demo scene (demo.yaml's six objects, camera and seeds) scored by the two models that
# assets/models ships, trained by scripts/train-models (docs/models.md): the six-class GUANT-shaped
# network through the CEM, and the binary GQ-CNN-shaped one from the same seeds beside it
# (compare.png, thesis Figure 5.7). Each model's crops and grasp depths enter as (x - mean) / std,
# with the statistics of its training data (assets/models/training.json records them).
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
  name: GUANT (small, 6 classes)
  kind: onnx
  onnx: {model: ../models/guant_small.onnx, outputs: logits,
         image_mean: 0.6892, image_std: 0.02248, pose_mean: 0.6697, pose_std: 0.02587}
compare:
  enabled: true
  name: GQ-CNN (small, binary)
  kind: onnx
  onnx: {model: ../models/gqcnn_small.onnx, outputs: probabilities,
         image_mean: 0.6892, image_std: 0.02248, pose_mean: 0.6697, pose_std: 0.02587}
cem:
  seeds: 200
  samples: 50
  iterations: 3
