/**:
  ros__parameters:
    frequency: 20.0
