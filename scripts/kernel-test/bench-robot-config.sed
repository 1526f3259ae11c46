# How the kernel bench turns the robot's default configuration (firmware/app/config/pat-robot.cfg) into the
# bench's (/bench/data/pat-robot.cfg): the CAN bus is the bench's vcan0, the operator socket the bench's.
# Keys the bench does not know stay as they are; add a line here when the robot configuration gains a key whose
# value must differ on the bench (a device path, a file the initramfs keeps elsewhere).
s|^\([[:space:]]*can\(\.bus\)\{0,1\}[[:space:]]*=\).*|\1 socketcan:vcan0|
s|^\([[:space:]]*operator\.socket[[:space:]]*=\).*|\1 /run/pat/operator.sock|
