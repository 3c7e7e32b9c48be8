<?xml version="1.0"?>
<package format="3">
  <name>fuzzy_walker</name>
  <version>0.2.0</version>
  <description>
    Vision-based fuzzy steering for a one-handed smart walker (AgileX Ranger Mini V3,
    ATI Axia80 F/T sensor, ZED2i body tracking): a ROS-free control core plus thin nodelets,
    a safety supervisor, the walker's launch and robot model, and a simulated walker.
  </description>
  <maintainer email="maintainers@fuzzy-walker.invalid">fuzzy_walker maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>

  <!-- the ROS-free core and io/ (Eigen; libcurl and tinyxml2 read the F/T sensor's calibration) -->
  <depend>eigen</depend>
  <build_depend>libcurl-dev</build_depend>
  <exec_depend>libcurl</exec_depend>
  <depend>tinyxml2</depend>

  <!-- nodelets -->
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>geometry_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>message_filters</depend>
  <depend>cv_bridge</depend>
  <depend>libopencv-dev</depend>

  <!-- walker.launch: the walker's URDF (xacro) and its frames, the diagnostics tree, rviz -->
  <exec_depend>xacro</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>diagnostic_aggregator</exec_depend>
  <exec_depend>rviz</exec_depend>

  <!-- the Python package: tools (preflight, calibrate), the simulated trials, their analysis and report -->
  <exec_depend>rospy</exec_depend>
  <exec_depend>rosgraph</exec_depend>   <!-- the tools ask the master which nodes are up and who subscribes -->
  <exec_depend>rosbag</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>rosbash</exec_depend>
  <exec_depend>python3-rospkg</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-opencv</exec_depend>   <!-- pose_detector: cv_bridge's Python side and MediaPipe need cv2 -->
  <!-- MediaPipe is in no distribution or ROS package, so it has no rosdep key (rosdep's pip keys do not carry it
       either): scripts/setup.sh installs it from PyPI into the project's venv, which pose_detector runs with -->

  <!-- tests and benchmarks. Without a rosdep key, installed by scripts/setup.sh: scikit-fuzzy, vermin (PyPI,
       into the project's venv), fuzzylite's CLI and libfuzzylite-dev (GPL-3: the benchmark binary only, never
       linked into the shipped library), qemu-system-x86, busybox-static and kmod (the CAN test VM), openbox
       (rviz screenshots). -->
  <test_depend>gtest</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>roslaunch</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-venv</test_depend>
  <test_depend>benchmark</test_depend>
  <test_depend>can-utils</test_depend>
  <test_depend>xvfb</test_depend>
  <test_depend>imagemagick</test_depend>
  <test_depend>python3-skimage</test_depend>  <!-- skimage.data.astronaut(): the pose detector's test photograph -->

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
    <nodelet plugin="${prefix}/zed_plugins.xml"/>
    <nodelet plugin="${prefix}/sim_plugins.xml"/>
  </export>
</package>
