simulator:
  ros__parameters: {}
