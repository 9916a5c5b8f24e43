"""The Python peer of bench_sampler: gqcnn's antipodal depth-image sampler and Dex-Net's aligned
crops, written the way gqcnn and dex-net write them (NumPy, SciPy, OpenCV), with the same
Dex-Net 2.0 parameters, timed in-process.

    /usr/bin/python3 bench/gqcnn_style_sampler.py DEPTH.npy GRASPS REPEATS

prints "grasps_per_s=G crops_per_s=C edges=E grasps=N".
"""
import sys
import time

import cv2
import numpy as np
import scipy.ndimage as snd
import scipy.spatial.distance as ssd

FX, FY, CX, CY = 525.0, 525.0, 319.5, 239.5
FRICTION, GRAD_THRESH, SIGMA, DOWNSAMPLE = 0.8, 0.0025, 1.0, 2
REJECTION, BORDER, MIN_OFF, MAX_OFF, WIDTH = 4000, 45, 0.005, 0.04, 0.05
MIN_GRASP_DIST, ANGLE_WEIGHT = 2.5, 5.0


def deproject(pixel_rc, depth):
    r, c = pixel_rc
    return np.array([(c - CX) / FX * depth, (r - CY) / FY * depth, depth])


def sample(depth, num_grasps, rng):
    smoothed = snd.gaussian_filter(depth, sigma=SIGMA)
    small = cv2.resize(smoothed, (depth.shape[1] // DOWNSAMPLE, depth.shape[0] // DOWNSAMPLE),
                       interpolation=cv2.INTER_LINEAR)
    gy, gx = np.gradient(small)
    mag = np.sqrt(gx ** 2 + gy ** 2)
    edge_small = np.argwhere((mag > GRAD_THRESH) | (small <= 0))
    edges = edge_small * DOWNSAMPLE
    grad = np.gradient(smoothed)
    normals = np.stack([grad[0][edges[:, 0], edges[:, 1]], grad[1][edges[:, 0], edges[:, 1]]], axis=1)
    norms = np.linalg.norm(normals, axis=1)
    keep = norms > 0
    edges, normals = edges[keep], normals[keep] / norms[keep, None]

    min_depth = smoothed[smoothed > 0].min()
    max_width_px = WIDTH * FX / min_depth
    normal_ip = normals.dot(normals.T)
    dists = ssd.squareform(ssd.pdist(edges))
    valid = np.where((normal_ip < -np.cos(np.arctan(FRICTION))) & (dists < max_width_px) & (dists > 0))
    valid = np.c_[valid[0], valid[1]]
    p1, p2 = edges[valid[:, 0]], edges[valid[:, 1]]
    n1, n2 = normals[valid[:, 0]], normals[valid[:, 1]]
    v = (p1 - p2).astype(np.float64)
    v /= np.linalg.norm(v, axis=1)[:, None]
    beta1 = np.arccos(np.clip(np.sum(n1 * v, axis=1), -1, 1))
    beta2 = np.arccos(np.clip(np.sum(n2 * -v, axis=1), -1, 1))
    antipodal = np.where((beta1 < np.arctan(FRICTION)) & (beta2 < np.arctan(FRICTION)))[0]
    if antipodal.shape[0] == 0:
        return [], edges.shape[0]

    grasps = []
    for i in rng.choice(antipodal, size=min(REJECTION, antipodal.shape[0]), replace=False):
        if len(grasps) >= num_grasps:
            break
        a, b = p1[i], p2[i]
        if np.linalg.norm(deproject(b, depth[b[0], b[1]]) - deproject(a, depth[a[0], a[1]])) > WIDTH:
            continue
        centre = (a + b) / 2.0
        axis = (b - a) / np.linalg.norm(b - a)
        angle = np.arctan2(axis[0], axis[1])
        if not (BORDER <= centre[0] < depth.shape[0] - BORDER and BORDER <= centre[1] < depth.shape[1] - BORDER):
            continue
        r, c = int(centre[0]), int(centre[1])
        window = smoothed[r - 1:r + 2, c - 1:c + 2]
        window = window[window > 0]
        if window.size == 0:
            continue
        grasp_depth = window.min() + rng.uniform(MIN_OFF, MAX_OFF)
        close = any(np.linalg.norm(centre - g[0]) +
                    ANGLE_WEIGHT * np.arccos(min(abs(np.cos(angle - g[1])), 1.0)) <= MIN_GRASP_DIST
                    for g in grasps)
        if not close:
            grasps.append((centre, angle, grasp_depth))
    return grasps, edges.shape[0]


def crop(depth, grasp):
    """Dex-Net dataset generation: translate the grasp centre to the image centre, rotate so the
    jaw axis is horizontal, crop 96 x 96, resize to 32 x 32."""
    centre, angle, _ = grasp
    h, w = depth.shape
    translation = np.float32([[1, 0, w / 2.0 - centre[1]], [0, 1, h / 2.0 - centre[0]]])
    shifted = cv2.warpAffine(depth, translation, (w, h), flags=cv2.INTER_LINEAR)
    rotation = cv2.getRotationMatrix2D((w / 2.0, h / 2.0), np.rad2deg(angle), 1.0)
    rotated = cv2.warpAffine(shifted, rotation, (w, h), flags=cv2.INTER_LINEAR)
    top, left = h // 2 - 48, w // 2 - 48
    return cv2.resize(rotated[top:top + 96, left:left + 96], (32, 32), interpolation=cv2.INTER_LINEAR)


def main():
    cv2.setNumThreads(1)
    depth = np.load(sys.argv[1]).astype(np.float32)
    num_grasps, repeats = int(sys.argv[2]), int(sys.argv[3])
    sampled, grasps, edges = 0, [], 0
    start = time.perf_counter()
    for r in range(repeats):
        grasps, edges = sample(depth, num_grasps, np.random.default_rng(r))
        sampled += len(grasps)
    sample_s = time.perf_counter() - start
    start = time.perf_counter()
    crops = 0
    for _ in range(max(1, repeats // 5)):
        for g in grasps:
            crop(depth, g)
            crops += 1
    crop_s = time.perf_counter() - start
    print("grasps_per_s=%.1f crops_per_s=%.1f edges=%d grasps=%d" % (sampled / sample_s, crops / crop_s, edges, len(grasps)))


if __name__ == "__main__":
    main()
