# cotrack_msgs/msg/Origin: the leader's announcement of the fleet's t = 0 (rt/cotrack/origin,
# reliable, transient-local, depth 1, so that a process that starts late still receives it).
# DDS type cotrack_msgs::msg::dds_::Origin_ (idl/cotrack_msgs).

uint8 SYSTEM=0
uint8 SIM=1

# the time at which t = 0, on the clock named by `clock`
builtin_interfaces/Time stamp
# which clock the whole fleet reads: SYSTEM (the system clock) or SIM (the newest /clock)
uint8 clock
