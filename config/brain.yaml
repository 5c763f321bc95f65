brain:
  ros__parameters: {}
