# Importing graphsim/__main__.py would run the CLI, and tests/programs holds rclpy programs that
# only import inside a launch: keep both out of (doctest) collection.
collect_ignore = ["graphsim/__main__.py"]
collect_ignore_glob = ["tests/programs/*"]
