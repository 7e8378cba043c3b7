"""``python -m bridgedyn`` runs the command-line interface."""

from bridgedyn.cli import main

raise SystemExit(main())
