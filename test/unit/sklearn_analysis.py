#!/usr/bin/env python3
"""Second method for test_analysis: scikit-learn (Debian's python3-sklearn) on the test's data.

usage: sklearn_analysis.py MODE IN_CSV OUT_CSV [ARG]
  pca     IN: n x d data                 OUT: n x 2 PCA scores
  isomap  IN: n x d data, ARG neighbours OUT: n x 2 embedding
  lle     IN: n x d data, ARG neighbours OUT: n x 2 embedding (standard, dense, reg 1e-3)
  joint   IN: n x n squared distances, ARG perplexity   OUT: n x n t-SNE joint probabilities
  kmeans  IN: n x d data, ARG k          OUT: labels (one row), then the inertia
  ari     IN: rows of label pairs (a row, b row, ...)   OUT: one ARI per pair
  silhouette IN: n x (d + 1) data with the label last   OUT: the mean silhouette
"""
import sys

import numpy as np


def main():
    mode, src, dst = sys.argv[1:4]
    arg = sys.argv[4] if len(sys.argv) > 4 else None
    x = np.loadtxt(src, delimiter=",", ndmin=2)
    if mode == "pca":
        from sklearn.decomposition import PCA

        y = PCA(n_components=2, svd_solver="full").fit_transform(x)
    elif mode == "isomap":
        from sklearn.manifold import Isomap

        y = Isomap(n_neighbors=int(arg), n_components=2, eigen_solver="dense").fit_transform(x)
    elif mode == "lle":
        from sklearn.manifold import LocallyLinearEmbedding

        y = LocallyLinearEmbedding(n_neighbors=int(arg), n_components=2, reg=1e-3, eigen_solver="dense",
                                   method="standard").fit_transform(x)
    elif mode == "joint":
        from scipy.spatial.distance import squareform
        from sklearn.manifold._t_sne import _joint_probabilities

        y = squareform(_joint_probabilities(x, float(arg), 0))
    elif mode == "kmeans":
        from sklearn.cluster import KMeans

        km = KMeans(n_clusters=int(arg), n_init=10, random_state=0).fit(x)
        y = np.vstack([km.labels_.astype(float), np.full(len(km.labels_), km.inertia_)])
    elif mode == "ari":
        from sklearn.metrics import adjusted_rand_score

        y = np.array([[adjusted_rand_score(x[i], x[i + 1])] for i in range(0, len(x), 2)])
    elif mode == "silhouette":
        from sklearn.metrics import silhouette_score

        y = np.array([[silhouette_score(x[:, :-1], x[:, -1].astype(int))]])
    else:
        sys.exit("unknown mode " + mode)
    np.savetxt(dst, np.atleast_2d(y), delimiter=",", fmt="%.17g")


if __name__ == "__main__":
    main()
