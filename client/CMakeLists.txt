# The `cmaps` command-line tool.
