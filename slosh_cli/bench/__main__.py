"""``python -m slosh_cli.bench [group ...]`` (``make bench``)."""

import sys

from slosh_cli.bench import main

main(sys.argv[1:])
