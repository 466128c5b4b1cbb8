"""Published parameters of the Franka Emika Panda arm, as plain numpy (no Drake import).

`models/panda/panda_arm.sdf` is written from these numbers; `tests/station/test_panda_model.py`
checks that the parsed plant agrees with them. Frames: B is the base (panda_link0), L1..L7 the
links, F the flange (panda_link8). Link frame Li is the modified (Craig) DH frame i of Franka's
"Robot and interface specifications": X_{L(i-1) Li} = RotX(alpha_i) TransX(a_i) RotZ(q_i) TransZ(d_i),
and joint i turns about z of Li.

Sources:
- DH table and limits: Franka documentation, "Robot and interface specifications" (the same
  numbers are in frankaemika/franka_ros, franka_description/robots/panda/joint_limits.yaml).
- Link inertial parameters of links 1-7: Gaz, Cognetti, Oliva, Robuffo Giordano, De Luca,
  "Dynamic Identification of the Franka Emika Panda Robot With Retrieval of Feasible Parameters
  Using Penalty-Based Optimization", IEEE RA-L 4(4), 2019; link0 is not identified there and
  comes from franka_description. Copied from frankaemika/franka_ros,
  franka_description/robots/common/inertial.yaml (which cites the paper). Inertias are about the
  link's centre of mass, in axes parallel to the link frame (URDF/SDF convention).
"""

import numpy as np

from drake_lfd.errors import ConfigError

JOINT_NAMES = tuple(f"panda_joint{i}" for i in range(1, 8))
LINK_NAMES = tuple(f"panda_link{i}" for i in range(0, 9))  # panda_link8 is the flange F.

# Modified DH rows (a [m], d [m], alpha [rad]) for joints 1..7, then the fixed flange row.
DH_A_D_ALPHA = np.array([
    [0.0, 0.333, 0.0],
    [0.0, 0.0, -np.pi / 2],
    [0.0, 0.316, np.pi / 2],
    [0.0825, 0.0, np.pi / 2],
    [-0.0825, 0.384, -np.pi / 2],
    [0.0, 0.0, np.pi / 2],
    [0.088, 0.0, np.pi / 2],
    [0.0, 0.107, 0.0],
])

Q_MIN = np.array([-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973])  # rad
Q_MAX = np.array([2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973])  # rad
V_MAX = np.array([2.1750] * 4 + [2.6100] * 3)  # rad/s
EFFORT_MAX = np.array([87.0] * 4 + [12.0] * 3)  # N·m
# The joint acceleration and jerk limits libfranka checks a joint position command against at 1 kHz
# (the same numbers, less 1e-3, are kMaxJointAcceleration and kMaxJointJerk of its rate_limiting.h).
A_MAX = np.array([15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0])  # rad/s²
J_MAX = np.array([7500.0, 3750.0, 5000.0, 6250.0, 7500.0, 10000.0, 10000.0])  # rad/s³

# Franka's usual "ready" pose: elbow up, flange pointing down, well inside every limit.
Q_READY = np.array([0.0, -np.pi / 4, 0.0, -3 * np.pi / 4, 0.0, np.pi / 2, np.pi / 4])

# Rows: panda_link0 .. panda_link7 (the flange panda_link8 carries no mass).
LINK_MASSES = np.array([
    0.629769, 4.970684, 0.646926, 3.228604, 3.587895, 1.225946, 1.666555, 0.735522])  # kg

# p_LiCi_Li: centre of mass of link i in its own frame [m].
LINK_COMS = np.array([
    [-0.041018, -0.00014, 0.049974],
    [0.003875, 0.002081, -0.04762],
    [-0.003141, -0.02872, 0.003495],
    [0.027518, 0.039252, -0.066502],
    [-0.05317, 0.104419, 0.027454],
    [-0.011953, 0.041065, -0.038437],
    [0.060149, -0.014117, -0.010517],
    [0.010517, -0.004252, 0.061597],
])

# (Ixx, Iyy, Izz, Ixy, Ixz, Iyz) of link i about its centre of mass [kg·m²].
LINK_INERTIAS_XX_YY_ZZ_XY_XZ_YZ = np.array([
    [0.00315, 0.00388, 0.004285, 8.2904e-07, 0.00015, 8.2299e-06],
    [0.70337, 0.70661, 0.009117, -0.000139, 0.006772, 0.019169],
    [0.007962, 0.02811, 0.025995, -0.003925, 0.010254, 0.000704],
    [0.037242, 0.036155, 0.01083, -0.004761, -0.011396, -0.012805],
    [0.025853, 0.019552, 0.028323, 0.007796, -0.001332, 0.008641],
    [0.035549, 0.029474, 0.008627, -0.002117, -0.004037, 0.000229],
    [0.001964, 0.004354, 0.005433, 0.000109, -0.001158, 0.000341],
    [0.012516, 0.010027, 0.004815, -0.000428, -0.001196, -0.000741],
])


def inertia_matrix(link_index):
    """The 3x3 rotational inertia I_Ci of link `link_index` (0..7) about its COM."""
    xx, yy, zz, xy, xz, yz = LINK_INERTIAS_XX_YY_ZZ_XY_XZ_YZ[link_index]
    return np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])


def dh_transform(a, d, alpha, theta):
    """X_{L(i-1) Li} = RotX(alpha) TransX(a) RotZ(theta) TransZ(d), as a 4x4 matrix."""
    ca, sa = np.cos(alpha), np.sin(alpha)
    ct, st = np.cos(theta), np.sin(theta)
    return np.array([
        [ct, -st, 0.0, a],
        [st * ca, ct * ca, -sa, -d * sa],
        [st * sa, ct * sa, ca, d * ca],
        [0.0, 0.0, 0.0, 1.0],
    ])


def dh_link_poses(q):
    """X_BLi for i = 1..8 (link1 .. flange), shape (8, 4, 4), at joint positions q (7,)."""
    q = np.asarray(q, dtype=float)
    if q.shape != (7,):
        raise ConfigError(f"Panda joint positions q: expected 7 values, got shape {q.shape}")
    thetas = np.append(q, 0.0)  # the flange row is fixed.
    X_BL = np.eye(4)
    poses = np.empty((8, 4, 4))
    for i, ((a, d, alpha), theta) in enumerate(zip(DH_A_D_ALPHA, thetas)):
        X_BL = X_BL @ dh_transform(a, d, alpha, theta)
        poses[i] = X_BL
    return poses


def dh_forward_kinematics(q):
    """X_BF: the flange pose in the base frame at joint positions q (7,), shape (4, 4)."""
    return dh_link_poses(q)[-1]
