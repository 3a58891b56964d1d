import math

import numpy as np
import pytest

import litterlab as ll
from litterlab.mapping.voxelmap import CLAMP, probability


def test_band_layout(scene1):
    m = ll.VoxelMap.from_scene(scene1)
    assert m.shape == (3, 120, 165)
    assert m.size == 59400
    c = m.centers
    floor = scene1.height(c[:, 0], c[:, 1])
    above = c[:, 2] - floor
    assert (above > 0).all()
    assert (above <= 0.6 + 1e-9).all()
    assert np.allclose(m.b, 0.5)
    # centres sit on the global 0.2 m lattice, as OctoMap keys do
    k = c / 0.2 - 0.5
    assert np.allclose(k, np.round(k), atol=1e-9)
    assert np.allclose(m.keys() * 0.2 + 0.1, c)


def test_object_voxels_lie_inside_their_objects(scene1):
    m = ll.VoxelMap.from_scene(scene1)
    assert len(m.object_voxels) == 11
    for o, idx in zip(scene1.objects, m.object_voxels, strict=True):
        assert idx.size >= 4
        assert o.contains(m.centers[idx]).all()
    assert m.occupied.sum() == sum(ix.size for ix in m.object_voxels)


def test_eq1_by_hand(small):
    m = ll.VoxelMap.from_scene(small)
    idx = np.array([0, 1, 2, 3])
    z = np.array([True, False, True, False])
    m.update(idx, z, np.full(4, 0.8), np.full(4, 0.1))
    # b' = P(z|m=1) b / (P(z|m=0)(1-b) + P(z|m=1) b) with b = 0.5
    assert m.b[0] == pytest.approx(0.8 / 0.9)
    assert m.b[1] == pytest.approx(0.2 / 1.1)
    # a second update starts from the first posterior
    m.update(idx[:1], z[:1], np.array([0.6]), np.array([0.3]))
    b = 0.8 / 0.9
    assert m.b[0] == pytest.approx(0.6 * b / (0.3 * (1 - b) + 0.6 * b))
    assert np.allclose(m.b[4:], 0.5)


def test_fusion_order_is_commutative_in_value(small):
    a, b = ll.VoxelMap.from_scene(small), ll.VoxelMap.from_scene(small)
    idx, z = np.arange(10), np.arange(10) % 2 == 0
    a.update(idx, z, np.full(10, 0.9), np.full(10, 0.2))  # sonar, then camera
    a.update(idx, ~z, np.full(10, 0.7), np.full(10, 0.05))
    b.update(idx, ~z, np.full(10, 0.7), np.full(10, 0.05))
    b.update(idx, z, np.full(10, 0.9), np.full(10, 0.2))
    assert np.allclose(a.b, b.b)


def test_eq2_by_hand(small):
    m = ll.VoxelMap.from_scene(small)
    assert m.entropy()[0] == pytest.approx(math.log(2))
    m.logodds[0] = math.log(0.9 / 0.1)
    assert m.entropy()[0] == pytest.approx(-(0.9 * math.log(0.9) + 0.1 * math.log(0.1)))


def test_clamping_keeps_probabilities_off_0_and_1(small):
    m = ll.VoxelMap.from_scene(small)
    idx = np.arange(5)
    for _ in range(200):
        m.update(idx, np.ones(5, bool), np.full(5, 0.99), np.full(5, 0.01))
    assert np.allclose(m.b[idx], CLAMP[1])
    assert (m.b < 1).all()
    for _ in range(400):
        m.update(idx, np.zeros(5, bool), np.full(5, 0.99), np.full(5, 0.01))
    assert np.allclose(m.b[idx], CLAMP[0])
    assert (m.b > 0).all()
    assert np.isfinite(m.entropy()).all()
    # a confident voxel can still be talked back: one contrary measurement moves it
    before = m.b[0]
    m.update(idx[:1], np.ones(1, bool), np.array([0.99]), np.array([0.01]))
    assert m.b[0] > before


