"""libfranka 0.9.0's constants for the Panda (its include/franka/rate_limiting.h; the version
drake-franka-driver pins for the Panda): its control period, and the limits its rate limiter
keeps a joint position command within: the published acceleration and jerk limits less
kLimitEps (1e-3), and the velocity limits less kLimitEps and the acceleration of the 3 lost
packets it keeps in reserve (kTolNumberPacketsLost)."""

from drake_lfd.robot import panda_params

# The control period (kDeltaT), s.
PERIOD = 1e-3
_LIMIT_EPS = 1e-3
_PACKETS_LOST = 3.0
A_LIMIT = panda_params.A_MAX - _LIMIT_EPS  # rad/s²
J_LIMIT = panda_params.J_MAX - _LIMIT_EPS  # rad/s³
V_LIMIT = panda_params.V_MAX - _LIMIT_EPS - _PACKETS_LOST * PERIOD * A_LIMIT  # rad/s
