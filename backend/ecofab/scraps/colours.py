"""Colour of scraps and colour distances (colour-science), and binning by hierarchical clustering (scipy).

Colours are sRGB triples in 0..1. Lab is CIE 1976 L*a*b* under D65; colour differences follow the CIE 1994
formula with the textile weights (k_L = 2, K_1 = 0.048, K_2 = 0.014), as ScrapPack (seed section 5.4.2) does.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from typing import Literal

import numpy as np
from scipy.cluster.hierarchy import fcluster, linkage
from scipy.spatial.distance import squareform

from .tolerances import KMEANS_EPS

with warnings.catch_warnings():  # colour warns at import when matplotlib is absent; harmless
    warnings.simplefilter("ignore")
    import colour

__all__ = ["Criterion", "bin_scraps", "distance_matrix", "dominant_colour", "rgb_to_hsv", "rgb_to_lab",
           "silhouette", "suggest_bin_count"]

Criterion = Literal["tone", "brightness", "colour"]


def rgb_to_lab(rgb: np.ndarray) -> np.ndarray:
    """Convert sRGB to CIE Lab (D65).

    Parameters
    ----------
    rgb : (..., 3) float ndarray
        sRGB, 0..1.

    Returns
    -------
    (..., 3) float ndarray
        L* (0..100), a*, b*.
    """
    rgb = np.clip(np.asanyarray(rgb, dtype=np.float64), 0.0, 1.0)
    return colour.XYZ_to_Lab(colour.sRGB_to_XYZ(rgb))


def rgb_to_hsv(rgb: np.ndarray) -> np.ndarray:
    """Convert sRGB to HSV.

    Parameters
    ----------
    rgb : (..., 3) float ndarray
        sRGB, 0..1.

    Returns
    -------
    (..., 3) float ndarray
        Hue as a fraction of the circle, saturation and value, all 0..1.
    """
    return colour.RGB_to_HSV(np.clip(np.asanyarray(rgb, dtype=np.float64), 0.0, 1.0))


def dominant_colour(pixels: np.ndarray, k: int = 3, seed: int = 0) -> np.ndarray:
    """The centre of the largest of ``k`` k-means clusters of some pixels.

    Callers pass a downsampled image: a few thousand pixels give the same answer as millions.

    Parameters
    ----------
    pixels : (n, 3) float ndarray
        sRGB, 0..1.
    k : int
        Clusters (fewer when the pixels have fewer distinct colours).
    seed : int
        OpenCV's k-means seed (one seed, one answer).

    Returns
    -------
    (3,) float ndarray
        sRGB, 0..1.
    """
    import cv2

    px = np.asanyarray(pixels, dtype=np.float32).reshape(-1, 3)
    if len(px) == 0:
        raise ValueError("dominant_colour needs at least one pixel")
    k = min(k, len(np.unique(px, axis=0)))
    if k <= 1:
        return px.mean(axis=0).astype(np.float64)
    cv2.setRNGSeed(seed)
    criteria = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 50, KMEANS_EPS)
    _, labels, centres = cv2.kmeans(px, k, None, criteria, 3, cv2.KMEANS_PP_CENTERS)
    largest = np.bincount(labels.ravel(), minlength=k).argmax()
    return centres[largest].astype(np.float64)


def distance_matrix(rgb: np.ndarray, criterion: Criterion) -> np.ndarray:
    """Pairwise colour distances.

    ``tone``: circular hue difference (0..0.5); ``brightness``: |ΔV| of HSV value (0..1, not circular);
    ``colour``: CIE 1994 textile ΔE on Lab.

    Parameters
    ----------
    rgb : (n, 3) float ndarray
        sRGB, 0..1.
    criterion : {"tone", "brightness", "colour"}

    Returns
    -------
    (n, n) float ndarray
        Symmetric, zero on the diagonal.
    """
    rgb = np.asanyarray(rgb, dtype=np.float64).reshape(-1, 3)
    if criterion == "tone":
        h = rgb_to_hsv(rgb)[:, 0]
        d = np.abs(h[:, None] - h[None, :])
        return np.minimum(d, 1.0 - d)
    if criterion == "brightness":
        v = rgb_to_hsv(rgb)[:, 2]
        return np.abs(v[:, None] - v[None, :])
    if criterion == "colour":
        lab = rgb_to_lab(rgb)
        a = np.repeat(lab[:, None, :], len(lab), axis=1)
        b = np.repeat(lab[None, :, :], len(lab), axis=0)
        d = colour.delta_E(a, b, method="CIE 1994", textiles=True)
        return np.maximum((d + d.T) / 2.0, 0.0)  # CIE94 is not symmetric; clustering needs a metric-like matrix
    raise ValueError(f"criterion must be tone, brightness or colour, not {criterion!r}")


def _clusters(dist: np.ndarray, k: int) -> np.ndarray:
    tree = linkage(squareform(dist, checks=False), method="average")
    return fcluster(tree, t=k, criterion="maxclust") - 1


def silhouette(dist: np.ndarray, labels: np.ndarray) -> float:
    """The mean silhouette width of a clustering.

    Parameters
    ----------
    dist : (n, n) float ndarray
        Precomputed distances.
    labels : (n,) int ndarray
        The cluster of each point.

    Returns
    -------
    float
        In -1..1 (higher: tighter, better separated clusters).
    """
    labels = np.asanyarray(labels)
    n = len(labels)
    scores = np.zeros(n)
    for i in range(n):
        same = labels == labels[i]
        if same.sum() <= 1:
            continue  # a singleton scores 0 by convention
        a = dist[i, same & (np.arange(n) != i)].mean()
        b = min(dist[i, labels == c].mean() for c in np.unique(labels) if c != labels[i])
        scores[i] = (b - a) / max(a, b) if max(a, b) > 0 else 0.0
    return float(scores.mean())


def suggest_bin_count(dist: np.ndarray, k_max: int = 10) -> int:
    """The number of bins whose average-linkage clustering has the best silhouette width.

    Parameters
    ----------
    dist : (n, n) float ndarray
        The symmetric colour distances between the n scraps (:func:`distance_matrix`).
    k_max : int
        The most bins tried.

    Returns
    -------
    int
        In 2..k_max (fewer when there are fewer scraps).
    """
    n = len(dist)
    if n <= 2:
        return 1
    candidates = range(2, min(k_max, n - 1) + 1)
    return max(candidates, key=lambda k: (round(silhouette(dist, _clusters(dist, k)), 9), -k))


def bin_scraps(rgb: Sequence[Sequence[float]], criterion: Criterion,
               n_bins: int | None = None) -> tuple[list[int], int]:
    """Group colours into bins.

    Bins are numbered by ascending mean hue / value / lightness, so "bin 0" is the reddest, darkest or
    darkest-Lab group respectively.

    Parameters
    ----------
    rgb : (n, 3) sequence of float
        sRGB, 0..1, one colour per scrap.
    criterion : {"tone", "brightness", "colour"}
    n_bins : int or None
        Bins to make; None picks the count with :func:`suggest_bin_count`.

    Returns
    -------
    labels : list of n int
        The bin of each colour.
    bins : int
        The bins used.
    """
    rgb = np.asanyarray(rgb, dtype=np.float64).reshape(-1, 3)  # type: ignore[assignment]
    n = len(rgb)
    if n == 0:
        return [], 0
    dist = distance_matrix(rgb, criterion)  # type: ignore[arg-type]
    k = suggest_bin_count(dist) if n_bins is None else max(1, min(int(n_bins), n))
    labels = np.zeros(n, dtype=int) if k == 1 else _clusters(dist, k)
    hsv = rgb_to_hsv(rgb)  # type: ignore[arg-type]
    key = {"tone": hsv[:, 0], "brightness": hsv[:, 2], "colour": rgb_to_lab(rgb)[:, 0]}[criterion]  # type: ignore[arg-type]
    order = sorted(np.unique(labels), key=lambda c: key[labels == c].mean())
    remap = {old: new for new, old in enumerate(order)}
    return [remap[c] for c in labels], len(order)
