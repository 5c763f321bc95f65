# One string.

string data
