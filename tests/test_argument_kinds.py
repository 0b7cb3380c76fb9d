"""Arguments of the wrong kind (no Robot where a Robot is expected, a function that is not a vector field, …)
are refused with a KinematicsError that names the argument, before any attribute of them is used."""

import numpy as np
import pytest

import kinematics as kin
from kinematics.closed_form import dh_geometric_jacobian
from kinematics.mobile import DifferentialDrive, drive_model, lie_algebra_rank
from kinematics.mobile.whole_body import whole_body_jacobian, whole_body_names, whole_body_velocity_map
from kinematics.workspace import sample_workspace


@pytest.fixture(scope="module")
def ur5():
    return kin.load("ur5")


@pytest.mark.parametrize("not_a_robot", [None, "ur5", np.eye(4)])
def test_functions_of_a_robot_refuse_what_is_not_one(not_a_robot):
    with pytest.raises(kin.KinematicsError, match="robot must be a kinematics Robot"):
        kin.robot_to_dh(not_a_robot)
    with pytest.raises(kin.KinematicsError, match="robot must be a kinematics Robot"):
        sample_workspace(not_a_robot, 10)
    base = DifferentialDrive(0.4)
    for function in (whole_body_jacobian, whole_body_velocity_map):
        with pytest.raises(kin.KinematicsError, match="robot must be a kinematics Robot"):
            function(not_a_robot, base, np.zeros(4))
    with pytest.raises(kin.KinematicsError, match="robot must be a kinematics Robot"):
        whole_body_names(not_a_robot, base)


def test_the_whole_body_maps_refuse_a_base_that_is_not_a_wheeled_model(ur5):
    mobile = kin.load(kin.load_description("diff_drive_manipulator").to_urdf())
    for base in (None, "diff_drive", ur5):
        with pytest.raises(kin.KinematicsError, match="base must be a WheeledRobot"):
            whole_body_jacobian(mobile, base, mobile.neutral())


def test_descriptions_tables_and_vector_fields_of_the_wrong_kind():
    with pytest.raises(kin.KinematicsError, match="description must be a MobileBase"):
        drive_model(None)
    with pytest.raises(kin.KinematicsError, match="table must be a DHTable"):
        dh_geometric_jacobian([[0.1, 0.0, 0.0, 0.0]], np.zeros(1))
    with pytest.raises(kin.KinematicsError, match="table must be a DHTable"):
        kin.Robot.from_dh(None)
    with pytest.raises(kin.KinematicsError, match="path must be a file path"):
        kin.load_description(None)
    q = np.zeros(3)
    with pytest.raises(kin.KinematicsError, match="fields must be"):
        lie_algebra_rank([1, 2], q)
    with pytest.raises(kin.KinematicsError, match="fields must be"):
        lie_algebra_rank([], q)
    with pytest.raises(kin.KinematicsError, match="vector field's value"):
        lie_algebra_rank([lambda v: np.zeros(2)], q)
    assert lie_algebra_rank((lambda v: np.array([1.0, 0.0, 0.0]),), q) == 1  # a tuple is a sequence too


def test_jacobian_functions_and_skeletons_refuse_what_is_not_a_robot():
    from kinematics.jacobians import analytic_jacobian, jacobian_dot
    from kinematics.plotting import skeleton_points

    with pytest.raises(kin.KinematicsError, match="robot must be a kinematics Robot"):
        jacobian_dot(None, np.zeros(6), np.zeros(6))
    with pytest.raises(kin.KinematicsError, match="robot must be a kinematics Robot"):
        analytic_jacobian("ur5", np.zeros(6))
    with pytest.raises(kin.KinematicsError, match="robot must be a kinematics Robot"):
        skeleton_points(None, np.zeros(6))


def test_axes_helpers_refuse_what_is_not_axes():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from kinematics import plotting
    from kinematics.plotting._axes import fit_3d

    for helper, args in ((plotting.drawn, ("line",)), (plotting.gids, ()), (plotting.set_axes_equal, ())):
        with pytest.raises(kin.KinematicsError, match="ax must be matplotlib axes"):
            helper(None, *args)
    flat = plt.figure().add_subplot()
    with pytest.raises(kin.KinematicsError, match="3D axes"):
        fit_3d(flat, np.zeros((2, 3)))
    plt.close("all")
    with pytest.raises(kin.KinematicsError, match="controls must be a list of Control"):
        plotting.Explorer("title", None, lambda ax: {})
    with pytest.raises(kin.KinematicsError, match="n_links"):
        kin.dh.reserved_names(None)
