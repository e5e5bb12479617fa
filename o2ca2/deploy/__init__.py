"""Deployment: describe a system in one file, start it on one machine or on several hosts.

``schema`` / ``loader``: the file; ``plan``: process groups, order and endpoints; ``certs``,
``acl``, ``zenoh_config``: security and Zenoh configurations; ``supervisor``: processes;
``launcher``: ``o2ca2 launch``; ``doctor``: ``o2ca2 doctor``; ``commands``: the CLI.
"""
