# A compressed image; format names the codec (jpeg, png).

std_msgs/Header header
string format
uint8[] data
