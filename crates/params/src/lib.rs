//! ROS 2 parameter files (YAML) and --ros-args overrides, deserialised into typed configs with errors that name the culprit.
