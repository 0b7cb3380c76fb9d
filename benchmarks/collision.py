"""Self-collision checks: kinematics' Robot against raw Pinocchio on the same geometry.

    python benchmarks/collision.py [--robot panda] [--n 1000] [--rounds 15]

The baseline is built by Pinocchio alone, as its own examples do: ``buildGeomFromUrdf`` with
``pin.COLLISION``, ``addAllCollisionPairs``, ``removeCollisionPairs`` with the robot's SRDF; then
``computeCollisions(model, data, geometry_model, geometry_data, q, True)`` per configuration (stop
at the first collision, as ``in_collision`` does). Measured side by side, interleaved round by
round on the same random configurations within the joint limits, and the medians of the rounds'
ratios reported (the machine is shared: one round's noise hits both sides alike):

* ``robot.in_collision(q)`` per call vs the raw ``computeCollisions`` per call (goal ≤ 1.2×);
* ``robot.in_collision_batch(Q)`` per configuration vs the same raw loop (goal ≤ 1.2×).

Both sides must agree on every configuration. Exits 1 if a goal is missed or they disagree.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time

import numpy as np
import pinocchio as pin

import kinematics as kin
from kinematics.robot.example_robot_data import share_dir, srdf_path, urdf_path


def raw_geometry(name: str, robot: kin.Robot) -> tuple[pin.GeometryModel, pin.GeometryData]:
    """Pinocchio's own collision model of example-robot-data robot ``name``, with its SRDF's pairs removed."""
    geometry = pin.buildGeomFromUrdf(robot.model, str(urdf_path(name)), pin.COLLISION, package_dirs=[str(share_dir())])
    geometry.addAllCollisionPairs()
    srdf = srdf_path(name) or urdf_path(name).parent.parent / "srdf" / f"{urdf_path(name).stem}.srdf"
    if srdf.is_file():
        pin.removeCollisionPairs(robot.model, geometry, str(srdf))
    return geometry, pin.GeometryData(geometry)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robot", default="panda", help="an example-robot-data name")
    parser.add_argument("--n", type=int, default=1000, help="configurations per round")
    parser.add_argument("--rounds", type=int, default=15)
    args = parser.parse_args(argv)

    robot = kin.load(args.robot)
    model, data = robot.model, robot.model.createData()
    geometry, geometry_data = raw_geometry(args.robot, robot)
    Q = robot.random_q_batch(args.n, np.random.default_rng(0))
    Q_pin = robot.coordinates.to_pinocchio(Q)
    robot.in_collision(Q[0])  # builds and caches the robot's collision model (its meshes load once)

    def raw() -> list[bool]:
        return [pin.computeCollisions(model, data, geometry, geometry_data, q, True) for q in Q_pin]

    def ours() -> list[bool]:
        return [robot.in_collision(q) for q in Q]

    reference = np.array(raw())
    agree = bool((np.array(ours()) == reference).all() and (robot.in_collision_batch(Q) == reference).all())

    ratios_call, ratios_batch, times = [], [], {"raw": [], "call": [], "batch": []}
    for _ in range(args.rounds):  # interleaved: raw, per call, batch, in every round
        for key, run in (("raw", raw), ("call", ours), ("batch", lambda: robot.in_collision_batch(Q))):
            start = time.perf_counter()
            run()
            times[key].append((time.perf_counter() - start) / args.n * 1e6)
        ratios_call.append(times["call"][-1] / times["raw"][-1])
        ratios_batch.append(times["batch"][-1] / times["raw"][-1])

    median = {key: statistics.median(values) for key, values in times.items()}
    rows = [
        ("robot.in_collision(q) per call", median["call"], statistics.median(ratios_call)),
        ("robot.in_collision_batch(Q) per configuration", median["batch"], statistics.median(ratios_batch)),
    ]
    print(f"{robot.name} ({robot.dof} dof): {int(reference.sum())} of {args.n} random configurations in "
          f"self-collision; raw Pinocchio computeCollisions {median['raw']:.2f} µs per configuration "
          f"(median of {args.rounds} rounds)")
    print(f"{'comparison':<50} {'ours':>10} {'ratio':>7}  goal")
    for name, ours_us, ratio in rows:
        print(f"{name:<50} {ours_us:8.2f} µs {ratio:7.3f}  ≤ 1.2× {'ok' if ratio <= 1.2 else 'MISSED'}")
    print(f"results agree with raw Pinocchio on every configuration: {agree}")
    return 0 if agree and all(ratio <= 1.2 for *_, ratio in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
