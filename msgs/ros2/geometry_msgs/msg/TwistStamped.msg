# A twist with a stamp and frame.

std_msgs/Header header
Twist twist
