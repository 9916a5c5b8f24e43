"""The small batch the batch tests run: two meshes (three with the 5 mm plate, whose sampling
fails at gqcnn's depth threshold) x two scorers x three seeds (or as many as asked) through a
160 x 120 camera, a fraction of a second an item.

write_small_batch(folder, source_dir, with_plate=False, seeds=3) -> path of folder/batch.yaml
    Copies the meshes into folder/meshes and writes the batch file beside them.
"""
import os
import shutil

BATCH = """session:
  scene:
    camera: {image_width: 160, image_height: 120, fx: 131.25, fy: 131.25, cx: 79.5, cy: 59.5, height: 0.5}
  sampler: {min_distance_from_border: 10}
  cem: {seeds: 20, samples: 10, iterations: 2}
  grasp_function: {enabled: false}
objects:
  - mesh: meshes/*
scorers:
  - {name: robust, kind: analytic, analytic: {samples: 5}}
  - {name: nominal, kind: analytic, analytic: {samples: 1}}
seeds: SEEDS
"""


def write_small_batch(folder, source_dir, with_plate=False, seeds=3):
    os.makedirs(os.path.join(folder, "meshes"), exist_ok=True)
    meshes = ["box.obj", "cylinder.stl"] + (["plate.stl"] if with_plate else [])
    for mesh in meshes:
        shutil.copy(os.path.join(source_dir, "assets/meshes", mesh), os.path.join(folder, "meshes"))
    batch = os.path.join(folder, "batch.yaml")
    with open(batch, "w") as f:
        f.write(BATCH.replace("SEEDS", str(list(range(seeds)))))
    return batch
