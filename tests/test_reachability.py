"""Reachability maps by inverse kinematics on dask (``kin.workspace.reachability_map``).

References: the analytic solver's verdict per (voxel, orientation) recomputed one pose at a time
(``robot.ik_solutions``); forward kinematics; scipy's rotations for the spread of the orientations; a real
two-process ``dask.distributed.LocalCluster`` started and stopped here.
"""

import dataclasses

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import kinematics as kin
from kinematics.spatial import quat_to_matrix
from kinematics.workspace.reachability import super_fibonacci

RESOLUTION, ORIENTATIONS = 0.25, 8  # CI-sized


@pytest.fixture(scope="module")
def ur5():
    return kin.load("ur5")


@pytest.fixture(scope="module")
def ur5_map(ur5):
    return kin.workspace.reachability_map(ur5, RESOLUTION, ORIENTATIONS, rng=0)


def pose(center, quaternion):
    return kin.make_transform(quat_to_matrix(quaternion), center)


def test_orientations_spread_over_so3():
    q = super_fibonacci(200)
    np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0)
    R = Rotation.from_quat(q[:, [1, 2, 3, 0]])
    probes = Rotation.random(2000, random_state=3)
    # covering: every rotation lies within a modest angle of the set (random sets of 200 leave gaps of ~1 rad)
    nearest = np.array([(R.inv() * p).magnitude().min() for p in probes])
    assert nearest.max() < 0.75
    # no two of the set nearly coincide
    gaps = [np.sort((R.inv() * R[i]).magnitude())[1] for i in range(0, 200, 10)]
    assert min(gaps) > 0.1


def test_each_cell_is_the_analytic_verdict(ur5, ur5_map):
    m = ur5_map
    assert m.method == "analytic" and m.frame == "tool0"
    assert m.centers.shape == (len(m), 3) and m.reached.shape == (len(m), ORIENTATIONS)
    np.testing.assert_allclose(m.reachability, m.reached.mean(axis=1))
    rng = np.random.default_rng(1)
    for i in rng.choice(len(m), 40, replace=False):
        for k in range(ORIENTATIONS):
            assert m.reached[i, k] == (len(ur5.ik_solutions(pose(m.centers[i], m.orientations[k]))) > 0)
    assert 0.0 < m.reachability.mean() < 1.0
    # the voxels cover every position the arm attains
    positions = ur5.fk_batch(ur5.random_q_batch(300, 2))[:, :3, 3]
    assert (m.lookup(positions) >= 0).all()


def test_auto_is_analytic_only_where_no_joint_is_held():
    panda = kin.load("panda")  # 7 chain joints: an analytic solve would hold one, so the map would not be exact
    assert kin.workspace.reachability_map(panda, 0.6, 2, rng=0, scheduler="sync").method == "dls"
    held = kin.workspace.reachability_map(panda, 0.6, 2, rng=0, scheduler="sync", method="analytic")
    assert held.method == "analytic"  # asked for: joint 7 held, a lower bound like the numerical map


def test_numerical_map_is_a_lower_bound_of_the_analytic_one(ur5, ur5_map):
    numerical = kin.workspace.reachability_map(ur5, RESOLUTION, ORIENTATIONS, rng=0, method="dls")
    np.testing.assert_array_equal(numerical.centers, ur5_map.centers)
    assert not (numerical.reached & ~ur5_map.reached).any()  # a numerical success is a true one
    assert (numerical.reached == ur5_map.reached).mean() > 0.9


def test_same_map_on_every_engine(ur5, ur5_map):
    threads = kin.workspace.reachability_map(ur5, RESOLUTION, ORIENTATIONS, rng=0, scheduler="threads")
    np.testing.assert_array_equal(threads.reached, ur5_map.reached)
    again = kin.workspace.reachability_map(ur5, RESOLUTION, ORIENTATIONS, rng=np.random.default_rng(0), chunk=7)
    np.testing.assert_array_equal(again.reached, ur5_map.reached)  # analytic: the chunking does not matter either


