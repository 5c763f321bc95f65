# One dimension of a multi-array layout.

string label   # name of the dimension
uint32 size    # number of elements along it
uint32 stride  # stride of this dimension, in elements
