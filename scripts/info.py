#!/usr/bin/env python3
from netmrac.cli.main import script
script("info")
