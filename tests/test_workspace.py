"""Workspaces by sampling (chapter §3.8.1): the planar 2R annulus and its dexterous point, samples as FK of
random configurations, and the plot helper."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import pytest

import kinematics as kin
from kinematics.workspace import dexterity_map, dexterous_workspace, plot_workspace, sample_workspace


def planar_2r(l1, l2):
    return kin.Robot.from_dh(kin.DHTable([kin.DHLink(l1, 0, 0, 0), kin.DHLink(l2, 0, 0, 0)], name="arm"))


@pytest.mark.parametrize("l1, l2", [(0.5, 0.3), (0.4, 0.7), (0.5, 0.5)])
def test_2r_reachable_workspace_is_the_annulus(l1, l2):
    points = sample_workspace(planar_2r(l1, l2), 5000, rng=20)
    radius = np.linalg.norm(points[:, :2], axis=1)
    np.testing.assert_array_equal(points[:, 2], 0.0)
    assert radius.min() >= abs(l1 - l2) - 1e-12 and radius.max() <= l1 + l2 + 1e-12
    # the samples come close to both circles (|r − r_edge| is quadratic in the joint angle near them)
    assert radius.min() - abs(l1 - l2) < 1e-3 and l1 + l2 - radius.max() < 1e-5


def test_samples_are_fk_of_configurations_within_the_limits():
    robot = kin.load("ur5")
    points = sample_workspace(robot, 50, frame="wrist_2_link", rng=21)
    rng = np.random.default_rng(21)
    expected = [robot.fk(robot.random_q(rng), "wrist_2_link")[:3, 3] for _ in range(50)]
    np.testing.assert_allclose(points, expected, atol=1e-12)


def test_2r_dexterous_workspace_is_the_base_when_l1_equals_l2_and_empty_otherwise():
    # with l1 = l2 only the base is reached in every orientation φ; otherwise no point is (§3.8.1)
    np.testing.assert_array_equal(dexterous_workspace(planar_2r(0.5, 0.5), 20000, voxel=0.05, rng=22),
                                  [[0.0, 0.0, 0.0]])
    assert dexterous_workspace(planar_2r(0.5, 0.3), 20000, voxel=0.05, rng=22).shape == (0, 3)


def test_2r_dexterity_is_the_fraction_of_orientations_reached():
    # a point inside the annulus is reached with two orientations φ (Fig. 3.22b): a voxel around
    # it covers a small arc of φ on each branch, far from all of them
    found = dexterity_map(planar_2r(0.5, 0.3), 20000, voxel=0.05, rng=23)
    assert found.samples.sum() == 20000
    assert 0.0 < found.dexterity.max() < 0.5
    radius = np.linalg.norm(found.centres, axis=1)
    assert radius.min() >= 0.2 - 0.05 and radius.max() <= 0.8 + 0.05


def test_plot_workspace_draws_the_points_in_2d_or_3d():
    planar = sample_workspace(planar_2r(0.5, 0.3), 100, rng=24)
    ax = plot_workspace(planar)
    assert not hasattr(ax, "zaxis")
    np.testing.assert_allclose(ax.collections[0].get_offsets(), planar[:, :2])
    spatial = sample_workspace(kin.load("ur5"), 100, rng=25)
    ax3 = plot_workspace(spatial, c=spatial[:, 2])
    assert hasattr(ax3, "zaxis")
    np.testing.assert_allclose(np.column_stack(ax3.collections[0]._offsets3d), spatial)
    plt.close("all")
    with pytest.raises(kin.KinematicsError, match="points must have shape"):
        plot_workspace(np.zeros((5, 2)))


@pytest.mark.parametrize("references", [0, -3, 2.5, "many"])
def test_dexterity_map_needs_a_positive_count_of_references(references):
    with pytest.raises(kin.KinematicsError, match="references"):
        dexterity_map(planar_2r(0.5, 0.5), 100, 0.05, references=references)


@pytest.mark.parametrize("not_a_robot", ["ur5", None])
def test_dexterity_needs_a_robot(not_a_robot):
    # a name is not a robot (kin.load it first): said so, not an AttributeError from inside
    for function in (dexterity_map, dexterous_workspace):
        with pytest.raises(kin.KinematicsError, match="robot must be a kinematics Robot"):
            function(not_a_robot, 100, 0.05)


def test_plot_workspace_takes_only_axes():
    with pytest.raises(kin.KinematicsError, match="ax must be matplotlib axes or None; got <object"):
        plot_workspace(np.zeros((3, 3)), ax=object())
    ax = plt.figure().add_subplot(111)
    assert plot_workspace(np.zeros((3, 3)), ax=ax) is ax  # 2D axes: drawn by x and y
    plt.close("all")


@pytest.mark.parametrize("points, message", [
    (np.zeros((4, 4)), r"points must be \(N, 2\) or \(N, 3\) positions, N >= 1; got shape \(4, 4\)"),
    (np.zeros(3), r"points must have shape"),
    (np.zeros((0, 3)), r"points must be .* N >= 1; got shape \(0, 3\)"),
    ([], r"points must have shape"),
    ([[0.0, np.nan, 0.0]], r"points must be finite, got nan at index \(0, 1\)"),
    ("points", r"points must be a numeric array"),
    ([["a", "b"]], r"points must be a numeric array"),
    ([[0.0, 1.0], [2.0]], r"points must be a numeric array"),
])
def test_plotting_plot_workspace_names_bad_points(points, message):
    plt.close("all")
    with pytest.raises(kin.KinematicsError, match=message):
        kin.plotting.plot_workspace(None, points)
    assert not plt.get_fignums()  # refused before a figure is made


@pytest.mark.parametrize("keyword, message", [
    ({"alpha": -0.1}, r"alpha must lie in \[0, 1\]; got -0.1"),
    ({"alpha": 1.5}, r"alpha must lie in \[0, 1\]; got 1.5"),
    ({"alpha": np.nan}, "alpha must be finite"),
    ({"alpha": "half"}, "alpha must be a real number"),
    ({"size": 0.0}, "size must be > 0, got 0.0"),
    ({"size": -2}, "size must be > 0"),
    ({"size": "big"}, "size must be a real number"),
    ({"cmap": "no_such_map"}, "cmap must be a matplotlib colour map, a name in matplotlib.colormaps; got 'no_such"),
    ({"cmap": 3}, "cmap must be a matplotlib colour map"),
    ({"cmap": ["viridis"]}, "cmap must be a matplotlib colour map"),
])
def test_plotting_plot_workspace_names_bad_styles(keyword, message):
    P = np.random.default_rng(0).random((5, 3))
    plt.close("all")
    with pytest.raises(kin.KinematicsError, match=message):
        kin.plotting.plot_workspace(None, P, values=P[:, 0], **keyword)
    assert not plt.get_fignums()


def test_plotting_plot_workspace_keeps_the_edges_of_its_ranges():
    P = np.random.default_rng(0).random((5, 2))
    for alpha in (0, 1):
        ax = kin.plotting.plot_workspace(None, P, alpha=alpha, size=1e-3)
        assert ax.collections[0].get_alpha() == alpha
    ax = kin.plotting.plot_workspace(None, P, values=P[:, 0], cmap=matplotlib.colormaps["magma"])
    assert ax.collections[0].get_cmap().name == "magma"  # a Colormap, not only a name
    plt.close("all")
