"""Tiny ONNX grasp-quality models with known weights, and their numpy reference outputs.

The network scorer's tests build these with onnx.helper (Debian's python3-onnx; no torch) and
check graspscope's quality distributions against the same networks evaluated here in numpy.

  make_quality_model.py models DIR
      writes DIR/<kind>.onnx for every kind below
  make_quality_model.py reference KIND CROPS.npy DEPTHS.npy OUT.npy IMAGE_MEAN IMAGE_STD
                        POSE_MEAN POSE_STD
      CROPS: n x 32 x 32 float32 metres, DEPTHS: n metres; OUT: n x (K + 1) float64, the class
      probabilities p then the expected quality E = sum_k p_k k / (K - 1)

Kinds (inputs "depth_image" [N,1,32,32] or [N,32,32,1] and "grasp_depth" [N,1], any N):
  six          image and pose -> Gemm each -> Concat -> Relu -> Gemm to 6 logits (the thesis's)
  binary       the same graph to 2 logits, then Softmax: outputs probabilities (GQ-CNN)
  nhwc         image only, NHWC -> Flatten -> Gemm -> Relu -> Gemm to 3 logits
  renamed      "six" with its image input called "image"
  one_output   "six" with a final width of 1
  flat_batch   "six" with the logits reshaped to [1, N * 6]: one row for the whole batch
  unsupported  "six" ending in an operator of a domain of its own, which OpenCV cannot import
  named_batch  "six" with its batch dimension named "N", as exporters write it
"""

import sys

import numpy as np
import onnx
from onnx import TensorProto, helper, numpy_helper

CROP = 32
HIDDEN_IMAGE = 8
HIDDEN_POSE = 4

# kind -> (classes, image layout, takes the pose input, image input name, tail)
KINDS = {
    "six": (6, "nchw", True, "depth_image", "logits"),
    "binary": (2, "nchw", True, "depth_image", "softmax"),
    "nhwc": (3, "nhwc", False, "depth_image", "logits"),
    "renamed": (6, "nchw", True, "image", "logits"),
    "one_output": (1, "nchw", True, "depth_image", "logits"),
    "flat_batch": (6, "nchw", True, "depth_image", "flat"),
    "unsupported": (6, "nchw", True, "depth_image", "mystery"),
    "named_batch": (6, "nchw", True, "depth_image", "logits"),
}


def weights(kind):
    """Fixed float32 weights per kind, drawn from a seeded generator."""
    classes, _, with_pose, _, _ = KINDS[kind]
    # Seeded from the kind's letters (not hash(), which changes per process); named_batch is
    # "six" under another name.
    rng = np.random.RandomState(sum(map(ord, "six" if kind == "named_batch" else kind)))
    w = {
        "w_image": rng.normal(0, 1 / CROP, (CROP * CROP, HIDDEN_IMAGE)),
        "b_image": rng.normal(0, 0.1, HIDDEN_IMAGE),
    }
    hidden = HIDDEN_IMAGE
    if with_pose:
        w["w_pose"] = rng.normal(0, 1, (1, HIDDEN_POSE))
        w["b_pose"] = rng.normal(0, 0.1, HIDDEN_POSE)
        hidden += HIDDEN_POSE
    w["w_out"] = rng.normal(0, 1, (hidden, classes))
    w["b_out"] = rng.normal(0, 0.1, classes)
    return {name: value.astype(np.float32) for name, value in w.items()}


