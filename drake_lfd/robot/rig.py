"""Fixed geometry and mass of the rig (flange -> F/T sensor -> scoop gripper), as plain numpy.

These numbers are the ones written in `models/` (the SDF files are the source of truth;
`tests/station/test_rig_constants.py` checks that both agree). They live here too so the
pure layers (preprocessing, learning) can use them without importing Drake.

Frames (monogram notation): F flange (panda_link8), S F/T sensor measuring frame (its tool
side face), G gripper base (coincident with S), T scoop tool frame: origin at the blade
tip on the underside, x along the blade towards the tip (the sliding direction), z normal
to the blade's top face (the side objects rest on), y = z cross x (lateral).
"""

import numpy as np


def _transform(R, p):
    X = np.eye(4)
    X[:3, :3] = R
    X[:3, 3] = p
    return X


def _rot_y(angle):
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


# A 60 deg wedge adapter (20 mm at its centre) on the flange, then the Schunk Gamma, 33.3 mm
# tall between its mounting faces: S is its tool-side face.
ADAPTER_ANGLE = np.radians(60.0)
SENSOR_HEIGHT = 0.0333
X_FS = _transform(_rot_y(ADAPTER_ANGLE), [0.0, 0.0, 0.02]) @ _transform(np.eye(3), [0.0, 0.0, SENSOR_HEIGHT])

# Scoop blade: underside 58 mm below the flange axis, tip 190 mm along it from the sensor.
R_ST = np.array([[0.0, 0.0, 1.0],
                 [0.0, -1.0, 0.0],
                 [1.0, 0.0, 0.0]])
p_ST = np.array([-0.058, 0.0, 0.190])
X_ST = _transform(R_ST, p_ST)
# The blade's top face, in T: from the tip (x_T = 0) back BLADE_LENGTH, BLADE_HALF_WIDTH either side, m.
BLADE_LENGTH = 0.16
BLADE_HALF_WIDTH = 0.07
X_FT = X_FS @ X_ST

# Everything outboard of the sensor's measuring face (the scoop gripper): mass and centre
# of mass in S, used to tare the tool's own weight as a function of orientation.
TOOL_MASS = 0.50
p_SGcm_S = np.array([-0.0120538, 0.0, 0.0493448])  # fingers open
# ... and its rotational inertia about that centre, in S, kg m^2 (fingers open), for the tool's
# inertial load when the arm accelerates it.
I_SGcm_S = np.array([[2.108128e-03, 0.0, 2.442358e-04],
                     [0.0, 2.218677e-03, 0.0],
                     [2.442358e-04, 0.0, 1.739549e-03]])
