<library path="lib/libfuzzy_walker_zed">
  <class name="fuzzy_walker/ZedBodyInput" type="fuzzy_walker::ZedBodyInputNodelet" base_class_type="nodelet::Nodelet">
    <description>ZED ROS 1 wrapper v3.x body tracking (zed_interfaces/ObjectsStamped) to body/skeleton_raw; built only when zed_interfaces is found.</description>
  </class>
</library>
