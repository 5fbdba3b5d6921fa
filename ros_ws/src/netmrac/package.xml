<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>netmrac</name>
  <version>0.2.0</version>
  <description>
    Distributed model-reference adaptive control of networked unstable systems on ROS 2:
    agent, leader, recorder and replay nodes and the netmrac command. The Python package is
    the repository's own netmrac/ (symlinked into this package, not copied).
  </description>
  <maintainer email="maintainers@users.noreply.netmrac.example">Netmrac maintainers</maintainer>
  <license>Apache-2.0</license>

  <!-- Lower bounds: ROS 2 Jazzy's releases and Ubuntu 24.04's Python packages, the oldest
       this package is tested with (requirements-ubuntu2404.lock). -->
  <exec_depend version_gte="7.1.0">rclpy</exec_depend>
  <exec_depend version_gte="5.3.0">std_msgs</exec_depend>
  <exec_depend version_gte="5.3.0">sensor_msgs</exec_depend>
  <exec_depend version_gte="2.0.0">rosgraph_msgs</exec_depend>
  <exec_depend version_gte="1.26.4">python3-numpy</exec_depend>
  <exec_depend version_gte="1.11.4">python3-scipy</exec_depend>
  <exec_depend version_gte="6.0.1">python3-yaml</exec_depend>
  <exec_depend version_gte="3.6.3">python3-matplotlib</exec_depend>
  <!-- Bags also need the PyPI packages mcap >= 1.5 (with zstandard, lz4) and rosbags >= 0.11
       (sqlite3 and converted bags), which have no rosdep keys:
       pip install -c requirements.lock mcap rosbags (docs/deployment.md). -->

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
