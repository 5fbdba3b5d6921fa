"""Which install provides each third-party module netmrac imports, and the one line a missing
one becomes.

Every top-level module that netmrac's code imports and the standard library lacks is in
:data:`PROVIDERS` (``tests/packaging/test_extras.py`` scans the code and pyproject.toml to
keep it so). A missing one never ends a program in a traceback: :func:`run_cli` and the
command layer print :func:`missing_module_message`, and a program that fails while importing
netmrac's modules (``python -m netmrac.agent.node`` without rclpy) gets the same line from
:func:`install_excepthook`, which ``import netmrac`` installs.
"""
from __future__ import annotations

import os
import sys
from types import TracebackType

ROS_HINT = "pip install 'netmrac[ros]' (or source a ROS 2 Jazzy installation)"

PROVIDERS: dict[str, tuple[str, str | None]] = {
    # the plain install: pip install netmrac
    "numpy": ("numpy", ""),
    "scipy": ("scipy", ""),
    "yaml": ("pyyaml", ""),
    "matplotlib": ("matplotlib", ""),
    "mcap": ("mcap", ""),
    "lz4": ("mcap", ""),            # mcap's chunk compressions
    "zstandard": ("mcap", ""),
    "rosbags": ("rosbags", ""),
    # [ros]: rclpy and the message packages (ros-jazzy-rclpy, ros-jazzy-common-interfaces)
    "rclpy": ("ros-jazzy-rclpy", "ros"),
    "rpyutils": ("ros-jazzy-rclpy", "ros"),
    "rosidl_runtime_py": ("ros-jazzy-rclpy", "ros"),
    "ament_index_python": ("ros-jazzy-rclpy", "ros"),
    "rcl_interfaces": ("ros-jazzy-rclpy", "ros"),
    "builtin_interfaces": ("ros-jazzy-common-interfaces", "ros"),
    "std_msgs": ("ros-jazzy-common-interfaces", "ros"),
    "sensor_msgs": ("ros-jazzy-common-interfaces", "ros"),
    "rosgraph_msgs": ("ros-jazzy-common-interfaces", "ros"),
    # [test]: the test suite's own tools and independent bag reader
    "pytest": ("pytest", "test"),
    "xdist": ("pytest-xdist", "test"),
    "mcap_ros2": ("mcap-ros2-support", "test"),
    # optional, in no extra a user installs: one feature uses it when it is there ([test]
    # installs it to test that feature)
    "pandas": ("pandas", None),     # Trajectory.to_pandas
}
"""Top-level module -> (the requirement of netmrac that brings it, its extra; "" = the plain
install, None = no requirement of netmrac: ``pip install <distribution>``)."""


def install_command(extra: str | None, distribution: str = "") -> str:
    """The command that installs what ``extra`` ("" = the plain install, None = the optional
    ``distribution`` alone) brings."""
    if extra is None:
        return f"pip install {distribution}"
    if extra == "ros":
        return ROS_HINT
    return f"pip install 'netmrac[{extra}]'" if extra else "pip install netmrac"


def missing_module_message(exc: ModuleNotFoundError, who: str = "netmrac") -> str | None:
    """The one line for ``exc`` when it is a module of :data:`PROVIDERS`, else None.

    ``who`` names what needed it (``netmrac analyze``, ``netmrac.agent.node``).
    """
    name = (getattr(exc, "name", None) or "").split(".")[0]
    if name not in PROVIDERS:
        return None
    distribution, extra = PROVIDERS[name]
    if extra is None:
        return (f"{who} needs {distribution} ({name} is not installed), which netmrac does not "
                f"install: {install_command(None, distribution)}")
    if extra:
        what = {"ros": "ROS 2", "test": "the test tools"}.get(extra, f"the [{extra}] extra")
        return (f"{who} needs {what} ({name} is not installed): install the [{extra}] extra, "
                f"{install_command(extra)}")
    return (f"{who} needs {distribution} ({name} is not installed), a dependency of netmrac: "
            f"the installation is incomplete; {install_command(extra)}")


def program() -> str:
    """How a message names the running program: ``netmrac.agent.node`` for ``python -m``,
    else the script's name (``netmrac``, ``agent``)."""
    spec = getattr(sys.modules.get("__main__"), "__spec__", None)
    name = getattr(spec, "name", None)
    if name and name != "__main__":
        return name.removesuffix(".__main__")
    return os.path.basename(sys.argv[0]) if sys.argv and sys.argv[0] else "netmrac"


def require(module: str, who: str = "netmrac") -> None:
    """Raise :class:`ModuleNotFoundError` (its message: :func:`missing_module_message`) unless
    ``module`` can be imported: a check before work that would fail later, elsewhere (the
    launcher's child processes run this interpreter)."""
    import importlib.util

    try:
        found = importlib.util.find_spec(module) is not None
    except (ImportError, ValueError):
        found = False
    if not found:
        exc = ModuleNotFoundError(f"No module named {module!r}", name=module)
        raise ModuleNotFoundError(missing_module_message(exc, who) or str(exc), name=module)


def _from_netmrac(tb: TracebackType | None) -> str | None:
    """The first netmrac module (dotted name) the traceback passes through, if any."""
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    while tb is not None:
        frame = tb.tb_frame
        filename = os.path.abspath(frame.f_code.co_filename)
        module = frame.f_globals.get("__spec__")
        name = getattr(module, "name", None) or frame.f_globals.get("__name__", "")
        if name.split(".")[0] == "netmrac" or filename.startswith(root + os.sep):
            return name if name.startswith("netmrac") else "netmrac"
        tb = tb.tb_next
    return None


def install_excepthook() -> None:
    """Show an uncaught missing-module error raised inside netmrac's code as one line.

    Only a :class:`ModuleNotFoundError` of a module of :data:`PROVIDERS` whose traceback
    passes through netmrac's files is shown this way (``error: <module> needs ...``, exit
    code 1 as for any uncaught exception); everything else goes to the previous hook.
    Installed once; ``import netmrac`` does it.
    """
    previous = sys.excepthook
    if getattr(previous, "_netmrac", False):
        return

    def hook(kind, value, tb) -> None:
        who = _from_netmrac(tb) if isinstance(value, ModuleNotFoundError) else None
        message = missing_module_message(value, who) if who else None
        if message is None:
            previous(kind, value, tb)
            return
        print(f"error: {message}", file=sys.stderr, flush=True)

    hook._netmrac = True  # type: ignore[attr-defined]
    sys.excepthook = hook
