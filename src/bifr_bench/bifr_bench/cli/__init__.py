"""The ``bifr`` command-line tool: launch, echo, topic and bag verbs."""
