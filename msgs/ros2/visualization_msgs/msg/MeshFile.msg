# A mesh file shipped inside the marker.

string filename
uint8[] data
