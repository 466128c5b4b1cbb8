"""Motion timing profiles (pure Python)."""


def minimum_jerk(tau):
    """s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 on [0, 1] (clamped): zero velocity and
    acceleration at both ends."""
    tau = min(max(tau, 0.0), 1.0)
    return tau ** 3 * (10.0 + tau * (-15.0 + 6.0 * tau))
