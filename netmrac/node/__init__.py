"""What every netmrac ROS node shares (the layer between the wire and the nodes).

``process`` runs a node process (start, serve, stop, exit codes), ``waitloop`` serves its
nodes, ``parameters`` reads and describes their ROS parameters, ``guard`` checks what they
hear, ``console`` what they print, ``realtime`` their scheduling, ``environment`` and
``preflight`` check the ROS environment before rclpy loads. Only ``waitloop`` imports rclpy
at module level; the others import it where they use it.
"""
