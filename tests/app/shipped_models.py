#!/usr/bin/python3
"""The models of assets/models load and score through graspscope, and give the probabilities that
an independent forward pass gives: numpy, on the weights and graph read with Debian's python3-onnx.

    shipped_models.py GRASPSCOPE SOURCE_DIR

Grasps are sampled on the upright mug with their Dex-Net dataset; `score --model` scores them with
each model and the normalisation assets/models/training.json records; the numpy pass runs on the
dataset's crops and grasp depths. assets/sessions/models.yaml must name the same models with the
same normalisation, as `session --check` resolves it.
"""
import json
import pathlib
import re
import subprocess
import sys
import tempfile
import unittest

import numpy as np
import onnx
from numpy.lib.stride_tricks import sliding_window_view
from onnx import numpy_helper

GRASPSCOPE = SOURCE = None
NORMALISATION = ["image_mean", "image_std", "pose_mean", "pose_std"]


def attributes(node):
    return {a.name: onnx.helper.get_attribute_value(a) for a in node.attribute}


def conv(x, w, b, a):
    assert a.get("group", 1) == 1 and set(a.get("dilations", [1, 1])) == {1}, a
    top, left, bottom, right = a.get("pads", [0, 0, 0, 0])
    sy, sx = a.get("strides", [1, 1])
    padded = np.pad(x, ((0, 0), (0, 0), (top, bottom), (left, right)))
    windows = sliding_window_view(padded, w.shape[2:], axis=(2, 3))[:, :, ::sy, ::sx]
    out = np.einsum("ncyxij,ocij->noyx", windows, w)
    return out + (b[None, :, None, None] if b is not None else 0)


def max_pool(x, a):
    assert a.get("ceil_mode", 0) == 0, a
    top, left, bottom, right = a.get("pads", [0, 0, 0, 0])
    sy, sx = a["strides"]
    padded = np.pad(x, ((0, 0), (0, 0), (top, bottom), (left, right)), constant_values=-np.inf)
    windows = sliding_window_view(padded, a["kernel_shape"], axis=(2, 3))[:, :, ::sy, ::sx]
    return windows.max(axis=(4, 5))


def gemm(x, w, c, a):
    x = x.T if a.get("transA", 0) else x
    w = w.T if a.get("transB", 0) else w
    return a.get("alpha", 1.0) * x @ w + (a.get("beta", 1.0) * c if c is not None else 0)


def softmax(x, axis):
    e = np.exp(x - x.max(axis=axis, keepdims=True))
    return e / e.sum(axis=axis, keepdims=True)


def forward(model, feeds):
    """Runs the graph's nodes in order (ONNX keeps them topologically sorted) in float64, for the
    operators the shipped models use; any other operator fails the test."""
    values = {i.name: numpy_helper.to_array(i).astype(np.float64) for i in model.graph.initializer}
    values.update(feeds)
    for node in model.graph.node:
        x = [values[name] if name else None for name in node.input]
        x += [None] * (3 - len(x))
        a = attributes(node)
        op = node.op_type
        if op == "Conv":
            y = conv(x[0], x[1], x[2], a)
        elif op == "Relu":
            y = np.maximum(x[0], 0)
        elif op == "MaxPool":
            y = max_pool(x[0], a)
        elif op == "Flatten":
            axis = a.get("axis", 1)
            y = x[0].reshape(int(np.prod(x[0].shape[:axis])), -1)
        elif op == "Gemm":
            y = gemm(x[0], x[1], x[2], a)
        elif op == "MatMul":
            y = x[0] @ x[1]
        elif op == "Add":
            y = x[0] + x[1]
        elif op == "Concat":
            y = np.concatenate([v for v in x if v is not None], axis=a["axis"])
        elif op == "Softmax":
            y = softmax(x[0], a.get("axis", 1))
        else:
            raise AssertionError(f"the reference has no operator {op}")
        values[node.output[0]] = y
    return values[model.graph.output[0].name]


def graspscope(*args):
    result = subprocess.run([GRASPSCOPE, *map(str, args)], capture_output=True, text=True,
                            timeout=240)
    if result.returncode != 0:
        raise AssertionError(f"graspscope {' '.join(map(str, args))}: exit {result.returncode}: "
                             f"{result.stderr}")
    return result.stdout


