# When the F/T driver received the datagram of one sample (FtDriver ft/receipt, built only while someone
# subscribes; for benchmarks and monitoring). With base/command_timing it splits a command's age into the time
# before the stack had the sample (the sensor, the network, the host's scheduling) and the stack's own processing.
std_msgs/Header header   # the sample's stamp (the sensor's sample clock), as on ft/raw and ft/handle
time received            # ROS time the datagram was read from the socket
