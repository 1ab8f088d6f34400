# Importing graphsim/__main__.py would run the CLI; keep it out of doctest collection.
collect_ignore = ["graphsim/__main__.py"]
