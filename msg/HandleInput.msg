# The handle quantities the controllers and the safety supervisor use, from the tared wrench in the walker frame.
uint8 CONTACT_RELEASED=0   # no hand (doubtful for the release time, or never held): a message that does not set it
uint8 CONTACT_DOUBTFUL=1   # the effort fell fast or low: the hand may be leaving (no turning, no motion)
uint8 CONTACT_HELD=2       # a hand pushes or leans on the handle
std_msgs/Header header     # stamp of the wrench sample
float64 push_force         # [N] along the walker's forward axis, positive = pushing forward
float64 vertical_load      # [N] downward on the handle, positive = leaning on it
float64 yaw_torque         # [N m] about the vertical axis, positive = counter-clockwise (left turn), as the sensor sees it
float64 grip_torque        # [N m] the same, about the working hand's grip: the torque the hand itself applies (the
                           # sensor's minus the lever arm of the push, r x F, with r the grip point in the sensor frame)
uint8 contact              # CONTACT_*: decided on every sample from push, load and how fast they fall
float64 effort             # [N] push + load_weight * min(load, max_lean), what the contact is decided on
bool tared                 # a host tare (ft/tare) holds for this F/T stream: taken since it (re)started, accepted
string side                # the working hand whose grip grip_torque is about (right | left), as the stage read it
