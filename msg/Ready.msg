# cotrack_msgs/msg/Ready: a cotrack node's answer to the simulated clock (/clock), so that a
# lockstep simulator moves the clock on only once every node has done what was due.
# DDS type cotrack_msgs::msg::dds_::Ready_ (idl/cotrack_msgs).

# stamp: the clock time the node has caught up with (all it had due at or before it is done)
std_msgs/Header header
# the sender, 1..N
int32 robot_id
# the next clock time the node has something due: the clock may run up to it without waiting
builtin_interfaces/Time until
# cmd_vel messages the node has published so far
uint64 commands
