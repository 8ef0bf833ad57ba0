"""The ``biped9`` command: one module per subcommand, registered in `biped9.cli.main`."""
