# cotrack_msgs/msg/Broadcast: what a cotrack node (or the leader, robot_id 0) sends at each
# sampling instant t_k = k*T0. DDS type cotrack_msgs::msg::dds_::Broadcast_ (idl/cotrack_msgs).

# stamp: when the message was sent, on the fleet's clock (system time, or /clock under sim time)
std_msgs/Header header
# the sender: 1..N for robots, 0 for the leader
int32 robot_id
# the sample index: the pose below is the sender's at t_k = k*T0
int64 k
# the sender's offset-shifted pose (x - p_x, y - p_y, theta), metres and radians;
# theta is the real, unwrapped heading
float64 x
float64 y
float64 theta
