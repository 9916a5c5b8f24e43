"""The independent reference for graspscope's confusion metrics: samples made with numpy, and every
metric recomputed with scikit-learn (numpy for the calibration table), keyed as metrics.json is.
Imported by the tests of sessions::confusion_metrics and of export's confusion_json."""
import math
import warnings

import numpy as np
from sklearn.metrics import (accuracy_score, cohen_kappa_score, confusion_matrix,
                             precision_recall_fscore_support)

CALIBRATION_BINS = 10


def make_samples(d, classes, n, seed, never_true=None, never_predicted=None, only_true=None,
                 only_predicted=None):
    """Writes truth.npy (int64 ids), logits.npy and probs.npy (n x K float64, the true class
    favoured) and pred.npy (the argmax). A class never_true has no true samples; a class
    never_predicted is never the argmax (its probability is about e^-50). A class only_true is
    every sample's truth, a class only_predicted every sample's argmax (a constant rater)."""
    rng = np.random.default_rng(seed)
    weights = np.ones(classes)
    if never_true is not None:
        weights[never_true] = 0
    if only_true is not None:
        weights[:] = 0
        weights[only_true] = 1
    truth = rng.choice(classes, size=n, p=weights / weights.sum())
    logits = rng.normal(size=(n, classes))
    logits[np.arange(n), truth] += 1.5
    if never_predicted is not None:
        logits[:, never_predicted] -= 50
    if only_predicted is not None:
        logits[:, only_predicted] += 50
    probs = np.exp(logits - logits.max(axis=1, keepdims=True))
    probs /= probs.sum(axis=1, keepdims=True)
    np.save(d + "/truth.npy", truth.astype(np.int64))
    np.save(d + "/logits.npy", logits)
    np.save(d + "/probs.npy", probs)
    np.save(d + "/pred.npy", logits.argmax(axis=1).astype(np.int64))


def kappa(t, p, labels, weights, undefined, key):
    """cohen_kappa_score; where it is NaN (0/0, for which scikit-learn warns) None, and key is
    added to undefined."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        k = cohen_kappa_score(t, p, labels=labels, weights=weights)
    if math.isnan(k):
        assert caught, "scikit-learn warns where kappa is 0/0"
        undefined.append(key)
        return None
    return k


def reference(d, classes, probabilities):
    """The metrics of truth.npy against pred.npy (and with probabilities, probs.npy's calibration
    over 10 bins of E = sum_k p_k z_k): sklearn's definitions, zero_division=0, all K classes.
    A metric scikit-learn gives as NaN is None (null), and "warnings" lists those metrics' keys:
    mismatches checks that metrics.json's warnings name each of them."""
    t = np.load(d + "/truth.npy")
    p = np.load(d + "/pred.npy")
    labels = list(range(classes))
    undefined = []
    pr, rc, f1, support = precision_recall_fscore_support(t, p, labels=labels, zero_division=0)
    r = {
        "samples": len(t),
        "classes": classes,
        "names": ["%.1f" % z for z in np.linspace(0, 1, classes)],
        "matrix": confusion_matrix(t, p, labels=labels).tolist(),
        "row_normalised": confusion_matrix(t, p, labels=labels, normalize="true").tolist(),
        "column_normalised": confusion_matrix(t, p, labels=labels, normalize="pred").tolist(),
        "accuracy": accuracy_score(t, p),
        "mae": float(np.abs(t - p).mean()),
        "off_by_one": float((np.abs(t - p) <= 1).mean()),
        "qwk": kappa(t, p, labels, "quadratic", undefined, "qwk"),
        "kappa_linear": kappa(t, p, labels, "linear", undefined, "kappa_linear"),
        "per_class": [{"precision": pr[c], "recall": rc[c], "f1": f1[c],
                       "support": int(support[c])} for c in labels],
        "difference_counts": np.bincount(p - t + classes - 1,
                                         minlength=2 * classes - 1).tolist(),
        "warnings": undefined,
    }
    if probabilities:
        z = np.linspace(0, 1, classes)
        e = np.load(d + "/probs.npy") @ z
        b = np.clip((e * CALIBRATION_BINS).astype(int), 0, CALIBRATION_BINS - 1)
        bins, error = [], 0.0
        for i in range(CALIBRATION_BINS):
            sel = b == i
            mean_e = float(e[sel].mean()) if sel.any() else 0.0
            mean_z = float(z[t[sel]].mean()) if sel.any() else 0.0
            bins.append({"lo": i / CALIBRATION_BINS, "hi": (i + 1) / CALIBRATION_BINS,
                         "count": int(sel.sum()), "mean_expected": mean_e,
                         "mean_true_value": mean_z})
            error += sel.sum() * abs(mean_e - mean_z) / len(t)
        r["calibration"] = {"bins": bins, "error": error}
    return r


def mismatches(found, expected, where="", tolerance=1e-9):
    """Where found (e.g. a metrics.json read back) differs from expected: keys, lengths, text,
    numbers beyond tolerance; "warnings" must name each undefined metric of expected's, and be
    empty where none is."""
    if where == ".warnings":
        if not isinstance(found, list) or bool(found) != bool(expected):
            return [f"{where}: {found} for undefined metrics {expected}"]
        return [f"{where}: {found} does not name {k}" for k in expected
                if not any(k in line for line in found)]
    if isinstance(expected, dict):
        if not isinstance(found, dict) or set(found) != set(expected):
            return [f"{where}: keys {sorted(found) if isinstance(found, dict) else found} "
                    f"!= {sorted(expected)}"]
        return [m for k in expected for m in mismatches(found[k], expected[k], f"{where}.{k}",
                                                        tolerance)]
    if isinstance(expected, list):
        if not isinstance(found, list) or len(found) != len(expected):
            return [f"{where}: {found} != {expected}"]
        return [m for i, (a, b) in enumerate(zip(found, expected))
                for m in mismatches(a, b, f"{where}[{i}]", tolerance)]
    if isinstance(expected, (str, type(None))) or isinstance(found, (str, type(None))):
        return [] if found == expected else [f"{where}: {found!r} != {expected!r}"]
    return [] if abs(found - expected) <= tolerance else [f"{where}: {found} != {expected}"]