def build(kind):
    classes, layout, with_pose, image_name, tail = KINDS[kind]
    w = weights(kind)
    # The batch dimension is left open (no dim_value, no dim_param): OpenCV 4.6's importer fails
    # its shape inference for Concat when the batch is a symbol such as "N".
    image_shape = [None, 1, CROP, CROP] if layout == "nchw" else [None, CROP, CROP, 1]
    inputs = [helper.make_tensor_value_info(image_name, TensorProto.FLOAT, image_shape)]
    nodes = [
        helper.make_node("Flatten", [image_name], ["flat"], axis=1),
        helper.make_node("Gemm", ["flat", "w_image", "b_image"], ["h_image"], transB=1),
    ]
    hidden = "h_image"
    if with_pose:
        inputs.append(helper.make_tensor_value_info("grasp_depth", TensorProto.FLOAT, [None, 1]))
        nodes += [
            helper.make_node("Gemm", ["grasp_depth", "w_pose", "b_pose"], ["h_pose"], transB=1),
            helper.make_node("Concat", ["h_image", "h_pose"], ["h_cat"], axis=1),
        ]
        hidden = "h_cat"
    nodes += [
        helper.make_node("Relu", [hidden], ["h_relu"]),
        helper.make_node("Gemm", ["h_relu", "w_out", "b_out"], ["logits"], transB=1),
    ]
    # Gemm weights stored [out, in] with transB = 1, as exporters write them: OpenCV 4.6's
    # importer rejects the same weights stored [in, out] with transB = 0.
    initializers = [
        numpy_helper.from_array(value.T.copy() if name.startswith("w_") else value, name)
        for name, value in w.items()
    ]
    output, output_shape = "logits", [None, classes]
    if tail == "softmax":
        nodes.append(helper.make_node("Softmax", ["logits"], ["p"], axis=1))
        output = "p"
    elif tail == "flat":
        initializers.append(numpy_helper.from_array(np.array([1, -1], np.int64), "flat_shape"))
        nodes.append(helper.make_node("Reshape", ["logits", "flat_shape"], ["flat_logits"]))
        output, output_shape = "flat_logits", [1, None]
    elif tail == "mystery":
        nodes.append(helper.make_node("Mystery", ["logits"], ["mystery"], domain="graspscope.test"))
        output = "mystery"
    graph = helper.make_graph(
        nodes, kind, inputs,
        [helper.make_tensor_value_info(output, TensorProto.FLOAT, output_shape)], initializers)
    model = helper.make_model(graph, producer_name="graspscope-tests",
                              opset_imports=[helper.make_opsetid("", 11),
                                             helper.make_opsetid("graspscope.test", 1)])
    model.ir_version = 7
    if kind == "named_batch":
        for value in list(model.graph.input) + list(model.graph.output):
            value.type.tensor_type.shape.dim[0].dim_param = "N"
    onnx.checker.check_model(model)
    return model


def reference(kind, crops, depths, image_mean, image_std, pose_mean, pose_std):
    """The network in float64 numpy, inputs normalised as (x - mean) / std."""
    classes, _, with_pose, _, tail = KINDS[kind]
    w = {name: value.astype(np.float64) for name, value in weights(kind).items()}
    # A 32 x 32 x 1 crop flattens to the same 1024 values in NCHW and NHWC order.
    image = (crops.reshape(len(crops), -1).astype(np.float64) - image_mean) / image_std
    hidden = image @ w["w_image"] + w["b_image"]
    if with_pose:
        pose = (depths.reshape(-1, 1).astype(np.float64) - pose_mean) / pose_std
        hidden = np.concatenate([hidden, pose @ w["w_pose"] + w["b_pose"]], axis=1)
    logits = np.maximum(hidden, 0) @ w["w_out"] + w["b_out"]
    assert tail in ("logits", "softmax")
    e = np.exp(logits - logits.max(axis=1, keepdims=True))
    p = e / e.sum(axis=1, keepdims=True)
    z = np.arange(classes) / (classes - 1)
    return np.concatenate([p, (p @ z)[:, None]], axis=1)


def main(argv):
    if len(argv) == 3 and argv[1] == "models":
        for kind in KINDS:
            onnx.save(build(kind), "%s/%s.onnx" % (argv[2], kind))
    elif len(argv) == 10 and argv[1] == "reference":
        kind, crops, depths, out = argv[2], np.load(argv[3]), np.load(argv[4]), argv[5]
        image_mean, image_std, pose_mean, pose_std = map(float, argv[6:10])
        assert crops.ndim == 3 and crops.shape[1:] == (CROP, CROP), crops.shape
        assert depths.shape == (len(crops),), depths.shape
        np.save(out, reference(kind, crops, depths, image_mean, image_std, pose_mean, pose_std))
    else:
        sys.exit(__doc__)


if __name__ == "__main__":
    main(sys.argv)
