"""The names of a run's signals: one set for tables, plots, CSV and data frames, bags and docs.

=============  ===========================================================  ==============
name           signal                                                        plot symbol
=============  ===========================================================  ==============
``t``          time t_k = k Delta [s]                                        t
``r``          reference r                                                   r
``y_l``        leader output y_l (Eq. 2)                                     y_ℓ
``y``          follower output y_i (Eq. 1)                                   y_i
``e``          consensus error e_i (Eq. 3)                                   e_i
``u``          control input u_i = theta_i^T eta_i                           u_i
``g``          adaptation error g_i (e_i, or (L_m^T e)_i)                    g_i
``theta_r``    gain of r           (theta = [theta_r, theta_z, theta_w,      θ_r,i
``theta_z``    gains of z (n - 1)   theta_y (, theta_b)], Eq. 16a;           θ_z,i
``theta_w``    gains of omega (n-1) ``theta_z1, theta_z2, ...`` for n > 2)   θ_w,i
``theta_y``    gain of y                                                     θ_y,i
``theta_b``    gain of the bias (``adaptation.bias``)                         θ_b,i
``xi_r`` ...   high-order tuner states xi_i, same suffixes (Eqs. 33-35)      ξ_r,i ...
=============  ===========================================================  ==============

Per agent (CSV columns, data frames): ``<name>[<agent id>]``, e.g. ``theta_r[3]`` (the
``y[0]`` style of python-control). Bags of netmrac 0.2 and older name the gains ``theta_0``,
``theta_1``, ...; readers take both (same order).
"""
from __future__ import annotations

GAIN_PREFIX = "theta_"
XI_PREFIX = "xi_"


def gain_suffixes(p: int) -> list[str]:
    """``["r", "z", "w", "y"]`` for p = 4, ``["r", "z1", "z2", "w1", "w2", "y"]`` for p = 6,
    ``+ ["b"]`` with the bias entry (p odd)."""
    nf = (p - 2) // 2
    index = (lambda k: str(k + 1)) if nf > 1 else (lambda k: "")   # noqa: E731
    names = ["r"] + [f"z{index(k)}" for k in range(nf)] + [f"w{index(k)}" for k in range(nf)]
    names.append("y")
    return names + ["b"] * (p - len(names))


def gain_names(p: int, prefix: str = GAIN_PREFIX) -> list[str]:
    """``theta_r, theta_z, theta_w, theta_y (, theta_b)``: the names of theta's p entries."""
    return [prefix + s for s in gain_suffixes(p)]


def xi_names(p: int) -> list[str]:
    """``xi_r, xi_z, ...``: the high-order tuner states, in theta's order."""
    return gain_names(p, XI_PREFIX)


def gain_symbols(p: int, symbol: str = r"\theta", agent: str = "i") -> list[str]:
    """Mathtext of the same names: ``$\\theta_{r,i}$``, ``$\\theta_{z,i}$``, ..."""
    sub = (lambda s: f"{s},{agent}") if agent else (lambda s: s)   # noqa: E731
    return [rf"${symbol}_{{{sub(s)}}}$" for s in gain_suffixes(p)]


def agent_column(name: str, agent_id: int) -> str:
    """``theta_r[3]``: the column of agent ``agent_id``'s signal ``name``."""
    return f"{name}[{agent_id}]"


def is_old_gain_name(name: str, prefix: str = GAIN_PREFIX) -> bool:
    """``theta_0``, ``theta_1``, ...: how bags of netmrac 0.2 and older name the gains."""
    return name.startswith(prefix) and name[len(prefix):].isdigit()
