# When the F/T driver read the datagrams of a batch of samples (FtDriver ft/receipts, built only while someone
# subscribes; for benchmarks and monitoring). With base/command_timing it splits a command's age into the time
# before the stack had the sample (the sensor, the network, the host's scheduling) and the stack's own processing.
# Only samples whose stamp a command can carry are listed: those that closed an ft/handle message when the driver
# runs the handle stage, else every sample published on ft/raw. Batched (50 samples, or sent with the first one
# 0.5 s after the oldest) so that a probe's wake-ups do not coincide with, and slow, every pass of the control path it measures.
std_msgs/Header header   # stamp: the newest listed sample's; frame_id: the sensor frame
time[] stamps            # each sample's stamp (the sensor's sample clock), as on ft/raw and ft/handle
time[] received          # ROS time each sample's datagram was read from the socket, same order
