# One log record of a node, as published on /rosout. Jazzy definition.

# Severity levels (the numbers rcutils uses; gaps leave room for more).
byte DEBUG=10
byte INFO=20
byte WARN=30
byte ERROR=40
byte FATAL=50

builtin_interfaces/Time stamp  # when the record was made (wall clock)

uint8 level  # one of the constants above

string name  # the logger's name: the node's, e.g. robot1.brain

string msg  # the whole message

string file  # source file of the record

string function  # function (or module) of the record

uint32 line  # line in that file