def test_extreme_and_uninformative_tables(small):
    m = ll.VoxelMap.from_scene(small)
    m.update(np.arange(3), np.array([True, False, True]), np.array([1.0, 1.0, 0.3]), np.array([0.0, 0.0, 0.3]))
    assert np.isfinite(m.logodds).all()
    assert m.b[2] == pytest.approx(0.5)  # t_hat == f_hat: no information, no change
    with pytest.raises(ValueError, match="shape"):
        m.update(np.arange(3), np.ones(2, bool), np.full(3, 0.5), np.full(3, 0.5))


def test_found_rule(small):
    m = ll.VoxelMap.from_scene(small)
    assert not m.found().any()
    m.logodds[m.object_voxels[1][0]] = math.log(0.96 / 0.04)
    assert m.found().tolist() == [False, True]
    assert m.found(threshold=0.97).tolist() == [False, False]
    free = np.flatnonzero(~m.occupied)[:100]
    m.logodds[free] = 5.0  # litter-like belief where there is none does not "find" anything
    assert m.found().tolist() == [False, True]


def test_object_logodds_is_each_objects_largest_voxel_logodds(small):
    m = ll.VoxelMap.from_scene(small)
    m.logodds[:] = np.random.default_rng(3).uniform(-6.0, 6.0, m.size)
    want = [m.logodds[ix].max() for ix in m.object_voxels]
    assert m.object_logodds().tolist() == want
    # the beliefs scripts/forgetting.py reads: the same numbers as the map's own b per voxel
    assert probability(m.object_logodds()).tolist() == [m.b[ix].max() for ix in m.object_voxels]
    assert m.found(0.9).tolist() == [w > math.log(9.0) for w in want]


def test_objects_need_a_voxel(small_dict):
    small_dict["objects"] = [{"class": "cube", "center": [10, 10, -20.4], "size": 0.2}]
    with pytest.raises(ValueError):
        ll.VoxelMap.from_scene(ll.Scene.from_dict(small_dict))


def test_open3d_export(small):
    pytest.importorskip("open3d")
    m = ll.VoxelMap.from_scene(small)
    m.logodds[m.object_voxels[0]] = 3.0
    pc = m.to_pointcloud(0.5)
    assert len(pc.points) == m.object_voxels[0].size
    vg = m.to_voxelgrid(0.5)
    assert len(vg.get_voxels()) == m.object_voxels[0].size


def test_copy_and_reset(small):
    m = ll.VoxelMap.from_scene(small)
    m.logodds[:10] = 2.0
    c = m.copy()
    c.logodds[:10] = -2.0
    assert (m.logodds[:10] == 2.0).all()
    assert c.object_voxels is m.object_voxels
    m.reset()
    assert np.allclose(m.b, 0.5)
    assert (c.logodds[:10] == -2.0).all()


def test_octomap_round_trip(small, tmp_path, rng):
    pyoctomap = pytest.importorskip("pyoctomap")
    m = ll.VoxelMap.from_scene(small)
    m.logodds[:] = np.clip(rng.normal(0, 2, m.size), -6.9, 6.9)
    path = m.to_octomap(tmp_path / "map.ot")
    assert path.read_bytes().startswith(b"# Octomap OcTree file")
    tree = pyoctomap.OcTree(0.1).read(str(path))
    assert tree.getResolution() == pytest.approx(0.2)
    assert tree.getNumLeafNodes() == m.size
    c = m.centers
    sample = np.arange(0, m.size, 113)
    back = np.array([tree.search(tuple(c[i])).getLogOdds() for i in sample])
    assert np.allclose(back, m.logodds[sample], atol=1e-5)  # same occupancy, voxel for voxel
    bt = m.to_octomap(tmp_path / "map.bt")
    viewer = pyoctomap.OcTree(0.2)
    assert viewer.readBinary(str(bt))
    assert viewer.getNumLeafNodes() > 0
    with pytest.raises(ValueError, match=r"\.ot"):
        m.to_octomap(tmp_path / "map.xyz")


