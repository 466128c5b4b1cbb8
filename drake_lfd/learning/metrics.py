"""Scores of the thesis's chapter 5: classification of primitives, regression of poses."""

import numpy as np


def classification_scores(true, predicted, classes):
    """Accuracy and macro-averaged precision, recall and F1 over `classes`.

    A class never predicted has precision 0 (and one absent from `true` recall 0), as in
    scikit-learn with zero_division=0.
    """
    true, predicted = np.asarray(true).ravel(), np.asarray(predicted).ravel()
    precision, recall, f1 = [], [], []
    for c in classes:
        tp = np.sum((predicted == c) & (true == c))
        p = tp / max(np.sum(predicted == c), 1)
        r = tp / max(np.sum(true == c), 1)
        precision.append(p)
        recall.append(r)
        f1.append(0.0 if p + r == 0 else 2 * p * r / (p + r))
    return {"accuracy": float(np.mean(true == predicted)), "precision": float(np.mean(precision)),
            "recall": float(np.mean(recall)), "f1": float(np.mean(f1))}


def regression_scores(true, predicted):
    """MSE, RMSE (over all samples and dimensions) and the variance of the predictions
    (thesis eq. 5.7, per dimension, averaged)."""
    true, predicted = np.asarray(true), np.asarray(predicted)
    mse = float(np.mean((true - predicted) ** 2))
    flat = predicted.reshape(-1, predicted.shape[-1])
    return {"mse": mse, "rmse": float(np.sqrt(mse)), "variance": float(np.mean(flat.var(axis=0)))}
