#!/usr/bin/python3
"""The Python peer of bench/confusion_figure.sh: scikit-learn's ConfusionMatrixDisplay drawn by
matplotlib (Agg) and saved as PNG, the way researchers make Figure 4.11 in Python.

    /usr/bin/python3 bench/confusion_matplotlib.py TRUTH.npy PRED.npy OUT.png
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from sklearn.metrics import ConfusionMatrixDisplay, accuracy_score, cohen_kappa_score  # noqa: E402


def main(argv):
    truth, pred = np.load(argv[1]), np.load(argv[2])
    labels = list(range(6))
    fig, ax = plt.subplots(figsize=(6.4, 5.4))
    ConfusionMatrixDisplay.from_predictions(truth, pred, labels=labels,
                                            display_labels=["%.1f" % (k / 5) for k in labels],
                                            normalize="true", values_format=".1%", ax=ax,
                                            cmap="viridis")
    ax.set_xlabel("predicted bin")
    ax.set_ylabel("true bin")
    ax.set_title("accuracy %.3f, MAE %.3f bins, QWK %.3f" % (
        accuracy_score(truth, pred), np.abs(truth - pred).mean(),
        cohen_kappa_score(truth, pred, labels=labels, weights="quadratic")))
    fig.savefig(argv[3], dpi=100)


if __name__ == "__main__":
    main(sys.argv)
