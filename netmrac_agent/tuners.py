"""The three adaptive laws, as rates of (theta_i, xi_i) for stacked regressor entries.

``forcing`` is -gamma sign(k_p) g_i eta_i (the gradient direction of Eq. 22 with Gamma = gamma I
and g_i = e_i or (L_m^T e)_i), ``norm`` is N = 1 + mu eta^T eta repeated per entry.
Only the diagonal blocks of Eq. 22 are kept: agent i updates its own theta_i.
"""
from __future__ import annotations

TUNERS = ("gradient", "ht1", "ht2")


def gradient_rates(forcing, theta, xi, norm, beta):
    """Eq. 22: theta' = -gamma sign(k_p) g eta. No auxiliary state."""
    return forcing, None


def ht1_rates(forcing, theta, xi, norm, beta):
    """Eqs. 35 and 34: xi' = -gamma sign(k_p) g eta, theta' = -beta N (theta - xi)."""
    return -beta * norm * (theta - xi), forcing


def ht2_rates(forcing, theta, xi, norm, beta):
    """Eq. 33b as a first-order pair (dN/dt dropped, as the paper does):
    xi' = -gamma sign(k_p) g eta / N, theta' = -beta (theta - xi)."""
    return -beta * (theta - xi), forcing / norm


TUNER_RATES = {"gradient": gradient_rates, "ht1": ht1_rates, "ht2": ht2_rates}


def uses_xi(kind: str) -> bool:
    """High-order tuners carry the auxiliary state xi (xi(0) = theta(0))."""
    return kind != "gradient"


def uses_norm(kind: str) -> bool:
    return kind != "gradient"
