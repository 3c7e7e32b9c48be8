# One walker's geometry: where the F/T sensor, the handles' grips and the camera sit. walker.launch reads this
# file (walker:=...) into the robot model (urdf/walker.urdf.xacro), whose frames every node then looks up in tf.
# Measure your own walker into a copy of this file (README, "On the walker": measuring the mounts).
#
# Frames follow REP-103: x forward (the walker's travel direction), y left, z up; metres and radians.
# base_link is on the floor, under the centre of the Ranger Mini V3 (halfway between its axles).
# Defaults: the paper's set-up (camera 1.1 m high facing the user, the F/T sensor under the handles); the
# handle spacing and sensor position are plausible values the paper does not give.
ft_sensor:
  # The Axia80's origin (the centre of its tool-side face) in base_link. The paper reads the sensor's own
  # axes, so the default mount is axis-aligned with the walker: +x pushes forward, +z torque turns left.
  xyz: [-0.25, 0.0, 0.95]
  rpy: [0.0, 0.0, 0.0]
  # [Hz] the RDT output rate set on the sensor's Communications web page (preflight expects it)
  rdt_rate: 7812
grips:
  # Where each hand holds its handle, in the F/T sensor's frame [m]: the push of a one-handed user acts here,
  # so its lever arm about the sensor is this point (r x F adds to the measured torque).
  left: [0.0, 0.30, 0.0]
  right: [0.0, -0.30, 0.0]
camera:
  # The ZED2i's mounting point (the tripod thread under the camera, the wrapper's <name>_base_link) in
  # base_link. Yaw pi: the camera looks backwards, at the user walking behind the walker.
  name: zed2i
  xyz: [0.05, 0.0, 1.085]
  rpy: [0.0, 0.0, 3.14159265]