def test_identical_on_a_two_worker_local_cluster():
    from dask.distributed import Client, LocalCluster

    panda = kin.load("panda")  # redundant: numerical, so the restarts' random numbers matter
    kwargs = {"resolution": 0.3, "orientations": 4, "rng": 5, "method": "dls", "max_iter": 20, "restarts": 1,
              "chunk": 16}
    local = kin.workspace.reachability_map(panda, **kwargs)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        on_cluster = kin.workspace.reachability_map(panda, client=client, **kwargs)
        by_address = kin.workspace.reachability_map(panda, client=cluster.scheduler_address, **kwargs)
    np.testing.assert_array_equal(on_cluster.centers, local.centers)
    np.testing.assert_array_equal(on_cluster.reached, local.reached)
    np.testing.assert_array_equal(by_address.reached, local.reached)
    assert local.reached.any()


def test_base_placements_find_the_base_the_targets_were_made_from(ur5_map):
    m = ur5_map
    rng = np.random.default_rng(6)
    cells = np.argwhere(m.reached)
    chosen = cells[rng.choice(len(cells), 4, replace=False)]
    local = np.array([pose(m.centers[i], m.orientations[k]) for i, k in chosen])  # reached cells, base frame
    yaw = 2 * np.pi * 3 / 16
    base = kin.make_transform(kin.rot_z(yaw), [1.0, -0.5, 0.0])  # on the candidate grid
    targets = base @ local
    placements = m.base_placements(targets, yaws=16)
    assert len(placements) >= 1
    assert (placements.reached == 4).all() and np.all(np.diff(placements.score) <= 0)
    found = np.linalg.norm(placements.poses - [1.0, -0.5, yaw], axis=1) < 1e-9
    assert found.any()
    np.testing.assert_allclose(placements.transforms[found][0], base, atol=1e-12)
    # every returned base puts each target in a voxel of the map
    for B in placements.transforms[:5]:
        inside = np.linalg.inv(B) @ targets
        assert (m.lookup(inside[:, :3, 3]) >= 0).all()
    far = m.base_placements(kin.make_transform(p=[0.0, 0.0, 5.0])[None])  # 5 m up: no base reaches it
    assert len(far) == 0
    empty = dataclasses.replace(m, centers=np.empty((0, 3)), reachability=np.empty(0),
                                reached=np.empty((0, len(m.orientations)), dtype=bool))
    assert len(empty) == 0 and len(empty.base_placements(targets)) == 0  # no voxel: no placement


def test_slices_plots_and_viewer_colours(ur5_map):
    m = ur5_map
    centres, level = m.slice("z", 0.25)
    np.testing.assert_allclose(centres[:, 2], 0.25)
    np.testing.assert_allclose(level, m.reachability[np.abs(m.centers[:, 2] - 0.25) < 1e-9])
    ax = m.plot_slice("z", 0.25)
    np.testing.assert_allclose(ax.collections[0].get_offsets(), centres[:, :2])
    plt.close("all")
    colors = m.colors()
    assert colors.shape == (len(m), 3) and colors.min() >= 0 and colors.max() <= 1

    class Recorder:
        def show_points(self, points, name, color, size):
            self.points, self.color = points, color

    viewer = Recorder()
    m.show(viewer)
    assert len(viewer.points) == int((m.reachability > 0).sum())


def test_bad_input(ur5):
    for not_a_robot in ("ur5", None):  # a name is not a robot: kin.load it first
        with pytest.raises(kin.KinematicsError, match="robot must be a kinematics Robot"):
            kin.workspace.reachability_map(not_a_robot, resolution=0.3)
    with pytest.raises(kin.KinematicsError, match="resolution"):
        kin.workspace.reachability_map(ur5, resolution=0.0)
    with pytest.raises(kin.KinematicsError, match="orientations"):
        kin.workspace.reachability_map(ur5, orientations=0)
    with pytest.raises(kin.KinematicsError, match="client"):
        kin.workspace.reachability_map(ur5, 0.5, 2, client=42)
    with pytest.raises(kin.KinematicsError, match="no dask scheduler at 'not an address'"):
        kin.workspace.reachability_map(ur5, 0.5, 2, client="not an address")
    with pytest.raises(kin.KinematicsError, match="method"):
        kin.workspace.reachability_map(ur5, method="guess")
    with pytest.raises(kin.KinematicsError, match="no analytic"):
        kin.workspace.reachability_map(kin.load("xarm7"), 0.5, 2, method="analytic")


