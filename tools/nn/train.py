"""Behaviour-cloning regression for the `nn` outer controller (docs/nn.md).

Reads the demonstrations `cyb-nn train` wrote (little-endian float32 rows: the policy's features,
then its label [T/m, wx, wy, wz]), normalises inputs and outputs by the training set's mean and
standard deviation, fits a 2-hidden-layer tanh MLP with Adam (scikit-learn's MLPRegressor), and
prints one JSON object: the normalisation, the layers (W row-major, one row per output), and the
training and validation losses. Seeded: the same data and seed give the same weights.
"""

import argparse
import json
import os
import sys
import time

# One thread, so the arithmetic (and so the weights) does not depend on the machine's core count.
for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[var] = "1"

import numpy as np  # noqa: E402
from sklearn.neural_network import MLPRegressor  # noqa: E402


def load(path, features, outputs):
    raw = np.fromfile(path, dtype="<f4")
    width = features + outputs
    if raw.size % width != 0:
        sys.exit(f"{path}: {raw.size} floats is not a whole number of rows of {width}")
    rows = raw.reshape(-1, width).astype(np.float64)
    return rows[:, :features], rows[:, features:]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--train", required=True)
    ap.add_argument("--val", required=True)
    ap.add_argument("--features", type=int, required=True)
    ap.add_argument("--outputs", type=int, required=True)
    ap.add_argument("--hidden", type=int, nargs=2, default=[64, 64])
    ap.add_argument("--epochs", type=int, default=200)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--activation", choices=["tanh", "relu"], default="tanh")
    args = ap.parse_args()

    x, y = load(args.train, args.features, args.outputs)
    xv, yv = load(args.val, args.features, args.outputs)
    if len(x) == 0 or len(xv) == 0:
        sys.exit(f"empty data: {len(x)} training rows, {len(xv)} validation rows")

    x_mean, x_std = x.mean(axis=0), x.std(axis=0)
    # A feature that never moved in training (a constant cos, say) keeps unit scale.
    x_std = np.where(x_std < 1e-3, 1.0, x_std)
    y_mean, y_std = y.mean(axis=0), y.std(axis=0)
    y_std = np.where(y_std < 1e-3, 1.0, y_std)
    xn, yn = (x - x_mean) / x_std, (y - y_mean) / y_std
    xvn, yvn = (xv - x_mean) / x_std, (yv - y_mean) / y_std

    net = MLPRegressor(
        hidden_layer_sizes=tuple(args.hidden),
        activation=args.activation,
        solver="adam",
        alpha=1e-6,
        batch_size=256,
        learning_rate_init=1e-3,
        max_iter=args.epochs,
        shuffle=True,
        random_state=args.seed,
        tol=0.0,
        n_iter_no_change=args.epochs + 1,
    )
    started = time.time()
    net.fit(xn, yn)
    seconds = time.time() - started

    def mse(a, b):
        return float(np.mean((a - b) ** 2))

    train_loss = mse(net.predict(xn), yn)
    val_loss = mse(net.predict(xvn), yvn)
    # Per output, in physical units: the RMS of the label error on the validation set.
    val_rms = np.sqrt(np.mean(((net.predict(xvn) * y_std + y_mean) - yv) ** 2, axis=0))

    layers = [
        {"weights": w.T.astype(np.float32).tolist(), "bias": b.astype(np.float32).tolist()}
        for w, b in zip(net.coefs_, net.intercepts_)
    ]
    json.dump(
        {
            "input_offset": x_mean.astype(np.float32).tolist(),
            "input_scale": (1.0 / x_std).astype(np.float32).tolist(),
            "output_offset": y_mean.astype(np.float32).tolist(),
            "output_scale": y_std.astype(np.float32).tolist(),
            "activation": args.activation,
            "layers": layers,
            "train_rows": int(len(x)),
            "val_rows": int(len(xv)),
            "epochs": int(net.n_iter_),
            "train_loss": train_loss,
            "val_loss": val_loss,
            "val_rms_per_output": val_rms.tolist(),
            "loss_curve": [float(v) for v in net.loss_curve_],
            "fit_seconds": seconds,
            "sklearn_version": __import__("sklearn").__version__,
            "numpy_version": np.__version__,
        },
        sys.stdout,
    )


if __name__ == "__main__":
    main()
