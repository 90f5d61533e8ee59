"""File input and output (the only package besides config, reports and the CLI that opens files)."""
