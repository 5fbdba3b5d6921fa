"""The vocabularies and defaults of a run, written once (every validator and node reads them here)."""
from __future__ import annotations

from netmrac.graph.graph import MAX_AGENTS    # noqa: F401 - agents of one graph (the graph layer checks it)

MODES = ("sync", "realtime")                  # how the distributed runtime keeps time
ERROR_FORMS = ("local", "laplacian")          # g_i = e_i | (L_m^T e)_i (Eq. 22)
NORM_SCOPES = ("agent", "network")            # N_i per agent | over the network (in process only)
FILTER_INPUTS = ("applied", "commanded")      # filter z driven by u + v_u (Eq. 14) | by u
TUNERS = ("gradient", "ht1", "ht2")           # Eq. 22 | Eqs. 34-35 | Eq. 33
REFERENCE_KINDS = ("step", "square", "sine", "sines")
COUPLINGS = ("sampled", "continuous")         # round hold over Delta (what nodes compute) |
                                              # the network as one ODE (in process only)

MIN_DELTA = 1e-6          # s: the shortest round (stamps and rounds are in ns; 1e-12 would be 0 ns)
MAX_DT = 0.1              # s: beyond this RK4 on these plants is meaningless
MAX_ROUNDS = 10**8        # integration steps of one run (rounds x Delta/dt), checked before allocating
MAX_COEFFICIENT = 1e6     # |coefficient| of a transfer function: larger ones overflow RK4 at any dt used
DEFAULT_WINDOW = 64       # rounds the leader may run ahead of the recorder (sync mode)
DEFAULT_TIMEOUT = 10.0    # s a sync node waits for a neighbour before failing the run
MAX_WINDOW = 4096         # rounds: the QoS depth 4 * window + 16 stays far inside Fast DDS's limits
MAX_TIMEOUT = 86400.0     # s (a day): a longer wait is a mistake, not a setting
DIVERGENCE_BOUND = 1e8    # |state| beyond this (or NaN/inf) ends a run as diverged (nodes, simulator)
MAX_GAIN = 1e6            # tuner gains gamma, beta, mu: a larger one overflows the first RK4 step
MAX_SIGNAL = 1e6          # |level| of a reference, disturbance or initial state or gain: a larger
                          # one puts the run past DIVERGENCE_BOUND at once, whatever the tuner
RK4_REAL_LIMIT = 2.785    # |lambda dt| up to which RK4 damps a real stable pole (2.7853...)
