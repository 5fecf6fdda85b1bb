"""Command-line tools of the bench."""