def test_a_repeated_index_gets_one_update_per_appearance(small):
    m = ll.VoxelMap.from_scene(small)
    m.update([0, 0], [True, True], [0.9, 0.9], [0.1, 0.1])
    assert m.logodds[0] == pytest.approx(2 * math.log(9.0))  # 4.394, not 2.197
    # the same as two separate calls, in the order given, clamp included
    a, b = ll.VoxelMap.from_scene(small), ll.VoxelMap.from_scene(small)
    idx = np.array([3, 5, 3, 3, 7, 5])
    z = np.array([1, 1, 1, 0, 1, 1], bool)
    tp, fp = np.full(6, 0.999999), np.full(6, 0.001)
    a.update(idx, z, tp, fp)
    for k in range(6):
        b.update(idx[k : k + 1], z[k : k + 1], tp[k : k + 1], fp[k : k + 1])
    assert np.array_equal(a.logodds, b.logodds)


def test_blockwise_gives_the_whole_map_numbers_across_block_edges(scene1):
    from litterlab.mapping import voxelmap
    from litterlab.mapping.voxelmap import binary_entropy

    m = ll.VoxelMap.from_scene(scene1)
    m.logodds[:] = np.random.default_rng(3).normal(0.0, 4.0, m.size)
    b = 1.0 / (1.0 + np.exp(-m.logodds))
    planner = ll.ActivePlanner()
    whole = (b, binary_entropy(b), planner.voxel_values(b))
    for block in (voxelmap.BLOCK, 7_001):  # one that does not divide the map
        with pytest.MonkeyPatch.context() as mp:
            mp.setattr(voxelmap, "BLOCK", block)
            got = (m.b, m.entropy(), planner.values(m))
        for g, w in zip(got, whole, strict=True):
            assert np.array_equal(g, w)  # bit for bit: the planner's scores cannot move
        assert m.entropy().sum() == whole[1].sum()


def test_false_finds_count_places_past_the_threshold_that_hold_no_litter():
    from types import SimpleNamespace

    scene = ll.Scene.paper("scene1", clutter=False)
    m = ll.VoxelMap.from_scene(scene)
    assert m.false_finds() == 0
    sure = 5.0  # b = 0.993 > 0.95

    def column(x, y, k=0):
        ix, iy = int(x / m.res) - m.ix0, int(y / m.res) - m.iy0
        return np.ravel_multi_index((k, iy, ix), m.shape)

    # an object's own voxels and their neighbours are finds, not false finds
    m.logodds[m.object_voxels[0]] = sure
    m.logodds[m.object_voxels[0][0] + 1] = sure
    assert m.false_finds() == 0
    # two groups on bare floor, away from litter: two false finds; a voxel and its diagonal
    # neighbour in the next layer are one group
    m.logodds[[column(20.1, 1.1), column(20.3, 1.3, k=1)]] = sure
    m.logodds[column(26.1, 1.1)] = sure
    assert m.false_finds() == 2
    assert m.false_finds(threshold=0.999) == 0  # below this threshold they are not reported
    # both groups on one rock 6 m across: one place a diver is sent to
    rock = SimpleNamespace(center=(23.0, 1.0, scene.depth), size=7.0)
    assert m.false_finds(clutter=[rock]) == 1


@pytest.mark.parametrize(
    ("idx", "tp", "fp", "message"),
    [
        ([-1], 0.9, 0.1, r"idx must lie in \[0, "),  # numpy would update the last voxel
        ([10**9], 0.9, 0.1, r"idx must lie in \[0, "),
        ([0.0], 0.9, 0.1, "integer indices"),
        ([0], 1.5, 0.1, r"tp must be probabilities in \[0, 1\], got 1.5"),  # once clipped to 1 - EPS
        ([0], 0.9, float("nan"), "fp must be probabilities"),
    ],
)
def test_update_refuses_what_no_voxel_or_probability_is(small, idx, tp, fp, message):
    m = ll.VoxelMap.from_scene(small)
    before = m.logodds.copy()
    with pytest.raises(ValueError, match=message):
        m.update(np.array(idx), np.array([True]), tp, fp)
    assert np.array_equal(m.logodds, before)
    m.update(np.array([], dtype=int), np.array([], dtype=bool), np.array([]), np.array([]))  # nothing to do
    assert np.array_equal(m.logodds, before)
