"""Private helpers shared across litterlab: input checks (:mod:`.validate`), atomic file writes
(:mod:`.io`), the local process pool (:mod:`.parallel`), the one open3d import (:mod:`.o3d`),
where the shipped data lives (:mod:`.paths`), angle wrapping (:mod:`.angles`) and a row-wise
argmax (:mod:`.arrays`).

Nothing here is public API; the subpackages import what they need from these modules directly.
"""
