# A batch over models: each of five demo objects alone on the table, in two stable poses where it
# has them, through the analytic robust metric and the two networks assets/models ships
# (docs/models.md), with two seeds: 5 objects x poses x 3 scorers x 2 seeds. Run it with
#   graspscope batch assets/batches/models.yaml --out out/models-batch
# and open out/models-batch/index.html (docs/batch.md). Paths are relative to this file.
session:
  scene:
    camera: {height: 0.7}
  cem: {seeds: 100, samples: 50, iterations: 3}
  grasp_function: {enabled: false}
objects:
  - mesh: ../meshes/mug.obj
    stable_pose: [0, 2]           # on its side, upright
  - mesh: ../meshes/*.off         # the L-shape and the sphere
  - mesh: ../meshes/box.obj
  - mesh: ../meshes/cylinder.stl
scorers:
  - name: robust analytic
    kind: analytic
  - name: GUANT (small, 6 classes)
    kind: onnx
    onnx: {model: ../models/guant_small.onnx, outputs: logits,
           image_mean: 0.6892, image_std: 0.02248, pose_mean: 0.6697, pose_std: 0.02587}
  - name: GQ-CNN (small, binary)
    kind: onnx
    onnx: {model: ../models/gqcnn_small.onnx, outputs: probabilities,
           image_mean: 0.6892, image_std: 0.02248, pose_mean: 0.6697, pose_std: 0.02587}
seeds: [0, 1]
