<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>netmrac</name>
  <version>0.1.0</version>
  <description>
    Distributed model-reference adaptive control of networked unstable systems on ROS 2:
    agent, leader, recorder and replay nodes. The Python packages are the repository's own
    netmrac_* packages (symlinked into this package, not copied).
  </description>
  <maintainer email="netmrac@example.org">netmrac developers</maintainer>
  <license>TODO: License declaration</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <!-- Bags also need the PyPI package mcap (with zstandard, lz4; pinned in requirements.lock),
       which has no rosdep key: pip install -c requirements.lock mcap (docs/deployment.md). -->

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
