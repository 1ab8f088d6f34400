from graphsim.tools.cli import main

raise SystemExit(main())