def small_map():
    """Two voxels on z = 0 and one on z = 0.1, built directly (no IK): what the argument checks act on."""
    centers = np.array([[0.0, 0.0, 0.0], [0.1, 0.0, 0.0], [0.0, 0.0, 0.1]])
    reached = np.array([[True, False], [True, True], [False, False]])
    return kin.workspace.ReachabilityMap(centers, reached.mean(axis=1), reached, super_fibonacci(2), 0.1,
                                         "tool0", "analytic")


@pytest.mark.parametrize("axis, value, message", [
    ("w", 0.0, "axis must be one of x, y, z; got 'w'"),
    (2, 0.0, "axis must be one of x, y, z; got 2"),
    (["z"], 0.0, r"axis must be one of x, y, z; got \['z'\]"),
    ("z", np.nan, "value must be finite, got nan"),
    ("z", np.inf, "value must be finite, got inf"),
    ("z", "0.1", "value must be a real number, got '0.1'"),
    ("z", None, "value must be a real number, got None"),
])
def test_slice_and_plot_slice_name_a_bad_axis_or_value(axis, value, message):
    m = small_map()
    plt.close("all")
    with pytest.raises(kin.KinematicsError, match=message):
        m.slice(axis, value)
    with pytest.raises(kin.KinematicsError, match=message):
        m.plot_slice(axis, value)
    assert not plt.get_fignums()  # refused before a figure is made


def test_slice_layer_still_found_by_its_coordinate():
    centres, level = small_map().slice("z", np.float32(0.09))  # the layer nearest 0.09 is z = 0.1
    np.testing.assert_allclose(centres, [[0.0, 0.0, 0.1]])
    np.testing.assert_allclose(level, [0.0])


def test_plot_slice_draws_only_on_2d_axes():
    m = small_map()
    with pytest.raises(kin.KinematicsError, match="ax must be 2D matplotlib axes or None; got <object"):
        m.plot_slice(ax=object())
    ax3 = plt.figure().add_subplot(projection="3d")
    with pytest.raises(kin.KinematicsError, match="ax must be 2D matplotlib axes for a slice; got a 3D axes"):
        m.plot_slice(ax=ax3)
    assert not ax3.collections  # nothing drawn on it
    with pytest.raises(kin.KinematicsError, match=r"scatter must not hold c, vmin or vmax .*\['c', 'vmax'\]"):
        m.plot_slice(ax=plt.figure().add_subplot(111), c="red", vmax=2.0)
    ax = plt.figure().add_subplot(111)
    assert m.plot_slice(ax=ax) is ax
    np.testing.assert_allclose(ax.collections[0].get_offsets(), [[0.0, 0.0], [0.1, 0.0]])
    plt.close("all")


def test_show_needs_a_viewer_and_sane_numbers():
    m = small_map()
    for not_a_viewer in (object(), None, "viewer"):
        with pytest.raises(kin.KinematicsError, match="viewer must be a kinematics Viewer"):
            m.show(not_a_viewer)

    class Recorder:
        def show_points(self, points, name, color, size):
            self.points, self.size = points, size

    viewer = Recorder()
    for bad, message in [({"minimum": "all"}, "minimum must be a real number"),
                         ({"minimum": np.nan}, "minimum must be finite"),
                         ({"size": 0.0}, "size must be > 0"), ({"size": "big"}, "size must be a real number")]:
        with pytest.raises(kin.KinematicsError, match=message):
            m.show(viewer, **bad)
        assert not hasattr(viewer, "points")  # nothing sent to the viewer
    m.show(viewer, minimum=0.5)
    np.testing.assert_allclose(viewer.points, [[0.0, 0.0, 0.0], [0.1, 0.0, 0.0]])
    assert viewer.size == 0.05  # half the resolution


@pytest.mark.parametrize(("name", "moving"), [("planar_2r", 2), ("scara", 4), ("so101", 5)])
def test_a_frame_moved_by_fewer_than_six_joints_has_no_reachability_index(name, moving):
    robot = kin.load(name)
    assert np.linalg.matrix_rank(robot.jacobian(robot.random_q(0))) <= moving  # its poses are a thin set of SE(3)
    with pytest.raises(kin.KinematicsError, match=f"{moving} degrees of freedom move .* needs at least 6"):
        kin.workspace.reachability_map(robot, resolution=0.25, orientations=4, rng=0, scheduler="sync")
