# When a command reached the base output and when it went out on CAN, relative to the newest sensor sample
# behind it (published by ranger_base with ~publish_timing, one per 0x111 frame; for benchmarks and monitoring).
std_msgs/Header header         # stamp of that sensor sample (the command's stamp)
float64 arrival_latency        # [s] command received by ranger_base - stamp
float64 frame_age              # [s] this 0x111 frame written - stamp
bool first_frame               # the first frame that carries this command
