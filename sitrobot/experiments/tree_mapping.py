"""A finer mapping f: a small decision tree over interdependence space, learned from outcomes.

The paper splits the space into three areas and expects that "increasing the size of the domain and
codomain of f" would do better. `fit_tree` learns, from training matrices, axis-aligned splits on
(alpha_R, alpha_H, beta, delta, gamma_star) and the best of the nine transformations in every leaf:
each split is the one (over `bins` quantile thresholds per feature) that most increases the summed
robot outcome of acting, on each side, by that side's best transformation. Growth is greedy and
top-down, so the tree of depth d is the deepest tree cut at level d (`truncated`). No ML dependency.

A `TreeMapping` stands wherever a `Mapping` does (decide, decide_batch): it has `area_names` (one per
leaf), `area(location)`, `areas(location_arrays)` and `transformation(area)`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from sitrobot.situation import TRANSFORMATION_NAMES, Location, LocationArrays

FEATURES: tuple[str, ...] = ("alpha_robot", "alpha_human", "beta", "delta", "gamma_star")
# Undefined (0/0) values: alpha of a person whose outcomes never vary counts as 0 (as the paper's
# areas do, see sitrobot.situation.mapping); beta, delta, gamma_star of a constant situation as 0.
UNDEFINED_AS = 0.0


def feature_matrix(location: LocationArrays) -> np.ndarray:
    """(N, 5) features in FEATURES order, undefined values replaced by UNDEFINED_AS."""
    x = np.stack([np.asarray(getattr(location, name), dtype=np.float64) for name in FEATURES], axis=-1)
    return np.where(np.isnan(x), UNDEFINED_AS, x)


@dataclass(frozen=True)
class Node:
    """A split (x[feature] < threshold goes left) or, with feature -1, a leaf; `best` is the
    transformation (index into TRANSFORMATION_NAMES) of greatest summed outcome on the node's samples."""

    feature: int
    threshold: float
    left: int
    right: int
    best: int
    level: int


@dataclass(frozen=True)
class TreeMapping:
    """A learned f: the tree's leaves are the areas, each mapped to one transformation."""

    nodes: tuple[Node, ...]
    depth: int  # nodes at this level act as leaves

    def _is_leaf(self, n: Node) -> bool:
        return n.feature < 0 or n.level >= self.depth

    def _leaves(self) -> list[tuple[int, str]]:
        """(node index, rule) of every leaf, depth-first, left before right."""
        out: list[tuple[int, str]] = []

        def walk(i: int, conditions: tuple[str, ...]) -> None:
            n = self.nodes[i]
            if self._is_leaf(n):
                out.append((i, " and ".join(conditions) or "everywhere"))
                return
            name = FEATURES[n.feature]
            walk(n.left, (*conditions, f"{name} < {n.threshold:.3f}"))
            walk(n.right, (*conditions, f"{name} >= {n.threshold:.3f}"))

        walk(0, ())
        return out

    def truncated(self, depth: int) -> TreeMapping:
        return TreeMapping(self.nodes, min(depth, self.depth))

    @property
    def area_names(self) -> tuple[str, ...]:
        return tuple(f"leaf_{k}" for k in range(len(self._leaves())))

    @property
    def leaves(self) -> tuple[str, ...]:
        """The transformation of each leaf."""
        return tuple(TRANSFORMATION_NAMES[self.nodes[i].best] for i, _ in self._leaves())

    def leaf_of(self, x: np.ndarray) -> np.ndarray:
        """Leaf index (into area_names) of each row of an (N, 5) feature matrix."""
        leaf_index = np.full(len(self.nodes), -1)
        for k, (i, _) in enumerate(self._leaves()):
            leaf_index[i] = k
        inner = np.array([not self._is_leaf(n) for n in self.nodes])
        feature = np.array([max(n.feature, 0) for n in self.nodes])
        threshold = np.array([n.threshold for n in self.nodes])
        left = np.array([n.left for n in self.nodes])
        right = np.array([n.right for n in self.nodes])
        node = np.zeros(len(x), dtype=np.int64)
        rows = np.arange(len(x))
        for _ in range(self.depth):
            go_left = x[rows, feature[node]] < threshold[node]
            node = np.where(inner[node], np.where(go_left, left[node], right[node]), node)
        return leaf_index[node]

    def areas(self, location: LocationArrays, out: np.ndarray | None = None) -> np.ndarray:
        codes = self.leaf_of(feature_matrix(location))
        if out is not None:
            out[...] = codes
            return out
        return codes

    def area(self, location: Location) -> str:
        arrays = LocationArrays(*(np.array([np.nan if v is None else v]) for v in location.as_tuple()))
        return self.area_names[int(self.areas(arrays)[0])]

    def transformation(self, area: str) -> str:
        names = self.area_names
        if area not in names:
            raise ValueError(f"unknown area {area!r}; areas: {', '.join(names)}")
        return self.leaves[names.index(area)]

    def describe(self) -> str:
        return "\n".join(f"{rule} -> {TRANSFORMATION_NAMES[self.nodes[i].best]}"
                         for i, rule in self._leaves())

    def to_dict(self) -> dict[str, Any]:
        return {"leaves": [{"rule": rule, "transformation": TRANSFORMATION_NAMES[self.nodes[i].best]}
                           for i, rule in self._leaves()]}