class ShippedModels(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.dir = pathlib.Path(cls.tmp.name)
        cls.models = SOURCE / "assets/models"
        cls.record = json.loads((cls.models / "training.json").read_text())
        graspscope("sample", SOURCE / "assets/meshes/mug.obj", "--stable-pose", 2, "--grasps", 40,
                   "--seed", 3, "--formats", "npy", "--out", cls.dir / "grasps", "--dataset",
                   cls.dir / "dataset")
        tensors = cls.dir / "dataset/tensors"
        cls.crops = np.load(tensors / "depth_ims_tf_table_00000.npz")["arr_0"]
        cls.depths = np.load(tensors / "hand_poses_00000.npz")["arr_0"][:, 2]
        cls.depth_image = np.load(cls.dir / "grasps/depth.npy")

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def score(self, name):
        entry = self.record["models"][name]
        options = entry["onnx"]
        out = self.dir / f"score-{name}"
        graspscope("score", self.dir / "grasps/grasps.json", "--model", self.models / entry["file"],
                   "--image-input", options["image_input"], "--pose-input", options["pose_input"],
                   "--layout", options["layout"], "--outputs", options["outputs"],
                   *[x for key in NORMALISATION for x in (f"--{key.replace('_', '-')}",
                                                          repr(options[key]))],
                   "--out", out)
        return entry, json.loads((out / "qualities.json").read_text())

    def test_the_crops_are_those_score_cuts(self):
        # The dataset's crops come from the inpainted image; with no pixel missing it is the
        # depth image that `score` crops.
        self.assertTrue(np.all(np.isfinite(self.depth_image)) and np.all(self.depth_image > 0))
        self.assertEqual(len(self.crops), 40)

    def test_each_model_gives_valid_distributions_of_its_classes(self):
        for name, classes in [("gqcnn_small", 2), ("guant_small", 6)]:
            with self.subTest(name):
                entry, qualities = self.score(name)
                self.assertEqual(entry["classes"], classes)
                z = np.array(qualities["class_values"])
                np.testing.assert_allclose(z, np.linspace(0, 1, classes), atol=1e-12)
                p = np.array([g["p"] for g in qualities["grasps"]])
                self.assertEqual(p.shape, (40, classes))
                self.assertTrue(np.all(p >= 0))
                np.testing.assert_allclose(p.sum(axis=1), 1, atol=1e-9)
                e = np.array([g["expected_quality"] for g in qualities["grasps"]])
                np.testing.assert_allclose(e, p @ z, atol=1e-9)
                self.assertEqual([g["class"] for g in qualities["grasps"]],
                                 list(p.argmax(axis=1)))
                self.assertGreater(e.std(), 1e-3, "a trained model tells grasps apart")

    def test_graspscope_equals_a_numpy_forward_pass(self):
        for name in ["gqcnn_small", "guant_small"]:
            with self.subTest(name):
                entry, qualities = self.score(name)
                o = entry["onnx"]
                model = onnx.load(str(self.models / entry["file"]))
                images = (self.crops.transpose(0, 3, 1, 2).astype(np.float64) -
                          o["image_mean"]) / o["image_std"]
                depths = ((self.depths.astype(np.float64) - o["pose_mean"]) /
                          o["pose_std"]).reshape(-1, 1)
                out = forward(model, {o["image_input"]: images, o["pose_input"]: depths})
                expected = out if o["outputs"] == "probabilities" else softmax(out, 1)
                p = np.array([g["p"] for g in sorted(qualities["grasps"], key=lambda g: g["id"])])
                np.testing.assert_allclose(p, expected, atol=1e-4, rtol=0)

    def test_the_models_are_small(self):
        for entry in self.record["models"].values():
            size = (self.models / entry["file"]).stat().st_size
            self.assertEqual(size, entry["bytes"])
            self.assertLess(size, 512 * 1024)

    def test_the_session_file_names_them_with_their_normalisation(self):
        resolved = graspscope("session", "--check", SOURCE / "assets/sessions/models.yaml")
        sections = re.split(r"^(scorer|compare):", resolved, flags=re.M)
        found = {}
        for key, body in zip(sections[1::2], sections[2::2]):
            onnx_block = body.split("\n  onnx:", 1)[1].split("\n  predictions:", 1)[0]
            values = dict(re.findall(r"^    (\w+): '?([^'#\s]*)'?", onnx_block, flags=re.M))
            found[key] = values
        self.assertEqual(set(found), {"scorer", "compare"})
        names = set()
        for key, values in found.items():
            name = pathlib.Path(values["model"]).stem
            names.add(name)
            options = self.record["models"][name]["onnx"]
            for option in NORMALISATION:
                self.assertEqual(float(values[option]), options[option], f"{key}.{option}")
            self.assertEqual(values["outputs"], options["outputs"], key)
        self.assertEqual(names, {"gqcnn_small", "guant_small"})

    def test_the_session_runs_both_models_through_the_cem(self):
        # The README's `run assets/sessions/models.yaml`, as written.
        out = self.dir / "session"
        graspscope("run", SOURCE / "assets/sessions/models.yaml", "--out", out)
        results = json.loads((out / "results.json").read_text())
        for section, classes in [(results, 6), (results["comparison"], 2)]:
            self.assertEqual(section["scorer"]["kind"], "onnx")
            self.assertEqual(section["scorer"]["classes"], classes)
            for iteration in section["iterations"]:
                for candidate in iteration["candidates"]:
                    p = np.array(candidate["distribution"])
                    self.assertEqual(p.shape, (classes,))
                    self.assertAlmostEqual(p.sum(), 1, places=9)
        self.assertTrue((out / "compare.png").is_file())


if __name__ == "__main__":
    GRASPSCOPE = pathlib.Path(sys.argv[1])
    SOURCE = pathlib.Path(sys.argv[2])
    unittest.main(argv=sys.argv[:1], verbosity=2)
