/**:
  ros__parameters:
    greeting: "hi from yaml"
