# Time stamp and coordinate frame of the data in a message.

# When the data was acquired.
builtin_interfaces/Time stamp

# The frame the data is expressed in.
string frame_id
