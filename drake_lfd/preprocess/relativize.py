"""Poses relative to the first contact: positions minus the contact position (in B),
orientation R_TcT = R_BTc^-1 R_BT (the tool's orientation in the contact tool frame Tc)."""

import numpy as np

from drake_lfd.preprocess.frames import continuous_quaternions, rotation_from_wxyz, wxyz_from_rotation
from drake_lfd.preprocess.orientation import represent, rotations_from


def relativize_pose(p_BT, quat_BT, contact_index, representation):
    """Returns pose (T, 6) [p_BT - p_BTc, orientation of R_TcT] and contact_pose (7,)
    [p_BTc, quat_BTc wxyz], Tc being the tool frame at sample `contact_index`."""
    p_BTc = np.asarray(p_BT[contact_index], dtype=float)
    quat_BTc = np.asarray(quat_BT[contact_index], dtype=float)
    R_TcT = rotation_from_wxyz(quat_BTc).inv() * rotation_from_wxyz(quat_BT)
    pose = np.column_stack([np.asarray(p_BT) - p_BTc, represent(R_TcT, representation)])
    return pose, np.concatenate([p_BTc, quat_BTc])


def absolute_pose(pose, contact_pose, representation):
    """Inverse of `relativize_pose`: p_BT (T, 3) and quat_BT (T, 4) wxyz in the base frame."""
    pose = np.atleast_2d(pose)
    contact_pose = np.asarray(contact_pose, dtype=float)
    R_BT = rotation_from_wxyz(contact_pose[3:]) * rotations_from(pose[:, 3:], representation)
    return pose[:, :3] + contact_pose[:3], continuous_quaternions(wxyz_from_rotation(R_BT))