def _edges(x: np.ndarray, bins: int) -> list[np.ndarray]:
    """Per feature, the distinct interior quantile thresholds."""
    qs = np.linspace(0, 1, bins + 1)[1:-1]
    return [np.unique(np.quantile(x[:, f], qs)) for f in range(x.shape[1])]


def fit_tree(x: np.ndarray, y: np.ndarray, depth: int, min_leaf: int = 200, bins: int = 64) -> TreeMapping:
    """Learn a tree of at most `depth` levels: x (N, 5) features, y (N, 9) robot outcomes per
    transformation (TRANSFORMATION_NAMES order); every side of a split keeps >= min_leaf samples."""
    edges = _edges(x, bins)
    codes = np.stack([np.searchsorted(edges[f], x[:, f], side="right") for f in range(x.shape[1])], axis=1)
    n_types = y.shape[1]
    nodes: list[Node | None] = []

    def best_split(idx: np.ndarray) -> tuple[int, float]:
        ys = y[idx]
        total = ys.sum(axis=0)
        parent = total.max()
        best_gain, best = 1e-9, (-1, 0.0)
        for f, e in enumerate(edges):
            c = codes[idx, f]
            k = len(e) + 1
            counts = np.bincount(c, minlength=k)
            sums = np.stack([np.bincount(c, weights=ys[:, t], minlength=k) for t in range(n_types)], axis=1)
            left = np.cumsum(sums, axis=0)[:-1]  # samples with code <= b go left of threshold e[b]
            n_left = np.cumsum(counts)[:-1]
            ok = (n_left >= min_leaf) & (len(idx) - n_left >= min_leaf)
            if not ok.any():
                continue
            gain = np.where(ok, left.max(axis=1) + (total - left).max(axis=1) - parent, -np.inf)
            b = int(np.argmax(gain))
            if gain[b] > best_gain:
                best_gain, best = float(gain[b]), (f, float(e[b]))
        return best

    def grow(idx: np.ndarray, level: int) -> int:
        me = len(nodes)
        nodes.append(None)
        best = int(np.argmax(y[idx].sum(axis=0)))
        feature, threshold = (-1, 0.0)
        if level < depth and len(idx) >= 2 * min_leaf:
            feature, threshold = best_split(idx)
        if feature < 0:
            nodes[me] = Node(-1, 0.0, -1, -1, best, level)
            return me
        go_left = x[idx, feature] < threshold
        left = grow(idx[go_left], level + 1)
        right = grow(idx[~go_left], level + 1)
        nodes[me] = Node(feature, threshold, left, right, best, level)
        return me

    grow(np.arange(len(x)), 0)
    return TreeMapping(tuple(n for n in nodes if n is not None), depth)
