# Importing graphsim/__main__.py would run the CLI, and tests/programs and graphsim/compat/executables hold
# rclpy programs that only import inside a launch: keep them out of (doctest) collection.
collect_ignore = ["graphsim/__main__.py"]
collect_ignore_glob = ["tests/programs/*", "graphsim/compat/executables/*/*"]
